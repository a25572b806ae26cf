"""Command-line review (s38): unusual model files and records, one test each.

Oracle: the command-line contract of README.md and ``groundres --help`` ("exit
status"): bad input exits 2 with ONE line naming the file and key, its value and
the allowed range, before anything is computed (never exit 3 "solver failed" for what
the input decided, nor a traceback).
"""

from __future__ import annotations

from groundres.cli import main
from groundres.io.reader import shipped_model_path

from .conftest import one_line_error


def _model(tmp_path, name, old, new, extra=""):
    text = open(shipped_model_path(name), encoding="utf-8").read()
    assert old in text
    path = tmp_path / f"{name}_edited.toml"
    path.write_text(text.replace(old, new) + extra, encoding="utf-8")
    return path


def test_an_element_on_the_hub_y_of_an_x_only_fuselage_is_bad_input(tmp_path, capsys):
    """``lco`` and ``orbit`` of hammond1974_x with an ``[[element]] at = "hub y"`` ended
    "groundres: solver failed: ZeroDivisionError: float division by zero", exit 3
    (``linear``, ``simulate``, ``design`` ran with exit 0, the element doing nothing)."""
    path = _model(tmp_path, "hammond1974_x", "[speeds]", "[speeds]",
                  '\n[[element]]\nat = "hub y"\nlaw = {law = "quadratic", g = 1000.0}\n')
    for cmd in (["lco", "--rpm", "200:300:4"], ["orbit", "--rpm", "250"], ["linear"]):
        err = one_line_error(capsys, [cmd[0], "--model", path] + cmd[1:])
        assert "[[element]] 1" in err and "hub y" in err and "no effect" in err, err


def test_an_empty_per_blade_lag_damper_list_is_one_line(tmp_path, capsys):
    """``lag_dampers_N_m_s_per_rad = []`` (with no single lag damper): a TypeError
    traceback ("Helicopter.__init__() missing 1 required positional argument")."""
    path = _model(tmp_path, "hammond1974", "lag_damper_N_m_s_per_rad = 4067.5",
                  "lag_dampers_N_m_s_per_rad = []")
    err = one_line_error(capsys, ["linear", "--model", path])
    assert "lag_dampers_N_m_s_per_rad" in err and "4 entries" in err and "got 0" in err, err


def test_a_roll_table_without_a_hub_height_is_refused_not_left_without_effect(tmp_path,
                                                                              capsys):
    """``[helicopter.roll]`` with no ``hub_height_m`` ran with the height 0: the roll never
    moved the hub, a table with no effect on the rotor (as ``hub_height_m`` without roll
    or pitch is refused)."""
    roll = ("\n[helicopter.roll]\ninertia_kg_m2 = 9000.0\nstiffness_N_m_per_rad = 3.0e6\n"
            "damping_N_m_s_per_rad = 2.0e4\n")
    path = _model(tmp_path, "hammond1974", "[speeds]", "[speeds]", roll)
    err = one_line_error(capsys, ["linear", "--model", path])
    assert "[helicopter] hub_height_m: required with [helicopter.roll]" in err, err
    # with the height (0 too, given explicitly) the file reads
    text = path.read_text().replace("n_blades = 4", "n_blades = 4\nhub_height_m = 0.0")
    path.write_text(text)
    assert main(["linear", "--model", str(path)]) == 0


def test_a_junction_sweep_of_an_elastomer_is_refused_before_computing(tmp_path, capsys):
    """``sweep --analysis junction`` of a nondimensional file whose [damper] is an
    elastomer computed every point to a failure (exit 3, 'points without success')."""
    path = _model(tmp_path, "tongue1984",
                  'law = "quadratic"  # the hydraulic damper x~\'|x~\'| of Eq. (21)\ng = 1.0',
                  'law = "elastomer"\namplitudes = [0.1, 1.0]\nstorage = [1.0, 0.5]\n'
                  'loss = [0.3, 0.2]\nfrequency = 1.0')
    out = tmp_path / "j.nc"
    err = one_line_error(capsys, ["sweep", "--model", path, "--analysis", "junction",
                                   "--grid", "n0=0.01,0.02", "--out", out, "--quiet"])
    assert "velocity damper law" in err and "elastomer" in err, err
    assert not out.exists() and not (tmp_path / "j.nc.parts").exists()

"""Bad input from a hostile user: every case ends with exit 2, one line, nothing else.

Oracle: the command-line contract (README.md, ``groundres.cli``): bad input ends
with exit status 2 and exactly ONE line on stderr (no traceback, no numpy
warning), nothing on stdout and no file left behind. Two sources of cases: a
hand list of nasty inputs for every command (files that are folders, binary or
not TOML; output paths under a file, onto a folder, with the wrong extension;
ranges reversed or of a million speeds; ...) and hypothesis strategies (bad
numbers for every numeric option, bad speed ranges, bad values for every key of
a shipped model file). Every case is rejected before any computing, so each
takes milliseconds; ``max_examples`` is kept small (the whole module runs in
well under a minute).
"""

from __future__ import annotations

import contextlib
import io
import os
import re

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from groundres.cli import main
from groundres.io.reader import shipped_model_path

FAST = settings(max_examples=30, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])

TONGUE = ["--example", "tongue1984"]
HAMMOND_X = ["--example", "hammond1974_x"]
SHIPPED = ("tongue1984", "hammond1974", "hammond1974_x", "hammond1974_hydraulic",
           "hammond1974_lagdampers", "hammond1974_failed")


def _files(root) -> set:
    return {os.path.join(d, f) for d, _, names in os.walk(root) for f in names} | \
        {d for d, _, _ in os.walk(root)}


def _rejects(argv, root) -> str:
    """Run ``groundres argv`` in-process; check the contract; return the stderr line."""
    before = _files(root)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in argv])
    out, err = out.getvalue(), err.getvalue()
    assert code == 2, (argv, code, out[:200], err[:500])
    assert out == "", (argv, out[:200])
    assert err.count("\n") == 1 and err.endswith("\n"), (argv, err)
    assert "Traceback" not in err and "pip install" not in err and "http" not in err, err
    assert _files(root) == before, (argv, _files(root) - before)
    return err


@pytest.fixture
def work(tmp_path, monkeypatch):
    """A scratch folder, also the working directory (files left behind land here)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "plain.txt").write_text("a file, not a folder\n")
    return tmp_path


# -- hand list ------------------------------------------------------------------------------

def _model_files(root) -> dict:
    heli = open(shipped_model_path("hammond1974")).read()
    nondim = open(shipped_model_path("tongue1984")).read()
    rpm = re.compile(r"^rpm = .*$", re.M)
    element = '\n[[element]]\nat = "{at}"\n{blade}law = {law}\n'
    law = '{law = "quadratic", c = 1.0}'
    texts = {
        "empty.toml": "",
        "invalid.toml": "[groundres\nkind = ",
        "table_number.toml": heli.replace("gear_stiffness_N_per_m = 1240481.8",
                                          "gear_stiffness_N_per_m = [1, 2]"),
        "string_number.toml": heli.replace("gear_stiffness_N_per_m = 1240481.8",
                                           'gear_stiffness_N_per_m = "stiff"'),
        "kind_list.toml": heli.replace('kind = "helicopter"', "kind = [1, 2]"),
        "kind_table.toml": heli.replace('kind = "helicopter"', "kind = {a = 1}"),
        "kind_unknown.toml": heli.replace('kind = "helicopter"', 'kind = "airplane"'),
        "rpm_reversed.toml": rpm.sub("rpm = [400.0, 50.0]", heli),
        "rpm_one.toml": rpm.sub("rpm = [400.0]", heli),
        "rpm_equal.toml": rpm.sub("rpm = [200.0, 200.0]", heli),
        "rpm_huge.toml": rpm.sub("rpm = [1.0, 1e300]", heli),
        "n_blades_huge.toml": heli.replace("n_blades = 4", "n_blades = 1e300"),
        "n_blades_float.toml": heli.replace("n_blades = 4", "n_blades = 4.5"),
        "element_law.toml": heli + element.format(at="x", blade="", law='{law = "nope"}'),
        "element_at.toml": heli + element.format(at="tail", blade="", law=law),
        "element_blade.toml": heli + element.format(at="lag", blade="blade = 9\n", law=law),
        "element_blade0.toml": heli + element.format(at="lag", blade="blade = 0\n", law=law),
        "element_law_string.toml": heli + element.format(at="x", blade="",
                                                         law='"quadratic"'),
        "element_param.toml": heli + element.format(
            at="x", blade="", law='{law = "quadratic", c = "a"}'),
        "damper_law.toml": nondim.replace('law = "quadratic"', "law = 5"),
        "nondim_string.toml": nondim.replace("epsilon = 0.03974191", 'epsilon = "a"'),
        "nondim_huge.toml": nondim.replace("nu0 = 0.24673004", "nu0 = 1e300"),
        "omega_reversed.toml": re.sub(r"^omega = .*$", "omega = [8.0, 0.5]", nondim,
                                      flags=re.M),
    }
    paths = {}
    for name, text in texts.items():
        (root / "models").mkdir(exist_ok=True)
        path = root / "models" / name
        path.write_text(text)
        paths[name] = path
    binary = root / "models" / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00\x81 not text")
    paths["binary.toml"] = binary
    paths["missing.toml"] = root / "models" / "missing.toml"
    paths["folder"] = root / "models"
    return paths


COMMAND_TAILS = {
    "linear": ["--omega", "1.5"], "lco": ["--omega", "1.5"], "critical": [],
    "simulate": ["--omega", "1.5", "--tau", "10"], "orbit": ["--omega", "1.5"],
    "spinup": ["--omega-from", "1", "--omega-to", "1.1", "--rate", "0.1"],
}


def test_bad_model_files_every_command(work):
    for name, path in _model_files(work).items():
        for cmd in ("linear", "lco", "critical", "simulate", "orbit", "spinup"):
            _rejects([cmd, "--model", path], work)
        _rejects(["sweep", "--model", path, "--analysis", "linear", "--out", "o.nc",
                  "--quiet"], work)
        _rejects(["report", "--model", path, "--out", "r.html", "--quick"], work)
        _rejects(["reliability", "--model", path, "--samples", "4", "--sobol", "0"], work)


@pytest.mark.parametrize("name", ["", "nope", "Tongue1984", " tongue1984"])
def test_unknown_or_empty_example_lists_the_examples(work, name):
    for cmd in ("linear", "lco", "critical", "simulate", "orbit", "spinup"):
        err = _rejects([cmd, "--example", name] + COMMAND_TAILS[cmd], work)
        assert all(n in err for n in SHIPPED), err
    err = _rejects(["sweep", "--example", name, "--analysis", "linear", "--out", "o.nc"],
                   work)
    assert all(n in err for n in SHIPPED), err


def _output_cases(work) -> list:
    nested = work / "plain.txt" / "x"
    cases = []
    for bad in (work / "missing" / "x", nested, work, work / "x.txt", ""):
        png = f"{bad}.png" if str(bad) and bad not in (work, work / "x.txt") else bad
        nc = f"{bad}.nc" if str(bad) and bad not in (work, work / "x.txt") else bad
        html = f"{bad}.html" if str(bad) and bad not in (work, work / "x.txt") else bad
        cases += [
            ["linear", *TONGUE, "--omega", "1.5", "--plot", png],
            ["lco", *TONGUE, "--omega", "1.5", "--plot", png],
            ["simulate", *TONGUE, "--omega", "1.5", "--tau", "10", "--plot", png],
            ["simulate", *HAMMOND_X, "--rpm", "200", "--time", "1", "--plot", png],
            ["spinup", *TONGUE, "--omega-from", "1", "--omega-to", "1.1", "--rate", "0.1",
             "--plot", png],
            ["sweep", *TONGUE, "--analysis", "linear", "--omega", "1:2:2", "--quiet",
             "--out", nc],
            ["report", *TONGUE, "--quick", "--no-figures", "--out", html],
            ["reliability", "--model", shipped_model_path("hammond1974_failed"),
             "--samples", "4", "--sobol", "0", "--out", nc],
        ]
    cases += [["figures", "--only", "fig4", "--out", work / "plain.txt"],
              ["figures", "--only", "fig4", "--out", nested],
              ["figures", "--only", "fig4", "--out", ""],
              ["figures", "--only", ",", "--out", work / "figs"]]
    return cases


def test_bad_output_paths_are_refused_before_computing(work):
    for argv in _output_cases(work):
        _rejects(argv, work)


NASTY = [
    ["linear", *TONGUE, "--omega", "0.2:6:1000000"],
    ["linear", *TONGUE, "--omega", "6:0.2"],
    ["linear", *TONGUE, "--omega", "1:1:1"],
    ["linear", *TONGUE, "--omega", "a:b"],
    ["linear", *TONGUE, "--omega", "1:2:3:4"],
    ["linear", *TONGUE, "--omega", "1e300"],
    ["lco", *TONGUE, "--omega", "1:2:2.5"],
    ["linear", *TONGUE, "--rpm", "200"],
    ["lco", *TONGUE, "--rad-s", "20"],
    ["linear", *HAMMOND_X, "--rpm", "1e300"],
    ["linear", *HAMMOND_X, "--rpm", "200", "--omega", "1"],
    ["linear", *TONGUE, "--omega", "1.5", "--n-blades", "100000000"],
    ["linear", *TONGUE, "--omega", "1.5", "--n-blades", "1e300"],
    ["simulate", *TONGUE, "--omega", "1.5", "--n-blades", "1"],
    ["lco", *TONGUE, "--omega", "1.5", "--blade-damping", "0.1,0.1"],
    ["lco", *TONGUE, "--omega", "1.5", "--damper", "linear:c=1e300"],
    ["lco", *TONGUE, "--omega", "1.5", "--damper", "linear:c"],
    ["simulate", *TONGUE, "--omega", "1.5", "--init", "x0=1e300"],
    ["simulate", *TONGUE, "--omega", "1.5", "--init", "x0"],
    ["simulate", *TONGUE, "--omega", "1.5", "--init", "lco:middle"],
    ["simulate", *TONGUE, "--omega", "1.5", "--init", "lco:upper:1e300"],
    ["simulate", *HAMMOND_X, "--rpm", "200", "--init", "x=1e300"],
    ["simulate", *HAMMOND_X, "--rpm", "200", "--init", "x=1,x=2"],
    ["simulate", *HAMMOND_X, "--rpm", "200", "--init", "tail=1"],
    ["simulate", *TONGUE, "--omega", "1.5", "--tau", "1e300"],
    ["simulate", *TONGUE, "--omega", "1.5", "--rtol", "0"],
    ["simulate", *TONGUE, "--omega", "1.5", "--harmonics", "1e3"],
    ["simulate", *TONGUE, "--omega", "1.5", "--time", "10", "--tau", "10"],
    ["simulate", *HAMMOND_X, "--rpm", "200", "--time", "1e-3"],
    ["simulate", *HAMMOND_X, "--rpm", "200", "--tau", "10", "--time-max", "50"],
    ["spinup", *TONGUE, "--rpm-from", "100", "--rpm-to", "200", "--rate", "1"],
    ["spinup", *TONGUE, "--omega-from", "1", "--omega-to", "1", "--rate", "0.1"],
    ["critical", "--epsilon", "0.04", "--nu0", "1e300"],
    ["critical", "--epsilon", "0.04"],
    ["orbit", *TONGUE, "--omega", "1:2:100"],
    ["figures", "--out", "figs", "--dpi", "1e300"],
    ["figures", "--out", "figs", "--only", "fig999"],
    ["sweep", *TONGUE, "--analysis", "nope", "--out", "o.nc"],
    ["sweep", *TONGUE, "--analysis", "linear", "--grid", "nb=1:0:3", "--out", "o.nc"],
    ["sweep", *TONGUE, "--analysis", "linear", "--grid", "nb", "--out", "o.nc"],
    ["sweep", *TONGUE, "--analysis", "linear", "--chunk-size", "0", "--out", "o.nc"],
    ["report", *TONGUE, "--speeds", "1e9", "--out", "r.html"],
    ["reliability", "--model", shipped_model_path("hammond1974_failed"), "--confidence", "1"],
    ["reliability", "--model", shipped_model_path("hammond1974_failed"), "--omega", "1:2"],
    ["linear", *TONGUE, "--omega"],
    # runs whose output could not be stored: refused before computing (they raised a
    # MemoryError / IndexError / ValueError traceback)
    ["simulate", *TONGUE, "--omega", "1e11", "--tau", "100"],
    ["simulate", *TONGUE, "--omega", "1.5", "--tau", "1e-300"],
    ["spinup", *TONGUE, "--omega-from", "0.5", "--omega-to", "2", "--rate", "1e-300"],
    ["linear", "--example", "hammond1974_failed", "--rpm", "0.001"],
    ["lco", "--example", "hammond1974_failed", "--rpm", "1e-300:1:3"],
    ["nope"],
    # scheduler addresses that are not one (an unparsable port was a ValueError traceback)
    *[["sweep", *TONGUE, "--analysis", "linear", "--out", "o.nc", "--scheduler", address]
      for address in ("tcp://host:notaport", "tcp://host:99999", "tcp://host:0",
                      "tcp://:8786", "udp://host:8786", "tcp://host:8786/path", "host:8786")],
    # a folder that refuses new files although root passes its permission check: refused
    # before computing (report failed after 12 s of work)
    ["report", *TONGUE, "--out", "/proc/report.html"],
    ["figures", "--out", "/proc/figures"],
    ["simulate", *TONGUE, "--omega", "1.5", "--plot", "/proc/motion.png"],
]


@pytest.mark.parametrize("argv", NASTY, ids=lambda a: " ".join(map(str, a))[:60])
def test_nasty_hand_cases(work, argv):
    _rejects(argv, work)


def test_bad_profiles(work):
    cases = {"binary.csv": b"\xff\xfe\x00", "empty.csv": b"", "one_row.csv": b"0,1\n",
             "backwards.csv": b"0,1\n1,2\n0.5,1\n", "negative.csv": b"0,-1\n1,2\n",
             "huge.csv": b"0,1e300\n1,2\n", "nan.csv": b"0,nan\n1,2\n",
             "late_start.csv": b"1,1\n2,2\n", "long.csv": b"0,1\n1e300,2\n",
             "text.csv": b"time,omega\n0,1\nx,y\n"}
    for name, data in cases.items():
        (work / name).write_bytes(data)
        _rejects(["spinup", *TONGUE, "--profile", work / name], work)
        _rejects(["spinup", *HAMMOND_X, "--profile", work / name], work)
    _rejects(["spinup", *TONGUE, "--profile", work / "missing.csv"], work)
    _rejects(["spinup", *TONGUE, "--profile", work], work)


# -- hypothesis -----------------------------------------------------------------------------

def _not_a_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return True
    return False


NOT_NUMBERS = st.text(max_size=8).filter(_not_a_number)
NON_FINITE = st.sampled_from(["nan", "inf", "-inf", "NaN", "+inf", "1e999"])
HUGE = st.floats(min_value=1e13, max_value=1e308).map(repr)
NEGATIVE = st.floats(min_value=-1e308, max_value=-1e-300).map(repr)
#: a value no nonnegative model group accepts
BAD_GROUP = st.one_of(NOT_NUMBERS, NON_FINITE, HUGE, NEGATIVE)
MODEL_OPTIONS = ["--epsilon", "--nu0", "--n0", "--nb", "--pb0", "--kappa"]


@FAST
@given(option=st.sampled_from(MODEL_OPTIONS), value=BAD_GROUP,
       cmd=st.sampled_from(["linear", "lco", "simulate", "orbit", "spinup"]))
def test_bad_model_group(work, option, value, cmd):
    _rejects([cmd, *TONGUE, *COMMAND_TAILS[cmd], f"{option}={value}"], work)


@FAST
@given(value=st.one_of(NOT_NUMBERS, NON_FINITE, st.integers(max_value=1).map(str),
                       st.integers(min_value=101).map(str),
                       st.floats(2.01, 99.99).filter(lambda v: not v.is_integer()).map(repr)))
def test_bad_blade_count(work, value):
    _rejects(["linear", *TONGUE, "--omega", "1.5", f"--n-blades={value}"], work)


@st.composite
def bad_ranges(draw):
    kind = draw(st.sampled_from(["reversed", "count", "text", "ends"]))
    if kind == "reversed":
        lo = draw(st.floats(0.1, 10.0))
        return f"{lo + draw(st.floats(0.0, 5.0))!r}:{lo!r}"
    if kind == "count":
        count = draw(st.one_of(st.integers(max_value=1), st.integers(min_value=20_001),
                               NOT_NUMBERS.filter(lambda t: ":" not in t)))
        return f"1:2:{count}"
    if kind == "text":
        return draw(NOT_NUMBERS)
    end = draw(st.one_of(HUGE, NEGATIVE, NON_FINITE, st.just("0")))
    return draw(st.sampled_from([f"{end}:2", f"1:{end}", end]))


@FAST
@given(text=bad_ranges(), cmd=st.sampled_from(["linear", "lco", "orbit"]))
def test_bad_speed_range(work, text, cmd):
    _rejects([cmd, *TONGUE, f"--omega={text}"], work)


@FAST
@given(text=bad_ranges(), option=st.sampled_from(["--rpm", "--rad-s"]))
def test_bad_dimensional_speed(work, text, option):
    _rejects(["linear", *HAMMOND_X, f"{option}={text}"], work)


def _numeric_keys(name):
    text = open(shipped_model_path(name)).read()
    return text, re.findall(r"^(\w+) = [-0-9.e]+", text, re.M)


BAD_TOML = st.one_of(
    st.sampled_from(['"text"', "[1, 2]", "{a = 1}", "true", "nan", "inf", "-inf", "-1.0",
                     "1e300", "-1e300", "[]"]),
    st.floats(min_value=1e13, max_value=1e300).map(repr),
    st.floats(min_value=-1e300, max_value=-1e-300).map(repr))


@FAST
@given(data=st.data(), value=BAD_TOML)
def test_bad_value_for_every_key_of_a_shipped_file(work, data, value):
    name = data.draw(st.sampled_from(["hammond1974", "hammond1974_hydraulic",
                                      "hammond1974_lagdampers", "tongue1984"]))
    text, keys = _numeric_keys(name)
    key = data.draw(st.sampled_from(keys))
    path = work / "bad.toml"
    path.write_text(re.sub(rf"^{key} = .*$", f"{key} = {value}", text, flags=re.M))
    tail = ["--omega", "1.5"] if name == "tongue1984" else ["--rpm", "200"]
    try:
        err = _rejects(["linear", "--model", path, *tail], work)
    finally:
        path.unlink()
    assert "bad.toml" in err and key in err, err

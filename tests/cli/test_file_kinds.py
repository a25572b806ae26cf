"""Files that are not ordinary files, or not sane, as every command's input and output.

Oracle: the command-line contract (README.md): each case ends with exit status 2, exactly
one line on stderr naming the file, nothing on stdout, within seconds (a FIFO must not
hang the open, a device must not be read to the end), and no file or node created,
replaced or removed. Inputs: a FIFO, a character device (``/dev/zero``, ``/dev/null``), a
folder, a file beyond the size read (model files: 1 MiB), a TOML array nested 100,000
deep, a dotted table header and a dotted key 3,000 deep, a ``sum`` law nested 2,000 deep,
law parameters of the wrong type (an elastomer table of strings, ``sum`` parts that are
numbers or strings, a boolean coefficient), for ``--model`` (every command reads it the
same way), ``spinup --profile`` and ``identify --data``. Outputs: a device node or a FIFO
as ``--out``, ``--plot``, ``--save``.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys

import pytest

from groundres.io.reader import shipped_model_path

HELI = open(shipped_model_path("hammond1974_x")).read()


def _run(argv, cwd, timeout=60):
    proc = subprocess.run([sys.executable, "-m", "groundres", *map(str, argv)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)
    return proc.returncode, proc.stdout, proc.stderr


def _refused(argv, cwd, name):
    code, out, err = _run(argv, cwd)
    assert code == 2, (argv, code, err)
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err, (argv, err)
    assert str(name) in err, (argv, err)
    return err


@pytest.fixture
def fifo(tmp_path):
    path = tmp_path / "pipe.toml"
    os.mkfifo(path)
    return path


def _nodes(path) -> tuple:
    info = os.stat(path)
    return stat.S_IFMT(info.st_mode), info.st_ino


@pytest.mark.parametrize("command", [["linear", "--rpm", "200"], ["lco", "--rpm", "200"],
                                     ["report", "--out", "r.html"],
                                     ["reliability", "--samples", "8"]])
def test_model_file_kinds(tmp_path, fifo, command):
    cases = {fifo: "FIFO", "/dev/zero": "character device", tmp_path: "folder"}
    huge = tmp_path / "huge.toml"
    huge.write_text(HELI + "#" * (2 * 2 ** 20))
    cases[huge] = "more than"
    for path, words in cases.items():
        err = _refused([command[0], "--model", path, *command[1:]], tmp_path, path)
        assert words in err, err
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)            # left as it was


def test_deep_nesting_and_wrong_types_in_laws(tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text(HELI + "\nx = " + "[" * 100_000 + "]" * 100_000 + "\n")
    _refused(["linear", "--model", deep, "--rpm", "200"], tmp_path, deep)
    # tomllib builds a dotted table header or key 3,000 deep without recursing: the depth
    # check itself must not recurse (it raised RecursionError, a traceback, exit 1)
    for name, text in {"header": "\n[" + ".".join(["a"] * 3000) + "]\n",
                       "key": "\n" + ".".join(["b"] * 3000) + " = 1\n"}.items():
        dotted = tmp_path / f"dotted_{name}.toml"
        dotted.write_text(HELI + text)
        assert "nested too deep" in _refused(["linear", "--model", dotted, "--rpm", "200"],
                                             tmp_path, dotted)
    law = "{law = \"linear\", c = 1.0}"
    for _ in range(2000):
        law = "{law = \"sum\", parts = [" + law + "]}"
    cases = {
        "sum_deep": law,
        "elastomer_strings": ('{law = "elastomer", amplitudes = ["a", "b"], storage = '
                              '["1", "2"], loss = ["1", "2"], frequency = 8.0}'),
        "sum_numbers": '{law = "sum", parts = [1.0, 2.0]}',
        "sum_strings": '{law = "sum", parts = ["quadratic", "linear"]}',
        "bool_coefficient": '{law = "linear", c = true}',
        "missing_parameter": '{law = "reliefvalve", c1 = 1.0, c2 = 2.0}',
        "not_a_table": '"quadratic"',
    }
    for name, text in cases.items():
        path = tmp_path / f"{name}.toml"
        path.write_text(HELI + f'\n[[element]]\nat = "lag"\nlaw = {text}\n')
        err = _refused(["lco", "--model", path, "--rpm", "200"], tmp_path, path)
        assert any(w in err for w in ("element", "law", "nested")), (name, err)


def test_profile_and_record_kinds(tmp_path):
    pipe = tmp_path / "pipe.csv"
    os.mkfifo(pipe)
    for path in (pipe, "/dev/zero", tmp_path):
        _refused(["spinup", "--example", "hammond1974_x", "--profile", path], tmp_path,
                 path)
    for path in (pipe, tmp_path):
        _refused(["identify", "--data", path], tmp_path, path)
    zero = "/dev/zero.csv" if os.path.exists("/dev/zero.csv") else None
    assert zero is None                     # no such node: a .csv name is needed to reach it
    link = tmp_path / "zero.csv"
    os.symlink("/dev/zero", link)
    _refused(["identify", "--data", link], tmp_path, link)


@pytest.mark.parametrize("argv", [
    ["report", "--example", "tongue1984", "--out", "{node}"],
    ["reliability", "--model", shipped_model_path("hammond1974_failed"), "--samples", "8",
     "--out", "{node}"],
    ["sweep", "--example", "tongue1984", "--analysis", "linear", "--grid", "nb=0.02:0.04:2",
     "--out", "{node}"],
    ["lco", "--example", "tongue1984", "--omega", "2", "--plot", "{node}"],
    ["simulate", "--example", "hammond1974_x", "--rpm", "200", "--save", "{node}"],
    ["figures", "--only", "fig5", "--out", "{node}"],
])
def test_outputs_onto_nodes_are_refused_and_the_node_kept(tmp_path, argv):
    pipe = tmp_path / "pipe"
    os.mkfifo(pipe)
    for node in (pipe, "/dev/null"):
        suffix = {"report": ".html", "reliability": ".nc", "sweep": ".nc", "lco": ".png",
                  "simulate": ".csv", "figures": ""}[argv[0]]
        target = node
        if suffix and node == pipe:
            target = tmp_path / f"pipe{suffix}"
            os.mkfifo(target)
        before = _nodes(target)
        args = [a.replace("{node}", str(target)) for a in argv]
        _refused(args, tmp_path, target)
        assert _nodes(target) == before, (args, "the node was replaced")

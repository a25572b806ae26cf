"""The documentation cannot drift from the code.

Oracles: the source tree itself (every module of ``src/groundres`` has a row in
``docs/architecture.md`` under its subpackage's heading, and no row names a module that
does not exist; every function of the table of the paper's equations is defined in a
module of its row), and ``.ci/run`` (README's documentation build command is the one CI runs).
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "groundres"


def _sections(text: str) -> dict[str, set[str]]:
    """``{subpackage: modules named in its table}`` from architecture.md's module tables."""
    out: dict[str, set[str]] = {}
    current = None
    for line in text.splitlines():
        head = re.match(r"### (?:`(\w+)/`|top level)", line)
        if head:
            current = head.group(1) or ""
            out[current] = set()
        elif line.startswith("## "):
            current = None
        elif current is not None:
            row = re.match(r"\| `([\w.]+)` \|", line)
            if row:
                out[current].add(row.group(1))
    return out


def _modules() -> dict[str, set[str]]:
    out: dict[str, set[str]] = {"": set()}
    for path in SRC.iterdir():
        if path.is_dir() and (path / "__init__.py").exists():
            out[path.name] = {p.name if p.is_file() else p.name for p in path.iterdir()
                              if (p.suffix == ".py" and p.name != "__init__.py")
                              or (p.is_dir() and (p / "__init__.py").exists())}
        elif path.suffix == ".py" and path.name != "__init__.py":
            out[""].add(path.name)
    return out


def test_architecture_lists_every_module_and_no_other():
    documented = _sections((ROOT / "docs" / "architecture.md").read_text())
    actual = _modules()
    assert set(documented) == set(actual), "subpackage headings differ from the folders"
    for pkg, mods in actual.items():
        name = f"{pkg}/" if pkg else "top level"
        assert mods - documented[pkg] == set(), f"{name}: modules missing from the table"
        assert documented[pkg] - mods == set(), f"{name}: rows for modules that do not exist"


def test_the_paper_equation_table_names_what_its_modules_define():
    """Each row of "Where each equation of the paper lives": its modules exist, and each
    function (or ``Class.method``) it names is defined in one of them."""
    text = (ROOT / "docs" / "architecture.md").read_text()
    table = text[text.index("## Where each equation of the paper lives"):]
    rows = [line for line in table.splitlines()[1:] if line.startswith("| ")][2:]
    assert rows, "the table has no rows"
    bad = []
    for line in rows:
        where, names = line.strip("|").split("|")[1:3]
        paths = [SRC / m for m in re.findall(r"`([\w/]+\.py)`", where)]
        bad += [f"{p.relative_to(SRC)} does not exist" for p in paths if not p.exists()]
        source = "".join(p.read_text() for p in paths if p.exists())
        for name in re.findall(r"`(\w+(?:\.\w+)?)`", names):
            last = name.split(".")[-1]
            if not re.search(rf"^\s*(def|class) {last}\b|^{last}\s*[:=]", source, re.M):
                bad.append(f"{name} is not defined in {where.strip()}")
    assert bad == []


def test_readme_docs_command_is_the_one_ci_runs():
    ci = (ROOT / ".ci" / "run").read_text()
    readme = (ROOT / "README.md").read_text()
    command = re.search(r"python -m sphinx [^\n`]*", ci).group(0).strip()
    assert command in readme


def _toml_blocks(name: str) -> list[str]:
    return re.findall(r"```toml\n(.*?)```", (ROOT / "docs" / name).read_text(), re.S)


def test_the_model_files_of_the_user_guide_load(tmp_path):
    """Oracle: the reader. docs/index.md's dimensional file loads as written; so do its
    roll and pitch tables, its modal fuselage (replacing the fuselage keys, as the text
    says), an ``[[element]]`` table as the text writes it, and its ``[uncertainty]`` and
    ``[report]`` tables appended."""
    from groundres.io.reader import load_model
    from groundres.report.options import read_report_options
    from groundres.studies.uncertainty import read_uncertainty

    full, roll, modal, uncertainty, report = _toml_blocks("index.md")
    fuselage = ("fuselage_mass_kg", "gear_stiffness_N_per_m", "gear_damping_N_s_per_m",
                "hydraulic_coefficient_N_s2_per_m2")
    without = "\n".join(ln for ln in full.splitlines() if not ln.startswith(fuselage))
    head, speeds = without.split("[speeds]")
    element = ('[[element]]\nat = "lag"\nlaw = {law = "relief_valve", c1 = 4000.0, '
               'v_relief = 0.05, c2 = 400.0}\n')
    before, after = full.split("[speeds]")
    files = {"full": full,
             "roll": before + roll + "\n[speeds]" + after,
             "modal": head + modal + "\n[speeds]" + speeds,
             "element": full + "\n" + element,
             "tables": full + "\n" + uncertainty + "\n" + report}
    for key, text in files.items():
        path = tmp_path / f"{key}.toml"
        path.write_text(text)
        g = load_model(path)
        assert g.name == "my-helicopter", key
    g = load_model(tmp_path / "modal.toml")
    assert g.fuselage.names == ("mode1",) or len(g.fuselage.names) == 1
    assert g.elements == ()                   # an absent key is an absent element
    assert [n for n in load_model(tmp_path / "roll.toml").fuselage.names] == ["x", "roll",
                                                                              "pitch"]
    assert len(load_model(tmp_path / "element.toml").elements) == 2
    path = tmp_path / "tables.toml"
    assert len(read_uncertainty(path, load_model(path)).parameters) >= 2
    assert set(read_report_options(path, load_model(path))) == {"spinup", "reliability"}

"""The documentation cannot drift from the code.

Oracles: the source tree itself (every module of ``src/groundres`` has a row in
``docs/architecture.md`` under its subpackage's heading, and no row names a module that
does not exist), and ``.ci/run`` (README's documentation build command is the one CI runs).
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


def test_readme_docs_command_is_the_one_ci_runs():
    ci = (ROOT / ".ci" / "run").read_text()
    readme = (ROOT / "README.md").read_text()
    command = re.search(r"python -m sphinx [^\n`]*", ci).group(0).strip()
    assert command in readme

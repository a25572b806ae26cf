"""Sphinx configuration of the groundres documentation.

Build (warnings are errors, as in CI)::

    pip install -e ".[docs]"
    python -m sphinx -W --keep-going -b html docs docs/_build/html

The API reference is generated at every build from each public subpackage's
``__all__`` (the package re-exports lazily, PEP 562, so autosummary cannot find
the names by inspecting the module namespace): :func:`write_api_pages` writes
one page per subpackage under ``docs/generated/`` listing every public name in
an ``autosummary`` table, and autosummary writes one stub page per name next to
it. Nothing under ``docs/generated/`` is committed.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # the gallery runs the examples in this process

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
# the source tree first, so that the docs describe the checkout being built
sys.path.insert(0, str(ROOT / "src"))

import groundres  # noqa: E402

# -- project ---------------------------------------------------------------------------
project = "groundres"
author = "the groundres authors"
copyright = "the groundres authors, BSD-3-Clause"
version = release = groundres.__version__

# -- general ---------------------------------------------------------------------------
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

# docs/index.md is the "getting started" page; the site's root is contents.rst
root_doc = "contents"
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
templates_path = ["_templates"]
# examples/ holds the gallery's sources; sphinx-gallery writes their pages to auto_examples/
exclude_patterns = ["_build", "examples"]
default_role = "obj"

# -- Markdown (the hand-written pages) -------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# -- API reference ---------------------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = True
autosummary_ignore_module_all = False
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "none"  # the numpy-style docstrings give the types
numpydoc_show_class_members = False  # the class template lists members (autodoc)
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

#: the public subpackages, in the order of the reference; each defines ``__all__``
API_PACKAGES = [
    "groundres.model",
    "groundres.linear",
    "groundres.nonlinear",
    "groundres.timedomain",
    "groundres.numerics",
    "groundres.paper",
    "groundres.studies",
    "groundres.report",
    "groundres.cli",
]
#: the plotting modules (``groundres.plots`` itself only names its areas)
#: every module of groundres.plots (found, not listed: a new one cannot be left out)
PLOT_MODULES = sorted(f"groundres.plots.{m.name}" for m in pkgutil.iter_modules(
    importlib.import_module("groundres.plots").__path__) if not m.name.startswith("_"))


def _public_names(modname: str) -> list[str]:
    mod = importlib.import_module(modname)
    names = list(getattr(mod, "__all__", ()))
    if not names:
        raise RuntimeError(f"{modname} defines no __all__: nothing to document")
    return names


def _write(path: Path, text: str) -> None:
    """Write ``text`` only when it changed (an unchanged page is not rebuilt)."""
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _module_page(modname: str, names: list[str], elsewhere: dict[str, str],
                 title: str | None = None) -> str:
    """A subpackage's page: its docstring, then every public name.

    ``elsewhere`` maps a re-exported name to the module where it is documented
    (a class or function defined in another documented subpackage), so that one
    object has one page.
    """
    title = title or modname
    own = [n for n in names if n not in elsewhere]
    lines = [title, "=" * len(title), "",
             f".. automodule:: {modname}", "   :no-members:", "",
             f".. currentmodule:: {modname}", "",
             ".. autosummary::", "   :toctree: .", "   :nosignatures:", ""]
    lines += [f"   {name}" for name in own]
    lines += [""]
    if elsewhere:
        lines += [f"Also importable from ``{modname}``, documented with the module that "
                  "defines it:", ""]
        lines += [f"- :obj:`{n} <{elsewhere[n]}.{n}>`" for n in names if n in elsewhere]
        lines += [""]
    return "\n".join(lines)


def _top_level_page(documented: dict[str, list]) -> str:
    """The top-level namespace: each re-export linked to where it is documented."""
    names = list(groundres.__all__)
    where = {}
    for n in names:
        obj = getattr(groundres, n)
        for m, documented_obj in documented.get(n, ()):
            if documented_obj is obj:
                where[n] = m
                break
    own = [n for n in names if n not in where]
    title = "groundres"
    lines = [title, "=" * len(title), "",
             ".. automodule:: groundres", "   :no-members:", "",
             ".. currentmodule:: groundres", ""]
    if own:
        lines += ["Defined at the top level", "------------------------", "",
                  ".. autosummary::", "   :toctree: .", "   :nosignatures:", ""]
        lines += [f"   {name}" for name in own]
        lines += [""]
    lines += ["Re-exported from the subpackages", "--------------------------------", "",
              "``groundres.NAME`` is the same object as the one linked.", "",
              ".. list-table::", "   :header-rows: 1", "   :widths: 40 60", "",
              "   * - name", "     - documented as"]
    for n in names:
        if n in where:
            lines += [f"   * - ``{n}``", f"     - :obj:`{where[n]}.{n}`"]
    return "\n".join(lines) + "\n"


def _home(obj, exporters: list[str]) -> str:
    """Where a class or function exported by several modules is documented: the
    exporting module its ``__module__`` lies in (the longest match), else the first."""
    where = getattr(obj, "__module__", None) or ""
    inside = [m for m in exporters if where == m or where.startswith(m + ".")]
    return max(inside, key=len) if inside else exporters[0]


def write_api_pages() -> dict[str, list[str]]:
    """Write ``docs/generated/<module>.rst`` for every documented module; return the
    public names by module."""
    out = HERE / "generated"
    out.mkdir(exist_ok=True)
    modules = API_PACKAGES + PLOT_MODULES
    public = {m: _public_names(m) for m in modules}
    # a broken __all__ (a name its module cannot give) fails the build here
    objects = {(m, n): getattr(importlib.import_module(m), n)
               for m in modules for n in public[m]}
    # classes and functions exported by more than one module are documented once
    exporters: dict[tuple, list[str]] = {}
    for (m, n), obj in objects.items():
        if inspect.isclass(obj) or inspect.isroutine(obj):
            exporters.setdefault((id(obj), n), []).append(m)
    documented: dict[str, list] = {}
    for m in modules:
        elsewhere = {}
        for n in public[m]:
            obj = objects[(m, n)]
            home = _home(obj, exporters.get((id(obj), n), [m]))
            if home != m:
                elsewhere[n] = home
            else:
                documented.setdefault(n, []).append((m, obj))
        _write(out / f"{m}.rst", _module_page(m, public[m], elsewhere))
    _write(out / "groundres.rst", _top_level_page(documented))
    return public


PUBLIC = write_api_pages()


def _filename_map() -> dict[str, str]:
    """Stub names that differ only in case (``cycles``/``Cycles``) get distinct files,
    so that the site also builds on case-insensitive file systems."""
    seen: dict[str, str] = {}
    mapping = {}
    for modname, names in PUBLIC.items():
        for n in names:
            full = f"{modname}.{n}"
            key = full.lower()
            if key in seen and seen[key] != full:
                mapping[full] = f"{full}-{'upper' if n[:1].isupper() else 'lower'}"
            seen.setdefault(key, full)
    return mapping


autosummary_filename_map = _filename_map()


def _no_type_docstring(app, what, name, obj, options, lines):
    """A module-level constant (an array, a dict, a model instance) has no docstring
    of its own: autodoc would show its type's (``numpy.ndarray``'s, ``dict``'s).
    Runs before numpydoc, on the raw lines; a ``#:`` doc-comment is kept."""
    if what not in ("data", "attribute") or inspect.isclass(obj) or inspect.isroutine(obj) \
            or inspect.ismodule(obj):
        return
    inherited = inspect.cleandoc(getattr(obj, "__doc__", None) or "")
    if inherited and "\n".join(lines).strip() == inherited.strip():
        lines.clear()


def setup(app):
    app.connect("autodoc-process-docstring", _no_type_docstring, priority=100)


# -- gallery ---------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "abort_on_example_error": True,
}

# -- HTML ------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"groundres {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "collapse_navigation": True,  # the API section has a page per name
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version", "theme-version"],
}
html_show_sourcelink = False
html_static_path: list[str] = []

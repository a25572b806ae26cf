"""Sphinx configuration of the groundres documentation.

Build (warnings are errors, as in CI)::

    pip install -e ".[docs]"
    python -m sphinx -W --keep-going -b html docs docs/_build/html

The API reference is generated at every build: :func:`write_api_pages` writes the
page of the public API (``groundres.__all__``: each name documented as
``groundres.NAME``) and one page per subpackage listing, module by module, the
names each module defines in its ``__all__`` for users who reach further (each
documented at its module path; a name also in the public API links there), under
``docs/generated/``; autosummary writes one stub page per name next to them.
Each name has one documented path. Nothing under ``docs/generated/`` is committed.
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

#: the subpackages, in the order of the reference (the command line has its own page)
API_PACKAGES = ["groundres.model", "groundres.linear", "groundres.nonlinear",
                "groundres.timedomain", "groundres.numerics", "groundres.paper",
                "groundres.io", "groundres.studies", "groundres.identify", "groundres.plots",
                "groundres.report"]


def _modules_of(package: str) -> list[str]:
    """Every module under ``package`` (subpackages' modules included), sorted."""
    pkg = importlib.import_module(package)
    return sorted(m.name for m in pkgutil.walk_packages(pkg.__path__, package + ".")
                  if not m.ispkg and not m.name.rsplit(".", 1)[1].startswith("_"))


def _write(path: Path, text: str) -> None:
    """Write ``text`` only when it changed (an unchanged page is not rebuilt)."""
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _autosummary(names) -> list[str]:
    return [".. autosummary::", "   :toctree: .", "   :nosignatures:", ""] + \
        [f"   {n}" for n in names] + [""]


def _top_level_page() -> str:
    title = "groundres"
    return "\n".join([title, "=" * len(title), "", ".. automodule:: groundres",
                      "   :no-members:", "", ".. currentmodule:: groundres", ""]
                     + _autosummary(groundres.__all__))


def _package_page(package: str, top: dict) -> tuple[str, dict]:
    """A subpackage's page: its docstring, then each module's own public names."""
    title = package
    lines = [title, "=" * len(title), "", f".. automodule:: {package}", "   :no-members:", ""]
    public = {}
    for modname in _modules_of(package):
        mod = importlib.import_module(modname)
        names = [n for n in getattr(mod, "__all__", ())
                 if getattr(getattr(mod, n, None), "__module__", modname) == modname
                 or not (inspect.isclass(getattr(mod, n, None))
                         or inspect.isroutine(getattr(mod, n, None)))]
        own = [n for n in names if top.get(n) is not getattr(mod, n, None)]
        shared = [n for n in names if n not in own]
        if not names:
            continue
        public[modname] = own
        head = modname.removeprefix(package + ".")
        lines += [head, "-" * len(head), "", f".. automodule:: {modname}", "   :no-members:",
                  "", f".. currentmodule:: {modname}", ""]
        if own:
            lines += _autosummary(own)
        if shared:
            lines += ["In the public API: " + ", ".join(f":obj:`groundres.{n}`" for n in shared)
                      + ".", ""]
    return "\n".join(lines) + "\n", public


def write_api_pages() -> dict[str, list[str]]:
    """Write ``docs/generated/*.rst``; return the documented names by module."""
    out = HERE / "generated"
    out.mkdir(exist_ok=True)
    top = {n: getattr(groundres, n) for n in groundres.__all__}
    public = {"groundres": list(groundres.__all__)}
    _write(out / "groundres.rst", _top_level_page())
    for package in API_PACKAGES:
        text, names = _package_page(package, top)
        public.update(names)
        _write(out / f"{package}.rst", text)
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

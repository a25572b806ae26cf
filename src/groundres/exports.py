"""Lazy re-exports for package ``__init__`` modules (PEP 562).

A package lists its public names by submodule; a name is imported from its
submodule on first access, so importing a package (``groundres``,
``groundres.timedomain``) loads nothing heavy (numba, scipy.optimize, xarray,
matplotlib) until an analysis that needs it is used.
"""

from __future__ import annotations

from importlib import import_module

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: dict, eager: dict | None = None):
    """``(__all__, __getattr__, __dir__)`` for ``package`` re-exporting ``exports``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : dict
        ``{submodule: (name, ...)}``; submodule relative to the package.
    eager : dict, optional
        Names already bound in the package namespace (listed in ``__all__`` too).
    """
    where = {name: module for module, names in exports.items() for name in names}
    names = list(eager or ()) + [n for n in where if n not in (eager or ())]

    def __getattr__(name):
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(f".{module}", package), name)
        import sys

        setattr(sys.modules[package], name, value)
        return value

    def __dir__():
        return sorted(names)

    return names, __getattr__, __dir__

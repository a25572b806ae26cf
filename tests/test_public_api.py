"""The public API: every name in ``groundres.__all__`` resolves.

Oracle: the contract of house-style habit 9 (the public API is what
``__init__`` re-exports); a name listed but not importable is a defect this test
catches.
"""

import subprocess
import sys

import groundres


def test_every_public_name_resolves():
    missing = [name for name in groundres.__all__ if not hasattr(groundres, name)]
    assert missing == []


def test_import_does_not_load_the_heavy_engines():
    code = ("import sys, groundres; "
            "print(','.join(m for m in ('numba', 'xarray', 'dask', 'matplotlib') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True).stdout.strip()
    assert out == ""


def test_no_public_name_is_shadowed_by_a_submodule():
    """A re-exported function must not share its name with a submodule (import order bug)."""
    import pkgutil

    submodules = {m.name for m in pkgutil.iter_modules(groundres.__path__)}
    assert set(groundres.__all__) & submodules == set()


# -- one result convention (house style, habit 3) ---------------------------------------
#: Results the audit found without a ``status``: each must now carry one.
AUDITED = ("PeriodicOrbit", "PolynomialCycles", "PolynomialResponse", "BranchDiagram", "Hysteresis",
           "JunctionCurve", "PaperFit", "SweepResult", "BasinThreshold", "BatchResult")


_TYPES = {"status": "Status", "success": "bool", "message": "str"}


def _public_dataclasses():
    """Every frozen-or-not dataclass in the ``__all__`` of a groundres module."""
    import dataclasses
    import importlib
    import pkgutil

    found = {}
    for info in pkgutil.walk_packages(groundres.__path__, "groundres."):
        if info.name.startswith(("groundres.cli", "groundres.plots")) or \
                info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name, None)
            if isinstance(obj, type) and dataclasses.is_dataclass(obj) and \
                    obj.__module__.startswith("groundres."):
                found[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return found


def _declared_type(cls, attr):
    """The annotation of field or property ``attr`` of ``cls`` (a string), or None."""
    for klass in cls.__mro__:
        if attr in getattr(klass, "__annotations__", {}):
            return str(klass.__annotations__[attr])
        member = klass.__dict__.get(attr)
        if isinstance(member, property):
            return str(member.fget.__annotations__.get("return"))
    return None


def test_every_result_carries_a_status_with_success_and_message():
    """Oracle: habit 3. A dataclass exposing any of status/success/message exposes all
    three, declared ``Status``, ``bool`` and ``str``, and is frozen."""
    classes = _public_dataclasses()
    names = {c.__name__ for c in classes.values()}
    assert set(AUDITED) <= names
    wrong = []
    for key, cls in classes.items():
        if not (cls.__name__ in AUDITED or any(_declared_type(cls, a) for a in _TYPES)):
            continue
        if not cls.__dataclass_params__.frozen:
            wrong.append(f"{key}: not frozen")
        for attr, want in _TYPES.items():
            got = _declared_type(cls, attr)
            if got != want:
                wrong.append(f"{key}.{attr}: declared {got}, want {want}")
    assert wrong == []


def test_a_result_instance_has_the_declared_types():
    """Oracle: habit 3, on instances (the annotations above are only promises)."""
    from groundres import Status, example, polynomial_cycles
    from groundres.numerics.spectra import envelope

    ex = example("tongue1984")
    for res in (polynomial_cycles(ex.model, 2.0), envelope([0.0, 1.0], [0.0, 0.0])):
        assert isinstance(res.status, Status)
        assert type(res.success) is bool and isinstance(res.message, str)
        assert res.success is res.status.success


def test_dense_solution_keeps_its_old_name():
    """The 0.1 top-level name ``DenseSolution`` resolves (to today's OdeResult)."""
    assert groundres.DenseSolution is groundres.OdeResult

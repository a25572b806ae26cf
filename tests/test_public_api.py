"""The public API: a newcomer's API, one path to each name, no aliases, no re-export shims.

Oracles: the contract of house-style habit 9 and of issue 16 part 4 (the public API is
what ``groundres/__init__.py`` exports, at most ~64 names; each name has one documented
path: ``groundres.X`` for the API, the defining module otherwise; no alias; no module
that only re-exports), checked on the objects and on the source (``ast``).
"""

import ast
import importlib
import os
import subprocess
import sys

import pytest

import groundres
from groundres.errors import ModelError

ROOT = os.path.dirname(groundres.__file__)


def test_every_public_name_resolves():
    missing = [name for name in groundres.__all__ if not hasattr(groundres, name)]
    assert missing == []


def test_the_api_is_small_and_has_no_alias():
    assert len(groundres.__all__) <= 60, len(groundres.__all__)
    objects = {}
    for name in groundres.__all__:
        obj = getattr(groundres, name)
        if isinstance(obj, str):
            continue
        assert id(obj) not in objects, f"{name} is an alias of {objects[id(obj)]}"
        objects[id(obj)] = name


def _modules():
    for folder, _, files in os.walk(ROOT):
        for f in files:
            if f.endswith(".py"):
                path = os.path.join(folder, f)
                yield os.path.relpath(path, ROOT), ast.parse(open(path, encoding="utf-8").read())


def test_subpackages_export_nothing():
    """A subpackage's ``__init__`` holds its docstring only: its names are reached by the
    module that defines them (one path each)."""
    bad = []
    for rel, tree in _modules():
        if rel.endswith("__init__.py") and os.sep in rel and not rel.startswith(("cli", "numerics" + os.sep + "integrate")):
            body = [n for n in tree.body if not (isinstance(n, ast.Expr) and
                                                 isinstance(n.value, ast.Constant))]
            if body:
                bad.append(rel)
    assert bad == []


def test_no_module_only_re_exports():
    """Every module defines something (a function, a class or a constant) of its own."""
    bad = []
    for rel, tree in _modules():
        if rel.endswith("__init__.py") or rel == "__main__.py":
            continue
        own = [n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef,
                                                       ast.AsyncFunctionDef))
               or (isinstance(n, (ast.Assign, ast.AnnAssign)) and not _is_all(n))]
        if not own:
            bad.append(rel)
    assert bad == []


def _is_all(node) -> bool:
    targets = node.targets if isinstance(node, ast.Assign) else [node.target]
    return all(isinstance(t, ast.Name) and t.id == "__all__" for t in targets)


def test_no_module_binds_two_public_names_to_one_object():
    """No alias anywhere: a module's ``__all__`` names distinct objects."""
    import importlib

    bad = []
    for rel, _ in _modules():
        if rel.startswith("cli") or rel.endswith("__main__.py"):
            continue
        name = ("groundres." + rel[:-3].replace(os.sep, ".")).removesuffix(".__init__")
        module = importlib.import_module(name)
        seen = {}
        for attr in getattr(module, "__all__", ()):
            obj = getattr(module, attr, None)
            if obj is None or isinstance(obj, (str, int, float, tuple, dict, frozenset)):
                continue
            if id(obj) in seen:
                bad.append(f"{name}: {attr} is {seen[id(obj)]}")
            seen[id(obj)] = attr
    assert bad == []


def _loaded_after(statement, modules) -> str:
    """Which of ``modules`` a fresh interpreter has loaded after ``statement``."""
    code = (f"import sys; {statement}; "
            f"print(','.join(m for m in {tuple(modules)!r} if m in sys.modules))")
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=True).stdout.strip()


def test_import_does_not_load_the_heavy_engines():
    assert _loaded_after("import groundres", ("numba", "xarray", "dask", "matplotlib")) == ""


def test_the_command_line_parser_does_not_load_the_heavy_engines():
    """Every command builds the whole parser (each command's module): what those modules
    import at their top is paid by every ``groundres`` call, ``--help`` included.
    scipy.optimize alone cost 0.5 s of a 1.0 s ``groundres --help`` (python -X importtime)."""
    assert _loaded_after("from groundres.cli import build_parser; build_parser()",
                         ("scipy.optimize", "scipy.integrate", "numba", "xarray", "dask",
                          "matplotlib")) == ""


def test_no_public_name_is_shadowed_by_a_submodule():
    """A re-exported function must not share its name with a submodule (import order bug)."""
    import pkgutil

    submodules = {m.name for m in pkgutil.iter_modules(groundres.__path__)}
    assert set(groundres.__all__) & submodules == set()


# -- one result convention (house style, habit 3) ---------------------------------------
#: Results the audit found without a ``status``: each must now carry one.
AUDITED = ("PolynomialCycles", "PolynomialResponse", "BranchDiagram", "LimitCycles", "Branches",
           "JunctionCurve", "PaperFit", "BatchResult", "UnstableBands", "Design",
           "LinearResponse")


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
    from groundres import Status, example, limit_cycles
    from groundres.numerics.spectra import envelope

    ex = example("tongue1984")
    for res in (limit_cycles(ex, 2.0), envelope([0.0, 1.0], [0.0, 0.0])):
        assert isinstance(res.status, Status)
        assert type(res.success) is bool and isinstance(res.message, str)
        assert res.success is res.status.success


def test_the_answers_record_their_method_and_status():
    """Issue 16 part 2: each question's result records the method used and a Status (the
    design result had no ``method``, the linear response no ``status``), on the paper's
    model and a failed-damper helicopter; the method is one of the routes the model has."""
    from groundres import (Status, design, example, limit_cycles, linear_response, simulate,
                           unstable_bands)

    for name, speed, lo, hi in (("tongue1984", 1.3, 1.0, 1.6),
                                ("hammond1974_failed", 27.0, 20.0, 30.0)):
        g = example(name)
        for res in (unstable_bands(g, lo, hi), linear_response(g, [lo, hi]),
                    limit_cycles(g, speed), simulate(g, speed),
                    design(g, lo, hi, parts=("lag",), n_speeds=20)):
            assert isinstance(res.method, str) and res.method, type(res).__name__
            assert isinstance(res.status, Status) and res.success is res.status.success
        assert design(g, lo, hi, parts=("lag",), n_speeds=20).method == \
            linear_response(g, [lo]).method


_EDGE = [
    # an option no method takes: named, with the method's own (it was a TypeError from an
    # inner function, or ignored by basin_threshold)
    (lambda g: g.limit_cycles(g.example("hammond1974_failed"), 27.0, foo=1), "foo"),
    (lambda g: g.limit_cycles(g.example("tongue1984"), 2.0, n_scan=10), "n_scan"),
    (lambda g: g.branches(g.example("hammond1974_failed"), 20.0, 30.0, foo=1), "foo"),
    (lambda g: g.compare(g.example("hammond1974_failed"), 27.0, foo=1), "foo"),
    (lambda g: g.basin_threshold(g.example("tongue1984"), 2.0, foo=1), "foo"),
    (lambda g: g.basin_threshold(g.example("tongue1984"), 2.0, rtol=1e-8), "rtol"),
    # a harmonic count that is no integer (a ValueError from int())
    (lambda g: g.limit_cycles(g.example("hammond1974_failed"), 27.0, harmonics="a"),
     "harmonics"),
    (lambda g: g.limit_cycles(g.example("hammond1974_failed"), 27.0, harmonics=7.5),
     "harmonics"),
    # a parameter the model's description does not have (a TypeError from its __init__)
    (lambda g: g.example("hammond1974").with_parameters(lag_dampr=1.0), "lag_dampr"),
    (lambda g: g.example("tongue1984").with_parameters(nb_=0.1), "nb_"),
]


@pytest.mark.parametrize("call, name", _EDGE)
def test_bad_api_input_is_one_model_error_naming_it(call, name):
    """The contract at the API's edge: bad input raises ModelError naming the parameter
    before anything is computed."""
    with pytest.raises(ModelError, match=name):
        call(groundres)


def test_every_speed_taking_function_takes_rpm_too():
    """Issue 16 part 2: ``rpm=`` is accepted in place of the speed wherever the model is SI
    (linear_response, sweep, identify_modes and identify_sweep had no rpm). Oracle:
    rpm = 60 W / 2 pi, applied by hand; the signatures of every public function."""
    import inspect

    import numpy as np

    speedy = ("speed", "speeds", "lo", "speed_from")
    lacking = [n for n in groundres.__all__ if inspect.isfunction(getattr(groundres, n))
               and any(p in inspect.signature(getattr(groundres, n)).parameters
                       for p in speedy)
               and "rpm" not in inspect.signature(getattr(groundres, n)).parameters]
    assert lacking == []
    model = groundres.example("hammond1974")
    a = groundres.linear_response(model, rpm=[200.0, 250.0])
    b = groundres.linear_response(model, np.array([200.0, 250.0]) * np.pi / 30.0)
    assert np.allclose(a.speeds, b.speeds, rtol=1e-15) and \
        np.allclose(a.growth_rate, b.growth_rate, rtol=1e-12)
    with pytest.raises(ModelError, match="rpm needs a model in SI units"):
        groundres.linear_response(groundres.example("tongue1984"), rpm=[200.0])
    with pytest.raises(ModelError, match="not both"):
        groundres.identify_modes("unused.csv", speed=27.0, rpm=260.0)


def test_a_status_equals_the_word_the_docs_and_the_json_show():
    """README and the docs state outcomes as words (``periodic``, ``decayed``); a user
    compares ``sim.status == "periodic"``, which was False (a Status is an enum). Oracle:
    the code written in the JSON for the same run; equal objects hash alike."""
    from groundres import Status

    sim = groundres.simulate(groundres.example("tongue1984"), 1.3, t_end=400.0)
    assert sim.status == sim.to_dict()["status"] == str(sim.status)
    assert sim.status != ("decayed" if sim.status == "periodic" else "periodic")
    assert {Status.PERIODIC: 1}.get("periodic") == 1 and "decayed" in {Status.DECAYED}
    assert Status.PERIODIC != Status.DECAYED and Status.SUCCESS != 1


def test_a_module_lists_only_its_own_classes_and_functions():
    """Issue 16 part 4, one documented path per name: a module's ``__all__`` lists the
    classes and functions it defines, not ones it imports (24 names were listed twice,
    e.g. numerics.probability re-listed the distributions, samplers and Sobol' indices,
    and nonlinear.equivalent the equivalent model and its results). Packages' ``__init__``
    (the public API) are exempt."""
    import inspect
    import pkgutil

    twice = []
    for info in pkgutil.walk_packages(groundres.__path__, "groundres."):
        if info.ispkg or info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name, None)
            if (inspect.isclass(obj) or inspect.isfunction(obj)) and \
                    obj.__module__ != info.name:
                twice.append(f"{info.name}.{name} is {obj.__module__}.{name}")
    assert twice == []

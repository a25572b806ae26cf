"""The package layout holds in fact: subpackages import only from the layers below them,
generic numerics know nothing of rotors, no private name crosses a subpackage boundary,
matplotlib only in plots/ (and the CLI's figure saving), and no two modules import each
other, directly or round a loop, counting imports inside functions.

Oracle: the import statements themselves, parsed with ``ast`` from the source files.
"""

import ast
import os
import sys

import groundres

ROOT = os.path.dirname(groundres.__file__)
#: the core at the top level, importable from anywhere, importing no subpackage
CORE = {"errors", "status", "validation", "version", "exports"}
#: layer of each subpackage: imports go to strictly lower layers (or the core)
LAYERS = {"numerics": 1, "model": 1, "linear": 2, "nonlinear": 3, "timedomain": 4,
          "paper": 5, "io": 5, "identify": 6, "studies": 6, "plots": 6, "report": 7, "cli": 8}


def _imports():
    for folder, _, files in os.walk(ROOT):
        for name in files:
            if not name.endswith(".py"):
                continue
            path = os.path.join(folder, name)
            parts = os.path.relpath(path, ROOT).split(os.sep)
            package = ["groundres"] + parts[:-1]
            tree = ast.parse(open(path, encoding="utf-8").read())
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom):
                    if node.level:
                        base = package[:len(package) - node.level + 1]
                        module = base + (node.module.split(".") if node.module else [])
                    elif node.module and node.module.split(".")[0] == "groundres":
                        module = node.module.split(".")
                    else:
                        module = None
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.Import):
                    module, names = None, [a.name for a in node.names]
                else:
                    continue
                yield parts, module, names


def _unit(parts):
    """The subpackage of a path inside groundres, or the top-level module name."""
    if len(parts) > 1:
        return parts[0]
    return parts[0][:-3] if parts[0].endswith(".py") else parts[0]


def test_layers():
    bad = []
    for parts, module, _ in _imports():
        if module is None or len(module) < 2:
            continue
        src, dst = _unit(parts), module[1]
        if src == dst:
            continue
        if src in CORE:
            if dst not in CORE:
                bad.append((parts, module))
        elif src in LAYERS and dst in LAYERS and LAYERS[dst] >= LAYERS[src]:
            bad.append((parts, module))
    assert not bad, bad


def test_numerics_know_nothing_of_rotors():
    for parts, module, _ in _imports():
        if parts[0] == "numerics" and module and len(module) > 1:
            assert module[1] in CORE | {"numerics"}, (parts, module)


def test_no_private_name_crosses_a_subpackage():
    bad = []
    for parts, module, names in _imports():
        if module is None or len(module) < 2 or _unit(parts) == module[1]:
            continue
        bad += [(parts, module, n) for n in names if n.startswith("_") and not n.startswith("__")]
    assert not bad, bad


def test_matplotlib_stays_at_the_edge():
    for parts, module, names in _imports():
        if module is None and any(n.split(".")[0] == "matplotlib" for n in names):
            assert parts[0] in ("plots", "cli"), parts


def test_top_level_is_small():
    files = [f for f in os.listdir(ROOT) if f.endswith(".py")]
    assert len(files) <= 12, files


#: No module cycle is allowed (the last one, linear.eigen <-> linear.floquet, went when
#: UnstableBands moved to the leaf module linear.bands).
ALLOWED_CYCLES: list = []


def _module_graph():
    """``{module: {module it imports}}``, dotted below groundres, every import counted."""
    def exists(parts, suffix):
        return bool(parts) and os.path.isfile(os.path.join(ROOT, *parts) + suffix)

    graph = {}
    for parts, module, names in _imports():
        me = ".".join(parts[:-1] + ([] if parts[-1] == "__init__.py" else [parts[-1][:-3]]))
        out = graph.setdefault(me or "groundres", set())
        if module is None:          # ``import groundres.x.y`` (rare) or a third party
            targets = [n.split(".")[1:] for n in names if n.split(".")[0] == "groundres"]
        else:
            inside = module[1:]
            targets = [inside] + [inside + [n] for n in names
                                  if exists(inside + [n], ".py")
                                  or exists(inside + [n], os.sep + "__init__.py")]
        out.update(t for t in (".".join(t) or "groundres" for t in targets) if t != me)
    return graph


def _strongly_connected(graph):
    """Tarjan's components of more than one module (each one holds a cycle)."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while not comp or w != v:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
            if len(comp) > 1:
                found.append(comp)

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10 * len(graph)))
    try:
        for v in list(graph):
            if v not in index:
                visit(v)
    finally:
        sys.setrecursionlimit(limit)
    return found


def test_the_cycle_finder_finds_a_cycle():
    """The check below can fail: a constructed loop a -> b -> c -> a is found."""
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert _strongly_connected(graph) == [{"a", "b", "c"}]


def test_no_import_cycles_counting_function_level_imports():
    graph = _module_graph()
    assert "model.ground" in graph and "model.elements" in graph["model.ground"]
    cycles = _strongly_connected(graph)
    assert [c for c in cycles if c not in ALLOWED_CYCLES] == []

"""A right-hand side compiled into the stage loop (groundres.numerics.integrate.fused_rhs).

Oracles:
- the same equations as a plain right-hand side (a function value the shared stage loop
  calls): the fused run is the same computation, so states and call counts agree bit
  for bit;
- the constant ``aux`` reaches the right-hand side as compile-time values: two values
  give two compiled functions with different results, each the plain twin's;
- numba's own cache statistics: a second process loads the fused stage loop from the
  disk cache under its key (``cache_hits``, no ``cache_misses``), and a cold first
  process compiles it in a second one (``compile_fused``) and then loads it;
- the closed form ``y(1) = exp(p aux)`` of ``y' = p aux y``: two stage loops compiled in
  two processes (at the same point of each, so numba would give them one symbol) and
  loaded into a third each run their own right-hand side; an edited right-hand side
  (``y' = -p aux y``) compiles anew and its cache index keeps one entry.
"""

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from numba import njit

from groundres.numerics.integrate import RHS_SIGNATURE, solve, solve_batch
from groundres.numerics.integrate.fused_rhs import FusedRhs, fused


@njit(cache=True)
def decay(aux, t, y, p, dydt):
    """``y_i' = -p[0] y_i + aux[0] sin(t)`` for the ``aux[1]`` first components, else 0."""
    for i in range(y.size):
        dydt[i] = (-p[0] * y[i] + aux[0] * np.sin(t)) if i < aux[1] else 0.0


@njit(RHS_SIGNATURE, cache=True)
def decay_plain_1_2(t, y, p, dydt):
    for i in range(y.size):
        dydt[i] = (-p[0] * y[i] + 1 * np.sin(t)) if i < 2 else 0.0


@njit(RHS_SIGNATURE, cache=True)
def decay_plain_3_1(t, y, p, dydt):
    for i in range(y.size):
        dydt[i] = (-p[0] * y[i] + 3 * np.sin(t)) if i < 1 else 0.0


P = np.array([0.4])
Y0 = [1.0, -0.5, 0.25]
T = np.linspace(0.0, 10.0, 21)


@pytest.mark.parametrize("aux,plain", [((1, 2), decay_plain_1_2), ((3, 1), decay_plain_3_1)])
def test_fused_equals_the_plain_right_hand_side_bit_for_bit(aux, plain):
    a = solve(fused(decay, aux), Y0, (0.0, 10.0), P, t_eval=T)
    b = solve(plain, Y0, (0.0, 10.0), P, t_eval=T)
    np.testing.assert_array_equal(a.y, b.y)
    assert (a.nfev, a.nsteps, a.nrejected) == (b.nfev, b.nsteps, b.nrejected)
    out = np.empty(3)
    fused(decay, aux)(0.3, np.array(Y0), P, out)
    ref = np.empty(3)
    plain(0.3, np.array(Y0), P, ref)
    np.testing.assert_array_equal(out, ref)


def test_one_object_per_rhs_and_aux_and_batches_match_single_runs():
    assert fused(decay, (1, 2)) is fused(decay, (1, 2))
    assert fused(decay, (1, 2)) is not fused(decay, (3, 1))
    assert isinstance(fused(decay, (1, 2)), FusedRhs)
    ps = np.array([[0.2], [0.4], [0.8]])
    batch = solve_batch(fused(decay, (1, 2)), Y0, (0.0, 5.0), ps, t_eval=T[:11])
    for i in range(3):
        single = solve(fused(decay, (1, 2)), Y0, (0.0, 5.0), ps[i], t_eval=T[:11])
        np.testing.assert_array_equal(batch.y[i], single.y.T)


CHECK = textwrap.dedent('''
    import json, sys
    import numpy as np
    sys.path.insert(0, sys.argv[1])
    from groundres.numerics.integrate.fused_rhs import fused
    from groundres.numerics.integrate import solve
    import fusedmod
    f = fused(fusedmod.grow, (2,))
    r = solve(f, [1.0, 1.0], (0.0, 1.0), np.array([0.5]))
    stats = [f.stages.stats]
    print(json.dumps({"hits": sum(sum(s.cache_hits.values()) for s in stats),
                      "misses": sum(sum(s.cache_misses.values()) for s in stats),
                      "y": r.y_final.tolist()}))
''')

MODULE = textwrap.dedent('''
    from numba import njit

    @njit
    def grow(aux, t, y, p, dydt):
        for i in range(y.size):
            dydt[i] = p[0] * y[i] * aux[0]
''')


def _run(tmp_path, **env_extra):
    (tmp_path / "fusedmod.py").write_text(MODULE)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"),
               PYTHONPATH=str(tmp_path) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    env.pop("GROUNDRES_NO_BACKGROUND_COMPILE", None)
    env.update(env_extra)
    done = subprocess.run([sys.executable, "-c", CHECK, str(tmp_path)], env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_second_process_loads_the_stage_loop_from_the_keyed_cache(tmp_path):
    first = _run(tmp_path, GROUNDRES_NO_BACKGROUND_COMPILE="1")
    assert first["misses"] == 1 and first["hits"] == 0
    again = _run(tmp_path)
    assert again["hits"] == 1 and again["misses"] == 0
    assert again["y"] == first["y"]
    np.testing.assert_allclose(first["y"], np.exp(1.0), rtol=1e-8)   # y' = 2 * 0.5 y


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="one core: no second process")
def test_cold_cache_compiles_it_in_a_second_process(tmp_path):
    # the step loop is cold too: a second process compiles the stage loop meanwhile
    out = _run(tmp_path, GROUNDRES_BACKGROUND_COMPILE="1")
    assert out["hits"] == 1 and out["misses"] == 0


RUNS = textwrap.dedent('''
    import json, sys
    import numpy as np
    from groundres.numerics.integrate.fused_rhs import fused
    from groundres.numerics.integrate import solve
    import fusedmod
    kernels = [fused(fusedmod.grow, (int(a),)) for a in sys.argv[1:]]
    for k in kernels:                   # all loaded before any runs
        k.prepare()
    print(json.dumps([solve(k, [1.0, 1.0], (0.0, 1.0), np.array([0.5])).y_final[0]
                      for k in kernels]))
''')


def test_stage_loops_compiled_in_two_processes_each_run_their_own(tmp_path):
    (tmp_path / "fusedmod.py").write_text(MODULE)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"),
               GROUNDRES_NO_BACKGROUND_COMPILE="1",
               PYTHONPATH=str(tmp_path) + os.pathsep + os.environ.get("PYTHONPATH", ""))

    def run(*auxes):
        done = subprocess.run([sys.executable, "-c", RUNS, *auxes], env=env,
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    run("3")                            # the step loop and stage sums in the cache
    run("1")
    run("2")                            # each compiles one stage loop, at the same point
    for order in (("1", "2"), ("2", "1")):
        got = run(*order)
        np.testing.assert_allclose(got, [np.exp(0.5 * int(a)) for a in order], rtol=1e-8)


def test_an_edited_right_hand_side_compiles_anew_and_replaces_its_entry(tmp_path):
    """The right-hand side's module is part of the key (numba checks only the stamp of
    the closure's own file, dop853.py): an edit compiles anew, with the new equations,
    and the one index of that stage loop keeps one entry."""
    first = _run(tmp_path, GROUNDRES_NO_BACKGROUND_COMPILE="1")
    (tmp_path / "fusedmod.py").write_text(MODULE.replace("p[0] * y[i] * aux[0]",
                                                         "-p[0] * y[i] * aux[0]"))
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"),
               GROUNDRES_NO_BACKGROUND_COMPILE="1",
               PYTHONPATH=str(tmp_path) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    done = subprocess.run([sys.executable, "-c", CHECK, str(tmp_path)], env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    edited = json.loads(done.stdout)
    assert first["misses"] == 1 and edited["misses"] == 1 and edited["hits"] == 0
    np.testing.assert_allclose(edited["y"], np.exp(-1.0), rtol=1e-8)
    indexes = [f for _, _, files in os.walk(tmp_path / "cache") for f in files
               if "stages_with" in f and f.endswith(".nbi")]
    assert len(indexes) == 1, indexes
    import pickle                       # numba's index: its version, then (stamp, entries)

    path = next(os.path.join(d, f) for d, _, files in os.walk(tmp_path / "cache")
                for f in files if f == indexes[0])
    with open(path, "rb") as f:
        pickle.load(f)
        _, entries = pickle.loads(f.read())
    assert len(entries) == 1

"""Compiling on a cold cache in a second process (groundres.numerics.jit).

Oracles: numba's own cache statistics (a function the second process compiled
is loaded from disk here: ``stats.cache_hits``, no ``cache_misses``) and the
process table (a cancelled compile leaves no process behind).
"""

import os
import subprocess
import sys
import textwrap

import pytest

MODULE = textwrap.dedent('''
    from numba import njit, types

    def work(x):
        s = 0.0
        for i in range(10):
            s += x * i
        return s

    SIG = types.float64(types.float64)

    def compile_work():
        njit(SIG, cache=True)(work)
''')

CHECK = textwrap.dedent('''
    import json, sys
    sys.path.insert(0, sys.argv[1])
    import tinyjit
    from numba import njit
    from groundres.numerics.jit import cached, compile_elsewhere
    before = cached(tinyjit.work)
    with compile_elsewhere("tinyjit:compile_work", py_funcs=[tinyjit.work]) as job:
        pass
    after = cached(tinyjit.work)
    d = njit(tinyjit.SIG, cache=True)(tinyjit.work)
    print(json.dumps({"before": before, "after": after, "ok": job.ok,
                      "hits": sum(d.stats.cache_hits.values()),
                      "misses": sum(d.stats.cache_misses.values()), "value": d(2.0)}))
''')


def _run(tmp_path, env_extra=None):
    (tmp_path / "tinyjit.py").write_text(MODULE)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"),
               PYTHONPATH=str(tmp_path) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    env.pop("GROUNDRES_NO_BACKGROUND_COMPILE", None)
    env["GROUNDRES_BACKGROUND_COMPILE"] = "1"           # whatever the machine's load
    env.update(env_extra or {})
    done = subprocess.run([sys.executable, "-c", CHECK, str(tmp_path)], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    import json

    return json.loads(done.stdout)


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="one core: no second process")
def test_second_process_fills_the_cache_this_one_loads(tmp_path):
    out = _run(tmp_path)
    assert out == {"before": False, "after": True, "ok": True, "hits": 1, "misses": 0,
                   "value": 90.0}
    again = _run(tmp_path)              # warm: nothing started, loaded from the cache
    assert again["before"] and not again["ok"] and again["hits"] == 1


def test_switched_off_compiles_here(tmp_path):
    out = _run(tmp_path, {"GROUNDRES_NO_BACKGROUND_COMPILE": "1"})
    assert out == {"before": False, "after": False, "ok": False, "hits": 0, "misses": 1,
                   "value": 90.0}


def test_interrupted_work_kills_the_second_process(tmp_path, monkeypatch):
    from groundres.numerics.jit import BackgroundCompile

    (tmp_path / "slow.py").write_text("import time\ndef nap():\n    time.sleep(60)\n")
    monkeypatch.setenv("PYTHONPATH", str(tmp_path) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    with pytest.raises(KeyboardInterrupt), BackgroundCompile("slow:nap") as job:
        assert job.running                 # the 60 s nap has started
        raise KeyboardInterrupt
    assert not job.running and not job.ok


def test_uninspectable_function_counts_as_cached():
    from groundres.numerics.jit import cached

    assert cached(len)                  # a builtin has no numba cache: never a second process

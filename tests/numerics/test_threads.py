"""The BLAS thread limit of ``numerics.threads.single_blas_thread``.

scipy's OpenBLAS is another shared library than numpy's. The limit was set once, by a
controller made at the first call, so a BLAS loaded later (a lazy scipy import inside the
command, which the CLI runs as one limited call) kept every core: ``identify`` of a 20 s,
8-channel record took 108 s instead of 22 s on a busy 2-core machine, its least-squares
SVDs multithreaded. Oracle: threadpoolctl's own report of each loaded BLAS library's
threads (``threadpool_info``), in a fresh process so that scipy is not loaded yet.
"""

import json
import subprocess
import sys

CODE = r"""
import json
import numpy
import threadpoolctl
from groundres.numerics.threads import single_blas_thread

def blas():
    return {l["filepath"]: l["num_threads"] for l in threadpoolctl.threadpool_info()
            if l["user_api"] == "blas"}

inner = single_blas_thread(blas)

@single_blas_thread
def command():
    import scipy.linalg        # loads scipy's own BLAS inside the limited call
    return inner()

before = blas()
numpy_only = inner()
during = command()
after = blas()
print(json.dumps([before, numpy_only, during, after]))
"""


def test_a_blas_loaded_inside_a_limited_call_is_limited_too():
    out = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    before, numpy_only, during, after = json.loads(out.stdout)
    assert set(numpy_only.values()) == {1}
    assert len(during) > len(before)                    # scipy brought a BLAS of its own
    assert set(during.values()) == {1}, during
    # the limits are restored on return: every library back to what it had
    assert all(after[lib] == n for lib, n in before.items())
    assert all(after[lib] >= 1 for lib in during)

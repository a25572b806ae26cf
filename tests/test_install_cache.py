"""A read-only install (a wheel in a system or container site-packages) still starts and
caches its compiled code in the user's cache directory.

Running as root (CI) cannot make a folder unwritable, so the test makes numba's
in-tree cache locator fail exactly as it does for an unwritable folder (its
``ensure_cache_path`` raises OSError), in a fresh process with an empty user cache
(``XDG_CACHE_HOME``), and checks that the command works and that the compiled
kernel (the stage loop with the model's right-hand side compiled in) landed in the user
cache.
"""

import os
import subprocess
import sys

CODE = r"""
import numba.core.caching as caching

def unwritable(self):
    raise PermissionError("read-only site-packages")

caching.InTreeCacheLocator.ensure_cache_path = unwritable
from groundres.cli import main
raise SystemExit(main(["simulate", "--example", "tongue1984", "--omega", "1.5", "--tau", "50",
                       "--json"]))
"""


def test_read_only_install_caches_in_the_user_cache(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    done = subprocess.run([sys.executable, "-c", CODE], env=env, capture_output=True,
                          text=True, timeout=300)
    # tau 50 is too short to settle: exit 3 with the result printed (the CLI contract)
    assert done.returncode == 3, done.stderr
    assert '"status": "not_settled"' in done.stdout
    cached = [f for _, _, files in os.walk(tmp_path) for f in files if f.endswith(".nbi")]
    # the model's right-hand side is compiled into the integrator's stage loop
    assert any("stages_with" in f for f in cached), cached

"""Test configuration shared by the suite.

Property tests (hypothesis) draw their examples deterministically by default, so that a
run of the suite (and CI) passes or fails the same way every time; set
``HYPOTHESIS_PROFILE=explore`` to draw new examples on every run while developing (a
failure it finds is then kept as an ``@example``).

The BLAS runs on one thread for the whole session, as the command line does
(:mod:`groundres.numerics.threads`): the suite's many small dense problems run several
times faster so, and the more so on a shared machine.

A suite started in the background of a non-interactive shell inherits SIGINT ignored, and
so would every command it starts (an ignored signal survives exec): the tests of Ctrl-C
would then test nothing. The session takes SIGINT back (a handler is reset to the default
on exec, so the commands it starts see Ctrl-C as a user's terminal would deliver it).
"""

import os
import signal

import pytest
from hypothesis import settings
from threadpoolctl import threadpool_limits

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

threadpool_limits(limits=1, user_api="blas")

if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture
def hydraulic_uncertain_path(tmp_path):
    """hammond1974_hydraulic's model file with an ``[uncertainty]`` table (32 samples, seed
    1, its gear damping uniform on 4000-6000 N s/m), in ``tmp_path``."""
    from groundres.io.reader import shipped_model_path

    with open(shipped_model_path("hammond1974_hydraulic"), encoding="utf-8") as f:
        text = f.read()
    path = tmp_path / "hydraulic_uncertain.toml"
    path.write_text(text + '\n[uncertainty]\nsamples = 32\nseed = 1\n'
                    '[uncertainty.parameters]\ngear_damping_N_s_per_m = '
                    '{distribution = "uniform", low = 4000.0, high = 6000.0}\n',
                    encoding="utf-8")
    return path


@pytest.fixture
def scale_record_times():
    """A function that multiplies the times of a CSV record file (``write_record``'s, its
    ``time_s`` column first) by ``factor`` in place: a record corrupted after it was
    written."""
    def scale(path, factor):
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        head = [k for k, line in enumerate(lines) if line.startswith("time_s")][0]
        for k in range(head + 1, len(lines)):
            t, rest = lines[k].split(",", 1)
            lines[k] = f"{float(t) * factor!r},{rest}"
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
    return scale

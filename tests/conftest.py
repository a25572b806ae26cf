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

from hypothesis import settings
from threadpoolctl import threadpool_limits

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

threadpool_limits(limits=1, user_api="blas")

if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

import signal
import sys


def _interrupted_early(signum, frame):
    """Ctrl-C while the command line loads, before ``main`` takes SIGINT over: its one
    line and status, not a traceback from inside an import."""
    print("groundres: interrupted", file=sys.stderr)
    sys.exit(130)


_previous = signal.getsignal(signal.SIGINT)
if _previous is signal.default_int_handler:         # not ignored
    signal.signal(signal.SIGINT, _interrupted_early)
from .cli import main  # noqa: E402

signal.signal(signal.SIGINT, _previous)
sys.exit(main())

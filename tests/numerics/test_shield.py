"""``numerics.interrupt.shielded``: Ctrl-C and SIGTERM wait for the end of the block.

Oracle: the signal is really delivered (os.kill to this process, or the waiting
thread of call_interruptible interrupted) while the block runs; the block must
finish its work and the interrupt must be raised right after it, not lost.
"""

import os
import signal
import threading
import time

import pytest

from groundres.numerics.interrupt import call_interruptible, shielded


def test_sigint_in_the_main_thread_waits_for_the_block():
    done = []
    with pytest.raises(KeyboardInterrupt):
        with shielded():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)                       # the handler would have run here
            done.append(1)
    assert done == [1]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_sigterm_handler_runs_after_the_block():
    seen = []

    def handler(signum, frame):
        seen.append(signum)

    old = signal.signal(signal.SIGTERM, handler)
    try:
        with shielded():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            assert seen == []
        assert seen == [signal.SIGTERM]
    finally:
        signal.signal(signal.SIGTERM, old)


def test_worker_interrupt_waits_for_the_block():
    """call_interruptible's waiting thread is interrupted while the worker is shielded."""
    inside, finished = threading.Event(), []

    def work():
        with shielded():
            inside.set()
            time.sleep(0.3)
            finished.append(1)
        time.sleep(5)                              # interrupted here, after the block

    def interrupt_main():
        inside.wait(5)
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    threading.Thread(target=interrupt_main, daemon=True).start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        call_interruptible(work)
    assert finished == [1] and time.monotonic() - start < 3

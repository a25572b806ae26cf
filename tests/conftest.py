"""Test configuration shared by the suite.

Property tests (hypothesis) draw their examples deterministically by default, so that a
run of the suite (and CI) passes or fails the same way every time; set
``HYPOTHESIS_PROFILE=explore`` to draw new examples on every run while developing (a
failure it finds is then kept as an ``@example``).
"""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

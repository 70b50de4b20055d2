"""The skip condition of the tests that pin threads to cores (shared by tests/test_inference.py
and tests/test_frame_worker.py)."""
import os

import pytest

needs_two_cores = pytest.mark.skipif(not hasattr(os, "sched_setaffinity") or len(os.sched_getaffinity(0)) < 2,
                                     reason="needs CPU affinity masks and two cores")

"""The newest-only worker: a slow handler sees the latest frame, never a backlog."""
import os
import threading
import time

from cpu_affinity import needs_two_cores
from morbot_common.frame_worker import NewestOnlyWorker


def test_a_slow_handler_skips_to_the_newest_item():
    seen = []
    release = threading.Event()

    def handler(item):
        seen.append(item)
        if item == 0:
            release.wait(2.0)

    worker = NewestOnlyWorker(handler)
    worker.submit(0)
    time.sleep(0.1)          # handler is now blocked on item 0
    for i in range(1, 11):
        worker.submit(i)     # 1..9 are replaced while it is busy
    release.set()
    deadline = time.time() + 2.0
    while worker.processed < 2 and time.time() < deadline:
        time.sleep(0.01)
    worker.stop()
    assert seen == [0, 10]
    assert worker.dropped == 9 and worker.received == 11


def test_an_exception_in_the_handler_does_not_stop_the_worker():
    errors, seen = [], []

    def handler(item):
        if item == "bad":
            raise ValueError("bad frame")
        seen.append(item)

    worker = NewestOnlyWorker(handler, on_error=errors.append)
    worker.submit("bad")
    time.sleep(0.1)
    worker.submit("good")
    deadline = time.time() + 2.0
    while not seen and time.time() < deadline:
        time.sleep(0.01)
    worker.stop()
    assert seen == ["good"] and len(errors) == 1


@needs_two_cores
def test_the_worker_thread_runs_on_the_cores_it_is_given_and_the_callers_keep_theirs():
    before = os.sched_getaffinity(0)
    cores = {max(before)}
    seen = []
    worker = NewestOnlyWorker(lambda item: seen.append(os.sched_getaffinity(0)), cpu_affinity=cores)
    worker.submit(1)
    deadline = time.time() + 2.0
    while not seen and time.time() < deadline:
        time.sleep(0.01)
    worker.stop()
    assert seen == [cores] and worker.pinned is True
    assert os.sched_getaffinity(0) == before

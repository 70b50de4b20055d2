"""Process only the newest input: a one-slot mailbox and a worker thread.

Perception nodes receive camera frames faster than a network can process them. A rospy
subscriber queue would hand them stale frames; instead the callback drops the frame into a
one-slot mailbox (replacing an unprocessed one, which counts as dropped) and a single worker
thread processes whatever is newest when it is free.

    worker = NewestOnlyWorker(process_fn, name="detectnet")
    rospy.Subscriber(topic, Image, worker.submit, queue_size=1, buff_size=2**24)

max_rate_hz > 0 caps how often the handler starts (a robot that needs 5 detections a second
leaves the rest of its CPU to the camera and the driver); frames arriving in between still
replace each other, so the one processed next is the newest.
cpu_affinity (a set of CPU numbers, None = any) keeps the worker thread on those cores, where
the network's own threads are (morbot_common.inference.network_cores).
"""
import threading
import time
import traceback

from morbot_common.inference import keep_on_cores


class NewestOnlyWorker:
    """Runs handler(item) on a background thread, always on the newest submitted item."""

    def __init__(self, handler, name="worker", on_error=None, max_rate_hz=0.0, cpu_affinity=None):
        self._handler = handler
        self.cpu_affinity = cpu_affinity
        self.pinned = None  # after start: True/False whether cpu_affinity took effect
        self.min_period_s = 1.0 / max_rate_hz if max_rate_hz and max_rate_hz > 0 else 0.0
        self._on_error = on_error
        self._cond = threading.Condition()
        self._item = None
        self._has_item = False
        self._stopped = False
        self.received = 0
        self.processed = 0
        self.dropped = 0
        self.busy_s = 0.0
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def submit(self, item):
        """Called from the subscriber callback; never blocks on processing."""
        with self._cond:
            self.received += 1
            if self._has_item:
                self.dropped += 1
            self._item, self._has_item = item, True
            self._cond.notify()

    def stop(self, timeout=2.0):
        with self._cond:
            self._stopped = True
            self._cond.notify()
        self._thread.join(timeout)

    def _run(self):
        self.pinned = keep_on_cores(self.cpu_affinity)
        next_start = 0.0
        while True:
            with self._cond:
                while not self._stopped:
                    wait_s = next_start - time.monotonic()
                    if self._has_item and wait_s <= 0:
                        break
                    self._cond.wait(wait_s if wait_s > 0 else None)
                if self._stopped:
                    return
                item, self._item, self._has_item = self._item, None, False
            start = time.monotonic()
            next_start = start + self.min_period_s
            try:
                self._handler(item)
            except Exception as exc:  # a bad frame must not kill the worker thread
                if self._on_error is None:
                    traceback.print_exc()
                else:
                    self._on_error(exc)
            finally:
                self.busy_s += time.monotonic() - start
                self.processed += 1

"""The activation / deactivation gesture: a person widens and closes their arms three times
(src/workshop/docs/follow_me.md), seen as oscillations of their bounding box's width.

The signal is the box aspect ratio w/h rather than the raw width, so a person walking towards
or away from the camera (both sides grow or shrink together) does not look like a gesture.
The "narrow" reference is a low percentile of the recent aspect ratios (the person's arms are
down most of the time). With hysteresis:
    wide   when aspect >= widen_ratio  * reference
    narrow when aspect <= narrow_ratio * reference
one oscillation = narrow -> wide -> narrow, the wide phase lasting at most max_wide_s.
`cycles` oscillations within window_s (6 s) -> gesture. Times are in seconds (message stamps).
Arms change the width only: when the box height changes by more than max_height_change between
two frames (the person is being occluded, cut by the frame, walking out of a crop) or its centre
jumps by more than max_shift_fraction of its width, the count starts again.
Arms also move both sides of the box: out together, in together. When the width changes by more
than edge_check_fraction between two frames, the side that moved less must have moved at least
min_edge_balance of the mean of the two moves, the same way; otherwise that frame is left out,
and the next ones are compared with the last frame counted.
A box that grows or shrinks on one side only is the detector taking in, or leaving out,
something beside the person: close up, a box that flips between the person alone and the person
with what stands next to them would otherwise count as the gesture and stop the robot. Left out,
such a flip neither starts nor ends a wide phase. Leaving out (rather than starting the count
again) keeps a real gesture whose two sides move unevenly in a frame or two.
"""
import collections


class GestureDetector(object):
    """Counts width oscillations of one person's box; update() returns True once per gesture."""

    def __init__(self, cycles=3, window_s=6.0, widen_ratio=1.25, narrow_ratio=1.10,
                 max_wide_s=3.0, reference_percentile=20.0, min_samples=4, max_height_change=0.2,
                 max_shift_fraction=0.35, min_edge_balance=0.2, edge_check_fraction=0.1):
        if not 1.0 < narrow_ratio < widen_ratio:
            raise ValueError("need 1 < narrow_ratio < widen_ratio")
        self.cycles = int(cycles)
        self.window_s = float(window_s)
        self.widen_ratio = float(widen_ratio)
        self.narrow_ratio = float(narrow_ratio)
        self.max_wide_s = float(max_wide_s)
        self.reference_percentile = float(reference_percentile)
        self.min_samples = int(min_samples)
        self.max_height_change = float(max_height_change)
        self.max_shift_fraction = float(max_shift_fraction)
        self.min_edge_balance = float(min_edge_balance)
        self.edge_check_fraction = float(edge_check_fraction)
        self.reset()

    def reset(self):
        self._samples = collections.deque()  # (t_s, aspect)
        self._wide_since_s = None  # time the current wide phase began, None when narrow
        self._cycle_times_s = collections.deque()
        self._last_box = None  # (cx_px, w_px, h_px) of the previous frame
        self._accepted_box = None  # ... of the latest frame fed to the count
        self._left_out_since_s = None  # first of the frames left out since then

    @property
    def cycle_count(self):
        """Oscillations completed inside the window so far."""
        return len(self._cycle_times_s)

    def _reference(self):
        values = sorted(a for _, a in self._samples)
        k = int(round(self.reference_percentile / 100.0 * (len(values) - 1)))
        return values[k]

    def _both_sides_moved(self, last, cx_px, width_px):
        """False when the width changed by more than edge_check_fraction since `last` (cx, w, h)
        with one side of the box (nearly) still or moving the other way."""
        if cx_px is None or last[0] is None:
            return True
        dw = width_px - last[1]
        if abs(dw) <= self.edge_check_fraction * last[1]:
            return True
        # each side's move is |dw|/2 -+ |d centre|: the slower one, as a share of the mean
        balance = 1.0 - 2.0 * abs(cx_px - last[0]) / abs(dw)
        return balance >= self.min_edge_balance

    def update(self, t_s, width_px, height_px, cx_px=None):
        """Feed the box of one frame (cx_px: its centre, optional). True when this frame
        completes the gesture."""
        if not (width_px > 0 and height_px > 0):
            return False
        last, self._last_box = self._last_box, (cx_px, width_px, height_px)
        if last is not None:
            height_change = abs(height_px - last[2]) / last[2]
            shift = abs(cx_px - last[0]) if cx_px is not None and last[0] is not None else 0.0
            if height_change > self.max_height_change or shift > self.max_shift_fraction * min(width_px, last[1]):
                self.reset()
                self._last_box = self._accepted_box = (cx_px, width_px, height_px)
                return False
        if self._accepted_box is not None and not self._both_sides_moved(self._accepted_box, cx_px, width_px):
            # not arms: left out, and later frames are compared with the last one fed, until
            # the box has stayed like this for max_wide_s (then the count starts again from it)
            if self._left_out_since_s is None:
                self._left_out_since_s = t_s
            elif t_s - self._left_out_since_s > self.max_wide_s:
                self.reset()
                self._last_box = self._accepted_box = (cx_px, width_px, height_px)
            return False
        self._accepted_box, self._left_out_since_s = (cx_px, width_px, height_px), None
        aspect = float(width_px) / float(height_px)
        self._samples.append((t_s, aspect))
        while self._samples and self._samples[0][0] < t_s - self.window_s:
            self._samples.popleft()
        while self._cycle_times_s and self._cycle_times_s[0] < t_s - self.window_s:
            self._cycle_times_s.popleft()
        if len(self._samples) < self.min_samples:
            return False
        ratio = aspect / self._reference()
        if self._wide_since_s is None:
            if ratio >= self.widen_ratio:
                self._wide_since_s = t_s
        elif ratio <= self.narrow_ratio:
            if t_s - self._wide_since_s <= self.max_wide_s:
                self._cycle_times_s.append(t_s)
            self._wide_since_s = None
        if len(self._cycle_times_s) >= self.cycles:
            self.reset()
            return True
        return False

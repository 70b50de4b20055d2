"""Safety checks of the vision side while following, from boxes in 640x480 pixels
(src/workshop/docs/follow_me.md).

collision_probability: another object (any class, not the target) close to the robot and in its
    path. Closeness comes from the bottom edge of its box (the lower in the image, the nearer on
    the floor), the path from how much of the box lies in the central corridor the robot drives
    through. p = closeness x corridor overlap, in 0..1.
switch_probability: another person about to be confused with the target: 1 when their centroids
    coincide, 0 when they are further apart than the mean of the two widths (the boxes no longer
    overlap horizontally), linear in between (vertical distance counts too).
TargetSwitchMonitor: an actual switch is declared when, right after a close encounter
    (switch probability above a level), the target's track or the other person's track is lost
    or the target's box jumps: the tracker can no longer tell which person it is following.
"""
import math


def _clamp01(x):
    return 0.0 if x < 0.0 else 1.0 if x > 1.0 else x


def collision_probability(box, near_bottom_px=400.0, danger_bottom_px=465.0,
                          corridor_left_px=200.0, corridor_right_px=440.0):
    """Probability (0..1) that the object in `box` is in the robot's way and close."""
    closeness = _clamp01((box.bottom_px - near_bottom_px) / (danger_bottom_px - near_bottom_px))
    overlap_px = min(box.right_px, corridor_right_px) - max(box.left_px, corridor_left_px)
    corridor = _clamp01(overlap_px / min(box.w_px, corridor_right_px - corridor_left_px))
    return closeness * corridor


def switch_probability(target_box, other_box):
    """Probability (0..1) that other_box's person is about to be taken for the target."""
    scale_x = 0.5 * (target_box.w_px + other_box.w_px)
    scale_y = 0.5 * (target_box.h_px + other_box.h_px)
    if scale_x <= 0 or scale_y <= 0:
        return 0.0
    dx = abs(target_box.cx_px - other_box.cx_px) / scale_x
    dy = abs(target_box.cy_px - other_box.cy_px) / scale_y
    return _clamp01(1.0 - math.hypot(dx, dy))


class TargetSwitchMonitor(object):
    """Turns per-frame switch probabilities into warnings and a detected actual switch.

    warn_probability: above it, update() reports a warning.
    encounter_probability: above it a close encounter begins; if during it (or within
        encounter_memory_frames after) a track involved is lost, or the target's centroid jumps
        by more than jump_fraction of its width in one frame, update() reports a switch.
    """

    def __init__(self, warn_probability=0.5, encounter_probability=0.6,
                 encounter_memory_frames=5, jump_fraction=0.6):
        self.warn_probability = float(warn_probability)
        self.encounter_probability = float(encounter_probability)
        self.encounter_memory_frames = int(encounter_memory_frames)
        self.jump_fraction = float(jump_fraction)
        self.reset()

    def reset(self):
        self._encounter_ids = set()
        self._frames_since_encounter = None
        self._last_target_box = None

    @property
    def in_encounter(self):
        """True during a close encounter and for encounter_memory_frames after it."""
        return self._frames_since_encounter is not None

    def update(self, target_track, person_tracks):
        """One frame. target_track: the target's Track; person_tracks: all person tracks (id -> Track).

        Returns (max switch probability, warn: bool, switched: bool).
        """
        target_box = target_track.box
        p_max = 0.0
        close_ids = set()
        for tid, track in person_tracks.items():
            if tid == target_track.track_id or not track.matched or not target_track.matched:
                continue
            p = switch_probability(target_box, track.box)
            p_max = max(p_max, p)
            if p >= self.encounter_probability:
                close_ids.add(tid)
        switched = False
        if self._frames_since_encounter is not None:
            lost_other = any(tid not in person_tracks or not person_tracks[tid].matched
                             for tid in self._encounter_ids)
            lost_target = not target_track.matched
            jumped = False
            if target_track.matched and self._last_target_box is not None:
                jump = math.hypot(target_box.cx_px - self._last_target_box.cx_px,
                                  target_box.cy_px - self._last_target_box.cy_px)
                jumped = jump > self.jump_fraction * max(self._last_target_box.w_px, 1.0)
            switched = lost_other or lost_target or jumped
        if close_ids:
            self._encounter_ids |= close_ids
            self._frames_since_encounter = 0
        elif self._frames_since_encounter is not None:
            self._frames_since_encounter += 1
            if self._frames_since_encounter > self.encounter_memory_frames:
                self._encounter_ids = set()
                self._frames_since_encounter = None
        if target_track.matched:
            self._last_target_box = target_box
        return p_max, p_max >= self.warn_probability, switched

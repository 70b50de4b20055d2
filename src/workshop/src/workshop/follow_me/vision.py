"""The vision side of follow-me as one ROS-free object (SPEC 7.1): detections in, commands out.

    WAITING   --gesture by a person (or "activate" from outside)-->  FOLLOWING that person
    FOLLOWING --gesture by the target, "deactivate"/"emergency_stop" from outside,
                target lost (> 30 frames), actual target switch-->   WAITING (sends stop)

While following, every frame in which the target is seen gives one command from
VisionCommandRules, unless a safety check overrides it (collision -> stop). Frames in which the
target is briefly missing send nothing: the robot holds its last command for a moment and then
stops by itself, and its 3 s watchdog stops it for good if the vision side goes silent.
"""
from . import protocol
from .gesture import GestureDetector
from .safety import TargetSwitchMonitor, collision_probability
from .tracker import CentroidTracker
from .vision_rules import VisionCommandRules, scale_box_to_reference

WAITING = "waiting"
FOLLOWING = "following"


class FrameResult(object):
    """What one frame produced: commands to send [(name, angle_deg or None)], log events."""

    __slots__ = ("commands", "events", "state", "target_id", "collision_p", "switch_p", "target_box")

    def __init__(self):
        self.commands = []
        self.events = []
        self.state = WAITING
        self.target_id = None
        self.collision_p = 0.0
        self.switch_p = 0.0
        self.target_box = None


class FollowMeVision(object):
    """Tracker + gesture + safety + command rules.

    person_class_id: class id of "person" in the detector's labels (1 in the SSD COCO list).
    min_score: detections below this confidence are ignored (0.65 in the thesis).
    collision_stop_probability / collision_warn_probability: collision check levels.
    acquire_timeout_s: after an outside "activate", how long to wait for a person to appear.
    tracker_kw, gesture_kw, rules_kw, switch_kw: keyword arguments of the parts.
    """

    def __init__(self, person_class_id=1, min_score=0.65, collision_stop_probability=0.8,
                 collision_warn_probability=0.5, acquire_timeout_s=5.0, tracker_kw=None,
                 gesture_kw=None, rules_kw=None, switch_kw=None):
        self.person_class_id = int(person_class_id)
        self.min_score = float(min_score)
        self.collision_stop_probability = float(collision_stop_probability)
        self.collision_warn_probability = float(collision_warn_probability)
        self.acquire_timeout_s = float(acquire_timeout_s)
        self._gesture_kw = dict(gesture_kw or {})
        self.tracker = CentroidTracker(**(tracker_kw or {}))
        self.rules = VisionCommandRules(**(rules_kw or {}))
        self.switch_monitor = TargetSwitchMonitor(**(switch_kw or {}))
        self.gestures = {}  # track id -> GestureDetector
        self.state = WAITING
        self.target_id = None
        self._acquire_since_s = None

    # -- outside commands (a teacher's mosquitto_pub, the test) ---------------------------------
    def on_external_command(self, name, now_s):
        """React to a command someone else sent on robot/control. Returns log events."""
        if name == protocol.ACTIVATE and self.state == WAITING:
            self._start_following(None, now_s)
            return ["activate received: following the most prominent person"]
        if name in (protocol.DEACTIVATE, protocol.EMERGENCY_STOP) and self.state == FOLLOWING:
            self._stop_following()
            return ["%s received: back to waiting" % name]
        return []

    def _start_following(self, track_id, now_s):
        self.state = FOLLOWING
        self.target_id = track_id
        self._acquire_since_s = now_s if track_id is None else None
        self.rules.reset()
        self.switch_monitor.reset()

    def _stop_following(self):
        self.state = WAITING
        self.target_id = None
        self._acquire_since_s = None

    # -- frames ------------------------------------------------------------------------------
    def process(self, now_s, boxes, image_width_px=640, image_height_px=480):
        """One detection frame. boxes: Box list in image pixels (any class). Returns FrameResult."""
        res = FrameResult()
        boxes = [scale_box_to_reference(b, image_width_px, image_height_px)
                 for b in boxes if b.is_valid() and b.score >= self.min_score]
        people = [b for b in boxes if b.class_id == self.person_class_id]
        others = [b for b in boxes if b.class_id != self.person_class_id]
        tracks = self.tracker.update(people)
        for tid in self.tracker.dropped_ids:
            self.gestures.pop(tid, None)

        gesture_ids = []
        for tid, track in tracks.items():
            if not track.matched:
                continue
            detector = self.gestures.get(tid)
            if detector is None:
                detector = self.gestures[tid] = GestureDetector(**self._gesture_kw)
            if detector.update(now_s, track.box.w_px, track.box.h_px):
                gesture_ids.append(tid)

        if self.state == WAITING:
            if gesture_ids:
                tid = gesture_ids[0]
                self._start_following(tid, now_s)
                res.commands.append((protocol.ACTIVATE, None))
                res.events.append("activation gesture by person %d: following it" % tid)
        else:
            self._follow(now_s, tracks, others, gesture_ids, res)
        res.state = self.state
        res.target_id = self.target_id
        return res

    def _follow(self, now_s, tracks, others, gesture_ids, res):
        if self.target_id is None:
            candidates = [t for t in tracks.values() if t.matched]
            if not candidates:
                if now_s - self._acquire_since_s > self.acquire_timeout_s:
                    self._stop_following()
                    res.commands.append((protocol.STOP, None))
                    res.events.append("no person to follow after activate: back to waiting")
                return
            target = max(candidates, key=lambda t: t.box.w_px * t.box.h_px)
            self.target_id = target.track_id
            res.events.append("following person %d" % target.track_id)
        if self.target_id not in tracks:
            self._stop_following()
            res.commands.append((protocol.STOP, None))
            res.events.append("target lost: stop, back to waiting")
            return
        target = tracks[self.target_id]
        if self.target_id in gesture_ids:
            self._stop_following()
            res.commands.append((protocol.STOP, None))
            res.commands.append((protocol.DEACTIVATE, None))
            res.events.append("deactivation gesture by the target: stop, back to waiting")
            return
        switch_p, warn, switched = self.switch_monitor.update(target, tracks)
        res.switch_p = switch_p
        if switched:
            self._stop_following()
            res.commands.append((protocol.STOP, None))
            res.events.append("target switch detected: abort, stop, back to waiting")
            return
        if warn:
            res.events.append("warning: another person close to the target (switch p=%.2f)" % switch_p)
        if not target.matched:
            return  # briefly missing: send nothing, the robot holds then stops by itself
        res.target_box = target.box
        obstacles = others + [t.box for tid, t in tracks.items()
                              if tid != self.target_id and t.matched]
        collision_p = max([collision_probability(b) for b in obstacles] or [0.0])
        res.collision_p = collision_p
        if collision_p >= self.collision_stop_probability:
            res.commands.append((protocol.STOP, None))
            res.events.append("collision risk p=%.2f: stop" % collision_p)
            return
        if collision_p >= self.collision_warn_probability:
            res.events.append("warning: object close to the path (collision p=%.2f)" % collision_p)
        cmd = self.rules.command_for(target.box, now_s)
        if cmd is not None:
            res.commands.append(cmd)

"""Why a driving node is (not) moving: the typed value each control law returns (ROS-free).

A node logs one line each time the reason changes (morbot_common.law_node), so comparing these
values, not the text of the message, decides what is new: "no target in view" followed by "the
detector went silent" is two lines even though both stop the robot.
"""
import enum


class StopReason(str, enum.Enum):
    """str-valued: the value is the short text of the log line."""

    DRIVING = "following"
    WAITING = "waiting for the first input"       # start-up: INFO, not a warning
    NO_IMAGE_SIZE = "no image size yet"           # start-up too
    STALE_INPUT = "input too old"
    INPUT_SILENT = "input went silent"            # the detector/segmenter/camera died
    NO_TARGET = "no target in view"
    NO_FLOOR = "no floor seen"
    DEAD_END = "floor ends ahead"
    BAD_INPUT = "input is not usable"
    NO_LINE = "no line in view"
    NO_FACE = "no face in view"
    TARGET_IN_VIEW = "target in view"
    RECORDING = "recording the reference"
    SEARCHING = "turning in place to look for floor"  # seg_drive's search_turn option
    GAVE_UP = "gave up: no floor found in a full turn"
    HOLDING = "target close: holding still, facing it"  # FTL up close

    @property
    def quiet(self):
        """True for the normal states (driving, start-up): logged as INFO, not as a warning."""
        return self in (StopReason.DRIVING, StopReason.WAITING, StopReason.NO_IMAGE_SIZE,
                        StopReason.RECORDING, StopReason.TARGET_IN_VIEW,
                        StopReason.HOLDING)

    def __str__(self):
        return self.value

"""The Floor Is NOT Lava (SPEC 5.3): drive towards the floor's centroid (ROS-free).

With (cx, cy) the centroid of the floor region in image pixels (x right, y down) and (W/2, H) the
bottom centre of the image (where the robot stands):

    distance  = hypot(cx - W/2, cy - H)                 # px
    distance < safety_distance_px (80)  -> stop          # little floor left ahead: a dead end
    linear.x  = clamp(linear_gain * distance, 0, max_linear)        # 0.002 per px, max 1
    angular.z = angular_gain * (W/2 - cx) / W                         # 0.9; floor left -> turn left

On the JetBot both are motor values (left = x - z, right = x + z, each in [-1, 1]).
No floor (an empty cloud), no image size yet, or a centroid that is not a finite number -> stop.
"""
import math

from morbot_common.stop_reason import StopReason

# The original workshop script's constants.
ORIGINAL_SAFETY_DISTANCE_PX = 80.0
ORIGINAL_LINEAR_GAIN = 0.002
ORIGINAL_MAX_LINEAR = 1.0
ORIGINAL_ANGULAR_GAIN = 0.9


class FloorDriveLaw:
    """compute(centroid, width_px, height_px) -> (linear_x, angular_z, reason).

    safety_distance_px: centroid closer than this to the bottom centre -> stop (px).
    linear_gain: linear.x per px of distance; max_linear: its upper limit (motor units).
    angular_gain: angular.z per unit of (W/2 - cx)/W.
    max_angular: |angular.z| limit (the original has none: inf).
    reason: a StopReason (DRIVING while driving); last_detail: its text for the log line.
    """

    def __init__(self, safety_distance_px=ORIGINAL_SAFETY_DISTANCE_PX,
                 linear_gain=ORIGINAL_LINEAR_GAIN, max_linear=ORIGINAL_MAX_LINEAR,
                 angular_gain=ORIGINAL_ANGULAR_GAIN, max_angular=math.inf):
        self.safety_distance_px = float(safety_distance_px)
        self.linear_gain = float(linear_gain)
        self.max_linear = float(max_linear)
        self.angular_gain = float(angular_gain)
        self.max_angular = float(max_angular)
        self.last_detail = ""

    def compute(self, centroid_px, width_px, height_px):
        if not width_px or not height_px or width_px <= 0 or height_px <= 0:
            return self._stop(StopReason.NO_IMAGE_SIZE)
        if centroid_px is None:
            return self._stop(StopReason.NO_FLOOR)
        cx, cy = float(centroid_px[0]), float(centroid_px[1])
        if not (math.isfinite(cx) and math.isfinite(cy)):
            return self._stop(StopReason.BAD_INPUT, "floor centroid is not a finite number")
        half_w = width_px / 2.0
        distance_px = math.hypot(cx - half_w, cy - height_px)
        if distance_px < self.safety_distance_px:
            return self._stop(StopReason.DEAD_END, "%.0f px ahead (< %.0f px)" % (
                distance_px, self.safety_distance_px))
        linear = min(max(self.linear_gain * distance_px, 0.0), self.max_linear)
        angular = self.angular_gain * (half_w - cx) / float(width_px)
        angular = max(-self.max_angular, min(self.max_angular, angular))
        self.last_detail = ""
        return linear, angular, StopReason.DRIVING

    def _stop(self, reason, detail=""):
        self.last_detail = detail
        return 0.0, 0.0, reason

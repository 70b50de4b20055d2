"""Robot motion models of the simulator (ROS-free).

Two models, both driven by the three Twist components a /cmd_vel carries:

* ``JetBotModel``: the Twist is mixed into left/right motor values exactly as the real
  jetbot_controller does (``jetbot_control_node.mixing.twist_to_motors``), each motor value times
  the maximum wheel speed gives a wheel speed, and differential drive turns the wheel speeds into
  a forward speed and a yaw rate (``motors_to_body_velocity``). linear.y is ignored: a JetBot
  cannot move sideways.
* ``MecanumModel``: the ROSMASTER X3 takes linear.x, linear.y (m/s) and angular.z (rad/s)
  directly, clamped to the X3 limits (vx, vy +-1.0 m/s, wz +-5 rad/s).

Poses are (x_m, y_m, yaw_rad) in the world frame (x east, y north, yaw counter-clockwise from +x,
REP 103); body velocities are (v_mps forward, vy_mps to the left, wz_radps counter-clockwise).
``integrate`` advances a pose by the exact solution for a body velocity held constant over dt,
so the result does not depend on the step size.
"""
import math

from jetbot_control_node.mixing import (JETBOT_MAX_WHEEL_SPEED_MPS, JETBOT_WHEEL_SEPARATION_M,
                                        clamp, is_finite_twist, motors_to_body_velocity,
                                        twist_to_motors)

X3_MAX_VX_MPS = 1.0
X3_MAX_VY_MPS = 1.0
X3_MAX_WZ_RADPS = 5.0


def normalize_angle(angle_rad):
    """Wraps an angle into [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


class JetBotModel:
    """Differential drive with the JetBot's mixing; defaults are the real JetBot's values."""

    name = "jetbot"
    # Chassis footprint (m) used for floor checks, and the radius used for collisions.
    length_m = 0.16
    width_m = 0.13
    radius_m = 0.09

    def __init__(self, max_wheel_speed_mps=JETBOT_MAX_WHEEL_SPEED_MPS,
                 wheel_separation_m=JETBOT_WHEEL_SEPARATION_M, motor_limit=1.0):
        if max_wheel_speed_mps <= 0 or wheel_separation_m <= 0:
            raise ValueError("wheel speed and separation must be positive")
        self.max_wheel_speed_mps = float(max_wheel_speed_mps)
        self.wheel_separation_m = float(wheel_separation_m)
        self.motor_limit = float(motor_limit)

    def body_velocity(self, linear_x, linear_y, angular_z):
        """Twist components -> (v_mps, vy_mps, wz_radps); non-finite input gives a standstill."""
        if not is_finite_twist(linear_x, linear_y, angular_z):
            return 0.0, 0.0, 0.0
        left, right = twist_to_motors(linear_x, angular_z, self.motor_limit)
        v, wz = motors_to_body_velocity(left, right, self.max_wheel_speed_mps,
                                        self.wheel_separation_m)
        return v, 0.0, wz


class MecanumModel:
    """Holonomic base (ROSMASTER X3): vx, vy in m/s and wz in rad/s, clamped to its limits."""

    name = "mecanum"
    length_m = 0.30
    width_m = 0.24
    radius_m = 0.17

    def __init__(self, max_vx_mps=X3_MAX_VX_MPS, max_vy_mps=X3_MAX_VY_MPS,
                 max_wz_radps=X3_MAX_WZ_RADPS):
        self.max_vx_mps = float(max_vx_mps)
        self.max_vy_mps = float(max_vy_mps)
        self.max_wz_radps = float(max_wz_radps)

    def body_velocity(self, linear_x, linear_y, angular_z):
        """Twist components -> clamped (v_mps, vy_mps, wz_radps); non-finite gives a standstill."""
        if not is_finite_twist(linear_x, linear_y, angular_z):
            return 0.0, 0.0, 0.0
        return (clamp(float(linear_x), -self.max_vx_mps, self.max_vx_mps),
                clamp(float(linear_y), -self.max_vy_mps, self.max_vy_mps),
                clamp(float(angular_z), -self.max_wz_radps, self.max_wz_radps))


MODELS = {"jetbot": JetBotModel, "mecanum": MecanumModel}


def make_model(name, **params):
    """Builds a model by name ('jetbot' or 'mecanum'); unknown names raise ValueError."""
    try:
        cls = MODELS[name]
    except KeyError:
        raise ValueError("unknown robot model %r (known: %s)" % (name, ", ".join(sorted(MODELS))))
    return cls(**params)


def integrate(pose, body_velocity, dt_s):
    """Exact pose after dt_s seconds at a constant body velocity.

    pose: (x_m, y_m, yaw_rad); body_velocity: (v_mps, vy_mps, wz_radps) in the body frame.
    Returns the new (x_m, y_m, yaw_rad), yaw wrapped into [-pi, pi).
    """
    x, y, yaw = pose
    v, vy, wz = body_velocity
    if abs(wz) < 1e-9:
        c, s = math.cos(yaw), math.sin(yaw)
        return x + (v * c - vy * s) * dt_s, y + (v * s + vy * c) * dt_s, normalize_angle(yaw)
    yaw1 = yaw + wz * dt_s
    # Integrals of cos and sin of the heading over the step.
    int_cos = (math.sin(yaw1) - math.sin(yaw)) / wz
    int_sin = -(math.cos(yaw1) - math.cos(yaw)) / wz
    return (x + v * int_cos - vy * int_sin,
            y + v * int_sin + vy * int_cos,
            normalize_angle(yaw1))

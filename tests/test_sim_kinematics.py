"""sim_bot motion: the simulated robots move as the analytic kinematics say
(src/sim_bot/README.md, docs/rosmaster_protocol.md)."""
import math

import pytest

from sim_bot.kinematics import JetBotModel, MecanumModel, integrate, make_model
from sim_bot.sim import Simulation
from sim_bot.world import World, load_world

DT = 0.01


def _open_world(robot="jetbot"):
    """A world with no walls: only kinematics matter."""
    return World({"name": "open", "robot": robot, "bounds": [-20, -20, 20, 20]})


def _drive(sim, cmd, seconds, dt=DT):
    for _ in range(int(round(seconds / dt))):
        sim.set_command(*cmd)
        sim.step(dt)
    return sim.robot_pose


def test_jetbot_straight_line_covers_motor_value_times_max_wheel_speed():
    sim = Simulation(_open_world(), JetBotModel(), start_pose=(0.0, 0.0, 0.0))
    x, y, yaw = _drive(sim, (0.5, 0.0, 0.0), 2.0)
    assert x == pytest.approx(0.5 * 0.63 * 2.0, abs=1e-9)
    assert y == pytest.approx(0.0, abs=1e-12) and yaw == pytest.approx(0.0, abs=1e-12)


def test_jetbot_turns_in_place_at_the_rate_the_wheel_separation_gives():
    sim = Simulation(_open_world(), JetBotModel(), start_pose=(1.0, 2.0, 0.0))
    # angular.z 0.2 -> motors (-0.2, +0.2) -> wheels -/+0.126 m/s -> 2.52 rad/s, counter-clockwise.
    x, y, yaw = _drive(sim, (0.0, 0.0, 0.2), 1.0)
    assert (x, y) == (pytest.approx(1.0, abs=1e-12), pytest.approx(2.0, abs=1e-12))
    assert yaw == pytest.approx(2.52, abs=1e-9)
    assert sim.body_velocity[2] == pytest.approx(2.52)


def test_jetbot_arc_has_the_analytic_radius():
    model = JetBotModel()
    # Twist (0.5, 0.1): motors (0.4, 0.6) -> v = 0.315 m/s, w = 1.26 rad/s -> radius 0.25 m.
    v, _, w = model.body_velocity(0.5, 0.0, 0.1)
    radius = v / w
    assert radius == pytest.approx(0.25)
    sim = Simulation(_open_world(), model, start_pose=(0.0, 0.0, 0.0))
    for _ in range(int(round(math.pi / w / DT))):          # half a circle
        sim.set_command(0.5, 0.0, 0.1)
        sim.step(DT)
        x, y, _ = sim.robot_pose
        assert math.hypot(x, y - radius) == pytest.approx(radius, abs=1e-9)
    x, y, yaw = sim.robot_pose
    # Half a circle counter-clockwise from the origin heading east: at (0, 2R) heading west.
    assert x == pytest.approx(0.0, abs=2e-3) and y == pytest.approx(0.5, abs=1e-3)
    assert abs(abs(yaw) - math.pi) < 0.02


def test_mecanum_moves_sideways_without_turning():
    sim = Simulation(_open_world("mecanum"), MecanumModel(), start_pose=(0.0, 0.0, math.pi / 2))
    # Facing north, +linear.y (left) is west.
    x, y, yaw = _drive(sim, (0.0, 0.3, 0.0), 2.0)
    assert x == pytest.approx(-0.6, abs=1e-9) and y == pytest.approx(0.0, abs=1e-9)
    assert yaw == pytest.approx(math.pi / 2, abs=1e-12)


def test_mecanum_clamps_to_the_x3_limits_and_jetbot_ignores_linear_y():
    assert MecanumModel().body_velocity(2.0, -3.0, 10.0) == (1.0, -1.0, 5.0)
    v, vy, _ = JetBotModel().body_velocity(0.0, 0.8, 0.0)
    assert v == 0.0 and vy == 0.0


def test_exact_integration_does_not_depend_on_the_step_size():
    fine = coarse = (0.0, 0.0, 0.3)
    for _ in range(1000):
        fine = integrate(fine, (0.4, 0.1, 0.7), 0.001)
    for _ in range(10):
        coarse = integrate(coarse, (0.4, 0.1, 0.7), 0.1)
    assert fine == pytest.approx(coarse, abs=1e-9)


def test_a_stale_command_stops_the_robot_after_the_timeout():
    sim = Simulation(_open_world(), JetBotModel(), start_pose=(0.0, 0.0, 0.0), cmd_timeout_s=0.5)
    sim.set_command(1.0, 0.0, 0.0)
    for _ in range(200):            # 2 s without a new command
        sim.step(DT)
    x, _, _ = sim.robot_pose
    assert x == pytest.approx(0.63 * 0.5, abs=0.63 * DT + 1e-9)
    assert sim.body_velocity == (0.0, 0.0, 0.0)


def test_a_nan_or_infinite_command_is_rejected_and_stops_the_robot():
    sim = Simulation(_open_world(), JetBotModel(), start_pose=(0.0, 0.0, 0.0))
    _drive(sim, (0.5, 0.0, 0.0), 0.5)
    assert sim.set_command(float("nan"), 0.0, 0.0) is False
    sim.step(DT)
    assert sim.body_velocity == (0.0, 0.0, 0.0)
    assert sim.set_command(0.2, 0.0, float("inf")) is False
    assert sim.rejected_commands == 2


def test_the_robot_stops_at_a_wall_and_reports_the_collision():
    world = load_world("empty_room")          # walls at x = +-2.5
    sim = Simulation(world, make_model("jetbot"), start_pose=(1.5, 0.0, 0.0))
    x, _, _ = _drive(sim, (1.0, 0.0, 0.0), 4.0)
    assert sim.collision is True and sim.collision_count == 1
    assert 2.5 - world.robot_radius_m - 0.01 <= x <= 2.5 - world.robot_radius_m + 1e-9
    # Backing away is allowed and clears the flag.
    _drive(sim, (-0.5, 0.0, 0.0), 0.5)
    assert sim.collision is False and sim.robot_pose[0] < x - 0.1


def test_reset_returns_to_the_start_pose_and_zero_odometry():
    sim = Simulation(_open_world(), JetBotModel(), start_pose=(1.0, -1.0, 0.5))
    _drive(sim, (0.4, 0.0, 0.1), 1.0)
    assert sim.odom_pose()[0] > 0.1
    sim.reset()
    assert sim.robot_pose == (1.0, -1.0, 0.5) and sim.t_s == 0.0
    assert sim.odom_pose() == pytest.approx((0.0, 0.0, 0.0))


def test_odometry_is_relative_to_the_start_pose():
    sim = Simulation(_open_world(), JetBotModel(), start_pose=(2.0, 1.0, math.pi / 2))
    _drive(sim, (0.5, 0.0, 0.0), 1.0)         # north in the world = +x in odom
    ox, oy, oyaw = sim.odom_pose()
    assert ox == pytest.approx(0.315, abs=1e-9) and oy == pytest.approx(0.0, abs=1e-9)
    assert oyaw == pytest.approx(0.0, abs=1e-12)

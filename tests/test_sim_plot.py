"""The demo's trajectory plot reads as a timeline: time markers on both paths, the distance panel."""
import math

import cv2
import numpy as np

from sim_bot.floor_map import FloorMap
from sim_bot.kinematics import make_model
from sim_bot.plot import (marker_indices, marker_labels, marker_period_s, save_trajectory_plot,
                          target_distances_m)
from sim_bot.sim import Simulation
from sim_bot.world import load_world


def test_marker_period_keeps_at_most_a_dozen_markers():
    assert marker_period_s(10.0) == 1.0
    assert marker_period_s(40.0) == 5.0
    assert marker_period_s(60.0) == 5.0
    assert marker_period_s(61.0) == 10.0
    assert marker_period_s(1e6) == 300.0


def test_markers_fall_on_each_multiple_of_the_period_and_restart_after_a_reset():
    nan = float("nan")
    times = [0.0, 0.9, 1.0, 1.4, 2.05, 3.5, nan, 0.0, 0.5, 1.1]
    assert marker_indices(times, 1.0) == [2, 4, 5, 9]


def test_distance_is_robot_centre_to_target_centre_per_sample():
    trail = [(0.0, 0.0, 0.0, 0.0), (0.1, 1.0, 0.0, 0.0)]
    assert target_distances_m(trail, [(3.0, 4.0), (4.0, 4.0)]).tolist() == [5.0, 5.0]


def test_markers_of_a_robot_standing_still_share_one_label():
    trail = np.array([(0, 0, 0, 0), (5, 1.0, 0, 0), (10, 2.0, 0, 0), (15, 2.05, 0, 0), (20, 2.1, 0, 0)],
                     dtype=float)
    assert marker_labels(trail, [1, 2, 3, 4]) == [(1, "5 s"), (2, "10-20 s")]


def test_follow_run_plot_has_a_distance_panel_that_shows_the_gap_closing(tmp_path):
    world = load_world("room_person_walk")
    sim = Simulation(world, make_model("jetbot"))
    for _ in range(1000):                     # 10 s: turn to the person and drive up to 1 m
        _, tx, ty, _, _ = list(sim.target_poses())[0]
        rx, ry, yaw = sim.robot_pose
        bearing = math.atan2(math.sin(math.atan2(ty - ry, tx - rx) - yaw),
                             math.cos(math.atan2(ty - ry, tx - rx) - yaw))
        sim.set_command(min(0.5, 0.5 * (math.hypot(tx - rx, ty - ry) - 1.0)), 0.0, 2.0 * bearing)
        sim.step(0.01)
    dist = target_distances_m(sim.trail, sim.target_trails["person"])
    assert dist[0] > 2.5 and dist[-1] < 1.2
    path = save_trajectory_plot(world, FloorMap(world), sim, str(tmp_path / "follow.png"))
    img = cv2.imread(path)
    purple = _purple(img)
    rows = np.nonzero(purple.any(axis=1))[0]
    assert purple.sum() > 300
    assert rows.min() > 0.6 * img.shape[0]      # below the map: the distance panel
    empty = save_trajectory_plot(load_world("empty_room"), FloorMap(load_world("empty_room")),
                                 Simulation(load_world("empty_room"), make_model("jetbot")),
                                 str(tmp_path / "empty.png"))
    assert _purple(cv2.imread(empty)).sum() == 0  # no person, no distance panel


def _purple(img):
    """Pixels of matplotlib's tab:purple (148, 103, 189), the colour of the distance line."""
    return (np.abs(img[:, :, 0].astype(int) - 189) < 20) & (np.abs(img[:, :, 1].astype(int) - 103) < 20) \
        & (np.abs(img[:, :, 2].astype(int) - 148) < 20)

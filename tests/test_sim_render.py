"""sim_bot camera: floor points land on the analytic pixels (to 1 px), lines are seen in their HSV
colour range, walls/boxes/billboards hide each other correctly, and photos appear upright."""
import math

import cv2
import numpy as np
import pytest

from sim_bot.assets import load_photo
from sim_bot.renderer import PinholeCamera, Renderer
from sim_bot.world import World, load_world

from test_sim_world import HSV_RANGES


def _analytic_pixel(cam, dx_m, dy_m):
    """Pixel of a floor point dx_m ahead of and dy_m left of the lens (pitch-only pinhole)."""
    th = math.radians(cam.tilt_deg)
    h = cam.height_m
    z = dx_m * math.cos(th) + h * math.sin(th)
    u = cam.cx - cam.f_px * dy_m / z
    v = cam.cy + cam.f_px * (h * math.cos(th) - dx_m * math.sin(th)) / z
    return u, v


def test_intrinsics_follow_the_field_of_view():
    cam = PinholeCamera(640, 480, 62.0)
    assert cam.f_px == pytest.approx(320.0 / math.tan(math.radians(31.0)))
    assert (cam.cx, cam.cy) == (319.5, 239.5)


def test_the_floor_point_on_the_optical_axis_projects_to_the_image_centre():
    cam = PinholeCamera(640, 480, 62.0, height_m=0.1, tilt_deg=25.0, forward_m=0.05)
    d = 0.05 + 0.1 / math.tan(math.radians(25.0))
    pix, depth = cam.project((0.0, 0.0, 0.0), [[d, 0.0, 0.0]])
    assert pix[0] == pytest.approx([319.5, 239.5], abs=1e-9) and depth[0] > 0


def test_rendered_floor_dots_land_on_the_analytic_pixels_to_one_pixel():
    # Red dots 1 cm wide painted on a plain floor, seen from a robot at (0.2, -0.1) heading 15 deg.
    pose = (0.2, -0.1, math.radians(15.0))
    cam_spec = {"height_m": 0.10, "tilt_deg": 22.0, "forward_m": 0.05}
    local = [(0.25, 0.0), (0.35, 0.08), (0.5, -0.12), (0.7, 0.2), (0.9, -0.3), (1.2, 0.1)]
    c, s = math.cos(pose[2]), math.sin(pose[2])
    lens = (pose[0] + 0.05 * c, pose[1] + 0.05 * s)
    dots = [(lens[0] + c * dx - s * dy, lens[1] + s * dx + c * dy) for dx, dy in local]
    world = World({"name": "dots", "bounds": [-1, -2, 3, 2], "camera": cam_spec,
                   "floor": {"color": [180, 180, 180], "texture": "none", "resolution_m": 0.001},
                   "lines": [{"points": [[x, y], [x + 1e-5, y]], "width_m": 0.015,
                              "color": [0, 0, 255]} for x, y in dots]})
    renderer = Renderer(world)
    img = renderer.render(pose)
    red = ((img[:, :, 2].astype(int) - img[:, :, 1]) > 30).astype(np.uint8)
    n, _, _, centroids = cv2.connectedComponentsWithStats(red)
    found = centroids[1:]
    assert n - 1 == len(dots)
    for dx, dy in local:
        u, v = _analytic_pixel(renderer.camera, dx, dy)
        nearest = np.min(np.hypot(found[:, 0] - u, found[:, 1] - v))
        assert nearest < 1.0, (dx, dy, u, v, nearest)
    # project() agrees with the analytic formula too.
    pix, _ = renderer.camera.project(pose, [[x, y, 0.0] for x, y in dots])
    expected = np.array([_analytic_pixel(renderer.camera, dx, dy) for dx, dy in local])
    assert np.allclose(pix, expected, atol=1e-6)


@pytest.mark.parametrize("colour", ["yellow", "black", "red", "blue"])
def test_the_line_ahead_is_seen_in_its_colour_range_centred_at_the_start(colour):
    world = load_world("line_track_" + colour)
    img = Renderer(world).render(world.start_pose)
    hsv = cv2.cvtColor(img, cv2.COLOR_BGR2HSV)
    mask = np.zeros(img.shape[:2], dtype=bool)
    for lo, hi in HSV_RANGES[colour]:
        mask |= cv2.inRange(hsv, np.array(lo), np.array(hi)) > 0
    bottom = mask[-120:]
    cols = np.nonzero(bottom)[1]
    assert bottom.mean() > 0.05                     # a 3 cm line is wide this close
    assert abs(cols.mean() - 319.5) < 10            # the robot starts on the line, along it
    # Nothing else in the image is mistaken for the line: one connected blob.
    n, _, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8))
    assert stats[1:, cv2.CC_STAT_AREA].max() > 0.97 * mask.sum()


def test_past_the_dead_end_no_line_is_seen():
    world = load_world("line_dead_end")              # the line ends at (0.4, 0.4), northwards
    img = Renderer(world).render((0.4, 0.6, math.pi / 2))
    hsv = cv2.cvtColor(img, cv2.COLOR_BGR2HSV)
    lo, hi = HSV_RANGES["yellow"][0]
    assert (cv2.inRange(hsv, np.array(lo), np.array(hi)) > 0).mean() < 0.001


def _solid_photo(tmp_path, bgr, name):
    path = tmp_path / name
    cv2.imwrite(str(path), np.full((100, 100, 3), bgr, dtype=np.uint8))
    return str(path)


def _occlusion_world(tmp_path, billboard_x):
    photo = _solid_photo(tmp_path, (255, 0, 255), "magenta.png")
    return World({"name": "occ", "bounds": [-1, -2, 4, 2],
                  "camera": {"height_m": 0.1, "tilt_deg": 0.0, "forward_m": 0.05},
                  "floor": {"color": [180, 180, 180], "texture": "none"},
                  "walls": [{"from": [3.5, -2], "to": [3.5, 2], "height_m": 1.0, "color": [0, 0, 200]}],
                  "boxes": [{"center": [1.0, 0.0], "size": [0.2, 0.6], "height_m": 0.3,
                             "color": [0, 200, 0]}],
                  "targets": [{"name": "p", "photo": photo, "height_m": 0.5, "width_m": 0.5,
                               "x": billboard_x, "y": 0.0}]})


def _magenta_fraction(img):
    return float(np.mean((img[:, :, 0] > 200) & (img[:, :, 1] < 60) & (img[:, :, 2] > 200)))


def test_a_box_hides_a_billboard_behind_it_and_not_one_in_front(tmp_path):
    for x_behind in (2.0, 3.0):
        world = _occlusion_world(tmp_path, x_behind)
        r = Renderer(world)
        img = r.render((0.0, 0.0, 0.0), [(world.targets[0], x_behind, 0.0, 1.0)])
        assert _magenta_fraction(img) == 0.0
        assert img[200, 320, 1] > 150 and img[200, 320, 0] < 50      # the green box face
    world = _occlusion_world(tmp_path, 0.6)
    img = Renderer(world).render((0.0, 0.0, 0.0), [(world.targets[0], 0.6, 0.0, 1.0)])
    assert _magenta_fraction(img) > 0.2
    assert tuple(img[240, 320]) == (255, 0, 255)


def test_a_billboard_beside_the_box_shows_and_the_wall_is_behind_everything(tmp_path):
    world = _occlusion_world(tmp_path, 2.0)
    img = Renderer(world).render((0.0, 0.0, 0.0), [(world.targets[0], 2.0, 1.0, 1.0)])
    assert _magenta_fraction(img) > 0.005
    # The far wall (red) right of the box, the box (green) in front of it in the middle.
    assert img[200, 560, 2] > 150 and img[200, 560, 1] < 60
    assert img[200, 320, 1] > 150 and img[200, 320, 2] < 60


def test_a_billboard_outside_the_room_is_hidden_by_the_wall(tmp_path):
    world = _occlusion_world(tmp_path, 3.8)
    img = Renderer(world).render((0.0, 0.0, 0.0), [(world.targets[0], 3.8, 1.0, 1.0)])
    assert _magenta_fraction(img) == 0.0


def test_a_photo_billboard_appears_upright_and_unmirrored():
    world = World({"name": "photo", "bounds": [-1, -2, 4, 2],
                   "camera": {"height_m": 0.45, "tilt_deg": 0.0, "forward_m": 0.0},
                   "floor": {"color": [180, 180, 180], "texture": "none"},
                   "targets": [{"name": "a", "photo": "astronaut", "height_m": 0.9, "x": 2.0, "y": 0.0}]})
    r = Renderer(world)
    pose = (0.0, 0.0, 0.0)
    target = world.targets[0]
    img = r.render(pose, [(target, 2.0, 0.0, 1.0)])
    pix, _ = r.camera.project(pose, r.billboard_quad(pose, target, 2.0, 0.0))
    x0, y0 = np.ceil(pix.min(axis=0)).astype(int) + 2
    x1, y1 = np.floor(pix.max(axis=0)).astype(int) - 2
    crop = img[y0:y1, x0:x1].astype(float)
    photo = load_photo("astronaut")
    full = cv2.resize(photo, (int(np.ptp(pix[:, 0])), int(np.ptp(pix[:, 1]))), interpolation=cv2.INTER_AREA)
    ox, oy = x0 - int(np.round(pix[:, 0].min())), y0 - int(np.round(pix[:, 1].min()))
    ref = full[oy:oy + crop.shape[0], ox:ox + crop.shape[1]].astype(float)
    diff = np.abs(crop - ref).mean()
    mirrored = np.abs(crop - ref[:, ::-1]).mean()
    flipped = np.abs(crop - ref[::-1]).mean()
    assert diff < 15.0 and mirrored > 2 * diff and flipped > 2 * diff


def test_looking_up_shows_sky_above_the_horizon_row():
    world = load_world("empty_room")
    world.walls = []
    cam = PinholeCamera(640, 480, 62.0, height_m=0.1, tilt_deg=-10.0)
    r = Renderer(world, cam)
    img = r.render((0.0, 0.0, 0.0))
    horizon = int(cam.horizon_row())
    assert horizon > 100
    assert np.all(img[: horizon - 1] == np.array(world.sky_bgr, dtype=np.uint8))
    assert not np.all(img[horizon + 5:] == np.array(world.sky_bgr, dtype=np.uint8))


def test_a_photo_path_is_found_beside_the_world_file(tmp_path):
    (tmp_path / "photos").mkdir()
    cv2.imwrite(str(tmp_path / "photos" / "green.png"), np.full((80, 40, 3), (0, 255, 0), np.uint8))
    world_file = tmp_path / "w.yaml"
    world_file.write_text(
        "name: w\nbounds: [-1, -2, 4, 2]\ncamera: {tilt_deg: 0}\n"
        "floor: {color: [180, 180, 180], texture: none}\n"
        "targets:\n  - {name: g, photo: photos/green.png, height_m: 0.4, x: 1.0, y: 0.0}\n")
    world = load_world(str(world_file))
    r = Renderer(world)
    assert r.photo_size_m(world.targets[0]) == pytest.approx((0.2, 0.4))
    img = r.render((0.0, 0.0, 0.0), [(world.targets[0], 1.0, 0.0, 1.0)])
    assert tuple(img[240, 320]) == (0, 255, 0)

"""Frames with a known floor for the segnet tests (ROS-free helpers, not a test module).

* sim frames: sim_bot's own renderer draws a world from a robot pose; the ground-truth floor mask
  is exact: a pixel is floor when its ray hits the ground plane on drivable floor
  (World.floor_mask) and nothing vertical (wall, box, person) is drawn over it there (the frame
  equals a render of the same world with walls, boxes and targets removed).
* real photographs: the Middlebury 2014 "Motorcycle" scene that ships in scikit-image
  (skimage.data.stereo_motorcycle(), left image, 741x500, a concrete garage floor). Its reference
  floor mask is not drawn by hand but measured: the dataset's ground-truth disparity is fitted
  with a plane on the floor (least squares, refitted on its inliers), and pixels within
  PLANE_TOL_PX of that plane are floor; pixels without ground truth (NaN, ~7 %) are excluded
  from the IoU. Source: Scharstein et al., GCPR 2014, distributed inside the scikit-image
  wheel (scikit-image is BSD-3-Clause; Middlebury asks users of the data to cite the paper).
"""
import copy

import numpy as np

PLANE_TOL_PX = 1.5


def segmenter_for(world, **overrides):
    """An appearance segmenter that knows the world's camera mount (as the node's params do)."""
    from segnet.appearance import AppearanceConfig, AppearanceFloorSegmenter

    cam = world.camera
    kw = dict(camera_height_m=cam["height_m"], camera_tilt_deg=cam["tilt_deg"],
              camera_hfov_deg=cam["hfov_deg"])
    kw.update(overrides)
    return AppearanceFloorSegmenter(AppearanceConfig(**kw))


def iou(pred, truth, valid=None):
    pred = pred.astype(bool)
    truth = truth.astype(bool)
    if valid is not None:
        pred, truth = pred & valid, truth & valid
    union = (pred | truth).sum()
    return float((pred & truth).sum()) / float(union) if union else 1.0


def motorcycle_photo(side="left"):
    """(bgr, floor_truth, valid): the photo, its measured floor mask, pixels with ground truth.

    side 'right': the other camera of the stereo pair (a second, independent photo of the same
    garage, 19 cm to the side); its mask is the left one carried over by the ground-truth
    disparity (left pixel (x, y) is right pixel (x - d, y)); unmapped pixels are left out."""
    import skimage.data

    left, right, disp = skimage.data.stereo_motorcycle()
    h, w = disp.shape
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    valid = np.isfinite(disp)
    # Seed: the bottom-left corner and a bottom strip, floor in this scene (between the wheels
    # and in front of the bike); then refit on all inliers of the plane.
    seed = np.zeros((h, w), bool)
    seed[h - 60:, :110] = True
    seed[h - 30:, 300:480] = True
    inliers = seed & valid
    for _ in range(4):
        a = np.stack([xx[inliers], yy[inliers], np.ones(int(inliers.sum()))], axis=1)
        coef = np.linalg.lstsq(a, disp[inliers], rcond=None)[0]
        plane = coef[0] * xx + coef[1] * yy + coef[2]
        with np.errstate(invalid="ignore"):
            inliers = valid & (np.abs(disp - plane) < 1.0)
    with np.errstate(invalid="ignore"):
        truth = valid & (np.abs(disp - plane) < PLANE_TOL_PX)
    if side == "right":
        ys, xs = np.nonzero(valid)
        xr = np.round(xs - disp[ys, xs]).astype(int)
        ok = (xr >= 0) & (xr < w)
        truth_r = np.zeros_like(truth)
        valid_r = np.zeros_like(valid)
        truth_r[ys[ok], xr[ok]] = truth[ys[ok], xs[ok]]
        valid_r[ys[ok], xr[ok]] = True
        return np.ascontiguousarray(right[:, :, ::-1]), truth_r, valid_r
    bgr = np.ascontiguousarray(left[:, :, ::-1])
    return bgr, truth, valid


def sim_floor_truth(world, renderer, pose):
    """Exact floor mask (bool, h x w) of renderer.render(pose); see the module docstring."""
    from sim_bot.renderer import Renderer

    cam = renderer.camera
    h, w = cam.height_px, cam.width_px
    inv = np.linalg.inv(cam.floor_homography(pose))
    v, u = np.mgrid[0:h, 0:w]
    ray = inv @ np.stack([u.ravel(), v.ravel(), np.ones(u.size)]).astype(np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        x, y = ray[0] / ray[2], ray[1] / ray[2]
    below_horizon = v.ravel() > cam.horizon_row() + 1.0
    x = np.where(below_horizon, x, 1e9)
    y = np.where(below_horizon, y, 1e9)
    on_floor = world.floor_mask(x, y) & below_horizon
    bare = copy.copy(world)
    bare.walls, bare.boxes, bare.targets = [], [], []
    unoccluded = (renderer.render(pose) == Renderer(bare, cam).render(pose)).all(axis=2).ravel()
    return (on_floor & unoccluded).reshape(h, w)


def lava_world(floor_bgr=(150, 150, 150), lava_bgr=(40, 70, 210), texture="gravel",
               contrast=0.08, tilt_deg=20.0):
    """A winding floor strip (0.5 m wide) in lava with a dead end and a wall behind it; built
    from a spec so the segnet tests do not depend on a particular shipped world's numbers."""
    from sim_bot.world import World

    spec = {
        "name": "segnet_test_lava",
        "bounds": [-1.0, -3.0, 6.0, 3.0],
        "camera": {"tilt_deg": tilt_deg},
        "floor": {"kind": "lava", "color": list(lava_bgr), "texture": texture,
                  "texture_contrast": contrast,
                  "regions": [{"kind": "floor", "color": list(floor_bgr),
                               "strip": {"points": [[0, 0], [2, 0], [3, 1], [4.5, 1]],
                                         "width_m": 0.5}}]},
        "walls": [{"from": [5.5, -2.0], "to": [5.5, 2.0], "height_m": 0.5}],
        "start": {"x": 0.0, "y": 0.0},
    }
    return World(spec, source="<segnet test>")

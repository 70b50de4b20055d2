"""Where the floor ends in each image column, with the camera's geometry (ROS-free).

Appearance alone cannot tell a far wall of floor-like colour from floor, nor a strip of tape
across the floor from the floor's end. The camera's mount can (segnet.ground):

* nothing at or above the horizon is floor. A surface that shows there is vertical (a wall, a
  box, a person: anything taller than the camera crosses the horizon). When the floor-looking
  region of a column runs up to the horizon, the floor really ends lower down, at the foot of
  that surface: where the column, walked down from the horizon, first departs from the look of
  the surface seen just below the horizon (a colour edge, or the floor's texture starting; walls
  are smooth). No departure: the column sees the surface only (a wall up close), no floor.
* a band across the floor that does not look like floor (tape, a painted line, a crack) but is
  shorter on the ground than max_gap_m, with floor beyond it, is floor; a longer one (lava, a
  rug) ends the floor.
* lightness changes on the floor (a shadow band, a sunlit patch) are accepted by the appearance
  model (it keeps darkened and brightened copies of the floor), so they neither end the floor
  nor stop the walk up the column.

`floor_columns` works at segnet's working resolution and returns the floor mask it implies.
"""
import numpy as np


def floor_columns(grown, lab, geometry, max_gap_m=0.12, edge_threshold=10.0,
                  match_chroma=10.0, lightness_ratio=(0.35, 2.2), median_columns=5):
    """Per-column floor mask (uint8 0/1, the shape of `grown`).

    grown: uint8 0/1, floor grown from the reference region (appearance method).
    lab: the working-resolution image in OpenCV's 8-bit Lab (h, w, 3).
    geometry: segnet.ground.GroundGeometry of the camera.
    Walking up a column from the top of the grown floor, a pixel continues the floor when its
    chroma (Lab a, b) is within match_chroma (8-bit units) of the floor just below and its
    lightness within lightness_ratio of it (shadows, sunlight); a stretch that does not
    (tape, a line) is bridged when it is at most max_gap_m long on the ground and the floor
    resumes beyond it (a gap of a single row is always bridged: at the far end of the floor
    one row spans more than max_gap_m).
    edge_threshold: Lab distance (8-bit units) from the surface seen just below the horizon that
        marks the foot of that surface (a wall of floor-like colour).
    median_columns: the per-column boundary is median-filtered over this many columns (a
        single column cut short by the floor's texture is noise).
    """
    h, w = grown.shape
    horizon = geometry.horizon_row(w, h)
    first_floor_row = int(np.floor(horizon)) + 1          # rows above it are never floor
    out = np.zeros((h, w), np.uint8)
    if first_floor_row >= h:
        return out
    horizon_in_view = first_floor_row > 0      # else the floor may run out of the top
    first_floor_row = max(0, first_floor_row)
    dist = geometry.row_distance_m(w, h)
    grown_b = grown.astype(bool)
    grown_b[:first_floor_row] = False
    rows = np.arange(h)[:, None]
    labf = lab.astype(np.float32)
    light = labf[:, :, 0]
    lo, hi = float(lightness_ratio[0]), float(lightness_ratio[1])
    cols = np.arange(w)
    # The floor reaches the bottom here, or a band across it (tape) lies at the very bottom with
    # the grown floor resuming within max_gap_m of the bottom row: the band is floor.
    has = grown_b.any(axis=0)
    lowest = h - 1 - np.argmax(grown_b[::-1], axis=0)
    active = has & (dist[np.maximum(lowest - 1, 0)] - dist[h - 1] <= max_gap_m)
    grown_b |= active[None, :] & (rows > lowest[None, :])
    tops = np.where(active, boundary_rows(grown_b), h).astype(np.int64)
    below_horizon = rows >= first_floor_row
    for _ in range(h):                            # each pass moves every open column up
        walking = active & (tops > first_floor_row)
        if not walking.any():
            break
        # the floor just below the current top (3 rows), per column
        idx = np.clip(tops[None, :] + np.arange(3)[:, None], 0, h - 1)
        ref = labf[idx, cols[None, :]].mean(axis=0)                 # (w, 3)
        ratio = light / np.maximum(1.0, ref[None, :, 0])
        match = ((ratio >= lo) & (ratio <= hi)
                 & (np.abs(labf[:, :, 1] - ref[None, :, 1]) <= match_chroma)
                 & (np.abs(labf[:, :, 2] - ref[None, :, 2]) <= match_chroma)
                 & below_horizon & (rows < tops[None, :]))
        miss = ~match & (rows < tops[None, :])
        last_miss = np.where(miss, rows, first_floor_row - 1).max(axis=0)   # nearest miss above
        new_tops = tops.copy()
        run_up = walking & (last_miss < tops - 1)          # the pixel above continues the floor
        new_tops[run_up] = last_miss[run_up] + 1
        gap = walking & ~run_up
        far = np.where(match, rows, -1).max(axis=0)        # where the floor resumes, per column
        gap &= far >= first_floor_row
        if gap.any():
            g = np.nonzero(gap)[0]
            # the gap's length on the ground, less a row at each end for the blur of its edges
            length = dist[np.minimum(far[g] + 1, h - 1)] - dist[np.minimum(tops[g] + 1, h - 1)]
            ok = (length <= max_gap_m) | (tops[g] - far[g] <= 2)
            g = g[ok]
            above_far = miss[:, g] & (rows < far[g][None, :])
            new_tops[g] = np.where(above_far, rows, first_floor_row - 1).max(axis=0) + 1
        if np.array_equal(new_tops, tops):
            break
        tops = new_tops
    if horizon_in_view:
        # floor-looking up to the horizon: a vertical surface stands on the floor. Just below
        # the horizon it is that surface; its foot is where the column first departs from its
        # look (a colour edge, or the floor's texture starting).
        at_horizon = active & (tops <= first_floor_row)
        if at_horizon.any():
            c = np.nonzero(at_horizon)[0]
            surface = labf[first_floor_row:min(h, first_floor_row + 2)][:, c].mean(axis=0)
            d = labf[first_floor_row:, c] - surface[None]
            departs = np.sqrt((d * d).sum(axis=2)) > edge_threshold
            found = departs.any(axis=0)
            tops[c] = np.where(found, first_floor_row + np.argmax(departs, axis=0), h)
    k = int(median_columns)
    if k > 1:
        pad = k // 2
        padded = np.pad(tops, pad, mode="edge")
        windows = np.stack([padded[i:i + w] for i in range(k)])
        tops = np.median(windows, axis=0).astype(np.int64)
    out[:] = rows >= tops[None, :]
    return out


def boundary_rows(mask):
    """Per column of a 0/1 mask: the top row of its run touching the bottom (h: no floor)."""
    h, w = mask.shape
    m = mask.astype(bool)
    # rows from the bottom up; the first False ends the run
    flipped = m[::-1]
    run = np.where(flipped.all(axis=0), h, np.argmin(flipped, axis=0))
    return h - run

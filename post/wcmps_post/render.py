"""Off-screen renders of VTK snapshots with pyvista (EGL, no display): the flow coloured by pressure and
by speed with the bed and walls drawn, and a GIF animation per case."""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import numpy as np  # noqa: E402

from .figures import slug, to_world  # noqa: E402
from .io import KIND_FLUID, KIND_GATE_GHOST, KIND_GATE_WALL, KIND_GHOST, KIND_WALL, Case, read_snapshot  # noqa: E402

SIZE = (1200, 520)
FIELDS = {
    "pressure": dict(title="pressure, Pa", cmap="viridis"),
    "speed": dict(title="speed, m/s", cmap="plasma"),
}


def _pv():
    import pyvista as pv

    pv.OFF_SCREEN = True
    return pv


def _cloud(pv, X, Y):
    pts = np.column_stack([X, Y, np.zeros_like(X)])
    return pv.PolyData(pts)


def _region(case: Case, x_max: float):
    """World-frame bounds of the part of the canal to show: back wall to beyond the front."""
    a = case.slope_deg
    xs = np.array([-4 * case.spacing, x_max, x_max, -4 * case.spacing])
    top = 1.9 * case.fill_depth  # room above the fluid for the title and the colour bar
    ys = np.array([-4 * case.spacing, -4 * case.spacing, top, top])
    X, Y = to_world(xs, ys, a)
    return X.min(), X.max(), Y.min(), Y.max()


def _frame(pv, pl, case: Case, d: dict, field: str, clim, region, t: float):
    pl.clear()
    pl.set_background("white")
    a = case.slope_deg
    X, Y = to_world(d["x"], d["y"], a)
    x0, x1, y0, y1 = region
    ppm = SIZE[1] / max((y1 - y0), (x1 - x0) * SIZE[1] / SIZE[0]) / 1.1
    ps = max(2.0, 0.95 * case.spacing * ppm)
    kind = d["kind"]
    for k, col in ((KIND_GHOST, "#c8c8c8"), (KIND_WALL, "#404040"), (KIND_GATE_GHOST, "#f2a39b"), (KIND_GATE_WALL, "#b22222")):
        m = kind == k
        if m.any():
            pl.add_mesh(_cloud(pv, X[m], Y[m]), color=col, point_size=ps, style="points")
    m = kind == KIND_FLUID
    if m.any():
        cloud = _cloud(pv, X[m], Y[m])
        vals = np.asarray(d[field]).ravel()[m] if field in d else np.zeros(m.sum())
        cloud.point_data[field] = vals
        spec = FIELDS[field]
        pl.add_mesh(
            cloud, scalars=field, cmap=spec["cmap"], clim=clim, point_size=ps, style="points",
            scalar_bar_args=dict(title=spec["title"], vertical=False, position_x=0.55, position_y=0.86,
                                 width=0.4, height=0.08, color="black", fmt="%.3g"),
        )
    # Bed and walls as lines (the canal's boundary in the bed-aligned frame, rotated).
    C, W = case.canal_length, case.wall_height
    for (bx, by) in (([0, C], [0, 0]), ([0, 0], [0, W]), ([C, C], [0, W])):
        Xl, Yl = to_world(np.array(bx, float), np.array(by, float), a)
        pl.add_mesh(pv.Line((Xl[0], Yl[0], 0.01), (Xl[1], Yl[1], 0.01)), color="black", line_width=3)
    pl.add_text(f"{case.name}   t = {t:.2f} s   ({field})", position="upper_left", font_size=11, color="black")
    cam = pl.camera
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    cam.focal_point = (cx, cy, 0.0)
    cam.position = (cx, cy, 10.0)
    cam.up = (0.0, 1.0, 0.0)
    pl.enable_parallel_projection()
    cam.parallel_scale = 0.55 * max(y1 - y0, (x1 - x0) * SIZE[1] / SIZE[0])


def nearest_snapshot(case: Case, t: float):
    if not case.snapshots:
        return None
    return min(case.snapshots, key=lambda s: abs(s.t - t))


def render_flow(case: Case, out: Path, t_want: float = 0.5) -> list:
    """The flow at the snapshot nearest t_want, coloured by pressure and by speed: [paths]."""
    pv = _pv()
    snap = nearest_snapshot(case, t_want)
    if snap is None:
        return []
    d = read_snapshot(snap.path)
    fluid = d["kind"] == KIND_FLUID
    xmax = float(np.max(d["x"][fluid])) if fluid.any() else case.reservoir_length
    region = _region(case, max(xmax + 0.25, case.reservoir_length + 0.3))
    paths = []
    pl = pv.Plotter(off_screen=True, window_size=list(SIZE))
    try:
        for field in FIELDS:
            vals = np.asarray(d.get(field, np.zeros(1))).ravel()
            vals = vals[fluid] if len(vals) == len(fluid) else vals
            hi = float(np.nanmax(vals)) if len(vals) else 1.0
            clim = (0.0, hi if hi > 0 else 1.0)
            _frame(pv, pl, case, d, field, clim, region, snap.t)
            p = out / f"flow_{slug(case.name)}_{field}.png"
            pl.screenshot(str(p))
            paths.append(p)
    finally:
        pl.close()
    return paths


def animate(case: Case, out: Path, max_frames: int = 60, field: str = "speed") -> Path | None:
    """A GIF of the case's snapshots (at most max_frames, evenly picked), coloured by speed."""
    from PIL import Image

    pv = _pv()
    snaps = case.snapshots
    if not snaps:
        return None
    if len(snaps) > max_frames:
        idx = np.unique(np.linspace(0, len(snaps) - 1, max_frames).round().astype(int))
        snaps = [snaps[i] for i in idx]
    xf = case.series["front_x"]
    xf = xf[np.isfinite(xf)]
    xmax = float(xf.max()) if len(xf) else case.canal_length
    region = _region(case, min(case.canal_length + 0.05, xmax + 0.25))
    ms = case.series.get("max_speed")
    hi = float(np.nanmax(ms)) if ms is not None and len(ms) else 0.0
    clim = (0.0, hi if hi > 0 else 1.0)
    frames = []
    pl = pv.Plotter(off_screen=True, window_size=[SIZE[0] * 3 // 4, SIZE[1] * 3 // 4])
    try:
        for s in snaps:
            d = read_snapshot(s.path)
            _frame(pv, pl, case, d, field, clim, region, s.t)
            img = pl.screenshot(return_img=True)
            frames.append(Image.fromarray(np.asarray(img)).convert("P", palette=Image.ADAPTIVE, colors=128))
    finally:
        pl.close()
    p = out / f"anim_{slug(case.name)}.gif"
    frames[0].save(p, save_all=True, append_images=frames[1:], duration=120, loop=0, optimize=False)
    return p


def snapshot_time_span(case: Case):
    if not case.snapshots:
        return None
    return case.snapshots[0].t, case.snapshots[-1].t, len(case.snapshots)

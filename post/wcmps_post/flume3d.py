"""The flume in 3D beside the 2D model (issue 33 item 4): `python -m wcmps_post flume3d RUNS --out REPORT`.

RUNS is a campaign folder of `campaigns/flume-3d.yaml`: for each slope, gate and particle spacing,
three cases named `s<slope>-<gate>-3d` (3D between side walls W apart, `front_x` over the whole width
and `front_x_centreline` on the centreline plane), `s<slope>-<gate>-2d-drag` (2D with the side-wall
drag -nu kappa(h/W) u) and `s<slope>-<gate>-2d` (2D, no side walls), each name with an optional
suffix (`-fine`: the campaign's l0 = 0.01 m); the spacing is read from each case's resolved.json.
From each case's series.csv and profiles/: the fronts against time of all three on one figure per
slope, gate and spacing, the depth profiles at the last profile time (3D: the width's average and
the centreline's), and a table of the 3D front
against the 2D-with-drag and 2D fronts at 1, 5 and 20 s; from the 3D run's last snapshot (when it wrote any), the free surface coloured by speed
from above and from the side, and a section of the velocity between the walls. Everything on the
page is read from the runs.
"""

from __future__ import annotations

import csv
import html
import re
from pathlib import Path

from .common import DPI, plt
from .io import InputError

#: The three models of a slope and gate, in the figures' order: (case-name suffix, label, style).
MODELS = [("3d", "3D, side walls", "-"), ("2d-drag", "2D + side-wall drag", "--"), ("2d", "2D, no side walls", ":")]
#: Times of the table, s.
TIMES = (1.0, 5.0, 20.0)
CASE = re.compile(r"^s(?P<slope>\d+)-(?P<gate>[a-z]+)-(?P<model>3d|2d-drag|2d)(-[a-z0-9]+)?$")


def read_series(path: Path) -> dict[str, list[float]]:
    """The numeric columns of a series.csv, by name."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise InputError(f"{path}: no rows")
    out: dict[str, list[float]] = {}
    for k in rows[0]:
        try:
            out[k] = [float(r[k]) for r in rows]
        except (TypeError, ValueError):
            continue
    return out


def at(series: dict[str, list[float]], col: str, t: float) -> float | None:
    """`col` at the row whose t is nearest `t` (None when the run did not get within 1e-6 s)."""
    ts = series["t"]
    k = min(range(len(ts)), key=lambda i: abs(ts[i] - t))
    if abs(ts[k] - t) > 1e-6 or col not in series:
        return None
    return series[col][k]


def last_profile(case_dir: Path) -> tuple[float, list[float], list[float], list[float] | None] | None:
    """(t, x, smoothed h, the 3D centreline's depth or None) of the latest profiles/h_t*.csv of a case."""
    files = sorted((case_dir / "profiles").glob("h_t*.csv"))
    if not files:
        return None
    p = files[-1]
    t = float(p.stem[3:])
    with open(p) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    xs = [float(r["x"]) for r in rows]
    hs = [float(r["h"]) for r in rows]
    hc = [float(r["h_centreline"]) for r in rows] if rows and "h_centreline" in rows[0] else None
    return t, xs, hs, hc


def render_3d(case_dir: Path, out: Path, stem: str) -> list[Path]:
    """The 3D flow at its last snapshot: the free surface (the fluid's surface particles, mirrored
    across the symmetry plane when the run has one) coloured by speed, seen from above and from
    the side (pyvista, off screen), and the velocity along the bed across a section between the
    walls at the middle of the current (matplotlib). [] when the run wrote no 3D snapshot."""
    from .io import KIND_FLUID, read_snapshot, read_snapshots

    snaps = read_snapshots(case_dir)
    if not snaps:
        return []
    snap = snaps[-1]
    import meshio
    import numpy as np

    m = meshio.read(str(snap.path))
    pts = np.asarray(m.points)
    d = read_snapshot(snap.path)
    fluid = d["kind"] == KIND_FLUID
    if not fluid.any() or np.ptp(pts[:, 2]) == 0.0:
        return []
    vel = np.asarray(m.point_data["velocity"]).reshape(len(pts), -1)[fluid]
    speed = np.linalg.norm(vel, axis=1)
    p = pts[fluid]
    import json

    try:
        cfg = json.loads((case_dir / "resolved.json").read_text())
    except (OSError, ValueError):
        cfg = {}
    symmetric = bool(cfg.get("scene", {}).get("symmetry"))
    l0 = float(cfg.get("numerics", {}).get("spacing", 0.01))
    zmax = float(p[:, 2].max())
    if symmetric:
        # The plane: the half width on the lattice (the run snaps W/2 to whole spacings); without
        # the width, half a spacing beyond the fluid's last layer (z = (k + ½) l0; a particle may
        # stand a little past it).
        width = cfg.get("scene", {}).get("canal_width")
        if width:
            plane = round(0.5 * float(width) / l0) * l0
        else:
            plane = np.ceil(zmax / l0 - 0.25) * l0
        p = np.vstack([p, p * [1, 1, -1] + [0, 0, 2 * plane]])
        vel = np.vstack([vel, vel * [1, 1, -1]])
        speed = np.concatenate([speed, speed])
    surf = np.asarray(d.get("free_surface", np.ones(len(fluid)))).ravel()[fluid].astype(bool)
    if symmetric:
        surf = np.concatenate([surf, surf])
    paths = []
    try:
        from .render import _pv

        pv = _pv()
        cloud = pv.PolyData(p[surf] if surf.any() else p)
        cloud.point_data["speed"] = speed[surf] if surf.any() else speed
        for view in ("above", "side"):
            pl = pv.Plotter(off_screen=True, window_size=[1200, 420])
            pl.set_background("white")
            pl.add_mesh(cloud, scalars="speed", cmap="plasma", point_size=5, style="points",
                        render_points_as_spheres=True,
                        scalar_bar_args=dict(title="speed, m/s", color="black", fmt="%.3g"))
            pl.add_text(f"{stem}: free surface at t = {snap.t:g} s, from {'above' if view == 'above' else 'the side'}", font_size=10, color="black")
            pl.camera_position = "xz" if view == "above" else "xy"
            pl.enable_parallel_projection()
            path = out / f"{stem}_3d_{view}.png"
            pl.screenshot(str(path))
            pl.close()
            paths.append(path)
    except Exception as e:  # no EGL on this machine: the section is still drawn
        print(f"note: no pyvista render of {case_dir.name}: {e}")
    # The section across the walls at the middle of the current.
    xs = p[:, 0]
    x_mid = 0.5 * (float(xs.min()) + float(xs.max()))
    near = np.abs(xs - x_mid) < l0
    if near.any():
        fig, ax = plt.subplots(figsize=(8, 3.2))
        sc = ax.scatter(p[near, 2], p[near, 1], c=vel[near, 0], cmap="viridis", s=28)
        fig.colorbar(sc, ax=ax, label="u along the bed (m/s)")
        ax.set(xlabel="z across (m)", ylabel="y normal to the bed (m)", aspect="equal",
               title=f"{stem}: section at x = {x_mid:.2f} m, t = {snap.t:g} s")
        fig.tight_layout()
        path = out / f"{stem}_3d_section.png"
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        paths.append(path)
    return paths


def spacing(case_dir: Path) -> float | None:
    """The particle spacing l0 (m) of a case folder, from its resolved.json (None: unreadable)."""
    import json

    try:
        return float(json.loads((case_dir / "resolved.json").read_text())["numerics"]["spacing"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def groups(runs: Path) -> dict[tuple[int, str, float | None], dict[str, Path]]:
    """Case folders of RUNS by (slope, gate, spacing), then by model."""
    out: dict[tuple[int, str, float | None], dict[str, Path]] = {}
    for d in sorted(runs.iterdir()):
        m = CASE.match(d.name)
        if m and (d / "series.csv").exists():
            key = (int(m["slope"]), m["gate"], spacing(d))
            if m["model"] in out.setdefault(key, {}):
                raise InputError(f"{runs}: two {m['model']} cases of slope {key[0]}, {key[1]} gate, l0 = {key[2]} m")
            out[key][m["model"]] = d
    if not out:
        raise InputError(f"{runs}: no case folders named s<slope>-<gate>-3d|2d-drag|2d with a series.csv")
    return out


def build(runs: str | Path, out: str | Path) -> dict:
    """Write OUT/flume3d.html and its figures; returns {'index', 'figures', 'table'}."""
    runs, out = Path(runs), Path(out)
    out.mkdir(parents=True, exist_ok=True)
    figures, table, sections = [], [], []
    for (slope, gate, l0), models in sorted(groups(runs).items(), key=lambda kv: (kv[0][0], kv[0][1], -(kv[0][2] or 0))):
        tag = "" if l0 is None else f", l0 = {l0:g} m"
        stem = f"s{slope}_{gate}" + ("" if l0 is None else f"_l{l0:g}")
        series = {m: read_series(d / "series.csv") for m, d in models.items()}
        fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
        for m, label, style in MODELS:
            if m not in series:
                continue
            s = series[m]
            a.plot(s["t"], s["front_x"], style, color="k", label=label + (" (width average)" if m == "3d" else ""))
            if m == "3d" and "front_x_centreline" in s:
                a.plot(s["t"], s["front_x_centreline"], "-", color="tab:red", label="3D, centreline")
            prof = last_profile(models[m])
            if prof:
                t, xs, hs, hc = prof
                b.plot(xs, hs, style, color="k", label=f"{label}, t = {t:g} s" + (" (width average)" if m == "3d" else ""))
                if hc is not None:
                    b.plot(xs, hc, "-", color="tab:red", label=f"3D, centreline, t = {t:g} s")
        a.set(xlabel="t (s)", ylabel="front x_f (m)", title=f"{slope}°, {gate} gate{tag}: fronts")
        b.set(xlabel="x (m)", ylabel="depth h (m)", title="depth profiles (3D: width average and centreline)")
        for ax in (a, b):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        path = out / f"flume3d_{stem}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        figures.append(path)
        for t in TIMES:
            row = {"slope": slope, "gate": gate, "l0": l0, "t": t}
            for m, _, _ in MODELS:
                row[m] = at(series[m], "front_x", t) if m in series else None
            row["3d_centreline"] = at(series["3d"], "front_x_centreline", t) if "3d" in series else None
            table.append(row)
        renders = render_3d(models["3d"], out, stem) if "3d" in models else []
        figures += renders
        imgs = "".join(f'<img src="{r.name}" alt="3D flow" width="100%">' for r in renders)
        sections.append(f'<h2>{slope}°, {gate} gate{tag}</h2><img src="{path.name}" alt="fronts and profiles" width="100%">{imgs}')

    def cell(v):
        return "—" if v is None else f"{v:.3f}"

    def rel(a, b):
        return "—" if a is None or b is None else f"{100 * (b / a - 1):+.1f} %"

    head = ("<tr><th>slope</th><th>gate</th><th>l0 (m)</th><th>t (s)</th><th>3D x_f (m)</th><th>3D centreline</th>"
            "<th>2D + drag</th><th>2D + drag vs 3D</th><th>2D</th><th>2D vs 3D</th></tr>")
    body = "".join(
        f"<tr><td>{r['slope']}°</td><td>{r['gate']}</td><td>{'—' if r['l0'] is None else format(r['l0'], 'g')}</td><td>{r['t']:g}</td><td>{cell(r['3d'])}</td>"
        f"<td>{cell(r['3d_centreline'])}</td><td>{cell(r['2d-drag'])}</td><td>{rel(r['3d'], r['2d-drag'])}</td>"
        f"<td>{cell(r['2d'])}</td><td>{rel(r['3d'], r['2d'])}</td></tr>"
        for r in table
    )
    page = (
        "<!doctype html><meta charset='utf-8'><title>The flume in 3D beside the 2D model</title>"
        "<h1>The flume in 3D beside the 2D model</h1>"
        f"<p>Read from {html.escape(str(runs))}: the front of each run's series.csv (3D: the width's, and on "
        "the centreline plane) and its last depth profile (3D: averaged across the width).</p>"
        f"<table border=1 cellspacing=0 cellpadding=3>{head}{body}</table>" + "".join(sections)
    )
    index = out / "flume3d.html"
    index.write_text(page)
    return {"index": index, "figures": figures, "table": table}

"""Matplotlib figures: set-ups, depth profiles, fronts (per slope and all slopes)."""

from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from . import analysis, profiles
from .common import DPI, finish, plain, plt, slug, style_axes  # noqa: F401  (DPI, slug: part of this module's face)
from .io import (
    KIND_FLUID,
    KIND_GATE_GHOST,
    KIND_GATE_WALL,
    KIND_GHOST,
    KIND_WALL,
    Case,
    find_measured_fronts,
    read_measured_fronts,
    read_snapshot,
)

GATE_STYLE = {"instant": dict(color="C0", ls="-"), "lift": dict(color="C3", ls="--")}
LAW_STYLE = {
    "huppert": dict(color="k", ls=":", lw=1.2),
    "debiane": dict(color="0.45", ls="-.", lw=1.2),
    "huppert_inclined": dict(color="tab:green", ls=":", lw=1.4),
    "debiane_inclined": dict(color="tab:olive", ls="-.", lw=1.4),
}


def to_world(x, y, slope_deg: float):
    """Bed-aligned (x along the bed, y normal) to world coordinates (bed descending to the right)."""
    a = math.radians(slope_deg)
    return x * math.cos(a) + y * math.sin(a), -x * math.sin(a) + y * math.cos(a)


def group_by_slope(cases):
    g = defaultdict(list)
    for c in cases:
        g[c.slope_deg].append(c)
    return dict(sorted(g.items()))


def _label(c: Case, many_l0: bool) -> str:
    return f"{c.gate} gate" + (f", $l_0$ = {c.spacing:g} m" if many_l0 else "")


def setup_figure(case: Case, out: Path) -> tuple:
    """Particles at t = 0 from the first snapshot; without snapshots, the geometry drawn from the
    resolved config. Returns (path, note)."""
    fig, ax = plt.subplots(figsize=(9, 3.6))
    a = case.slope_deg
    note = ""
    snap = case.snapshots[0] if case.snapshots and case.snapshots[0].t <= 1e-9 else None
    if snap is not None:
        d = read_snapshot(snap.path)
        X, Y = to_world(d["x"], d["y"], a)
        ms = max(0.5, 9000 * case.spacing**2)
        for k, col, lab in (
            (KIND_GHOST, "0.75", "ghost"),
            (KIND_WALL, "0.25", "wall"),
            (KIND_GATE_GHOST, "salmon", "gate ghost"),
            (KIND_GATE_WALL, "firebrick", "gate wall"),
            (KIND_FLUID, "tab:blue", "fluid"),
        ):
            m = d["kind"] == k
            if m.any():
                ax.scatter(X[m], Y[m], s=ms, c=col, marker="s", linewidths=0, label=f"{lab} ({m.sum()})")
        title = f"{case.name}: particles at t = {snap.t:g} s"
    else:
        note = "no snapshots in the case folder: the set-up is drawn from the resolved geometry, not from particles"
        L, H, C, W = case.reservoir_length, case.fill_depth, case.canal_length, case.wall_height
        ta = math.tan(math.radians(a))
        xs = np.linspace(0, L, 50)
        h0 = np.maximum(H - (L - xs) * ta, 0)
        bx, by = to_world(np.r_[xs, xs[::-1]], np.r_[np.zeros_like(xs), h0[::-1]], a)
        ax.fill(bx, by, color="tab:blue", alpha=0.7, label=f"fluid (q = {case.q:.3f} m²)")
        for (x0, y0, x1, y1), col, lab in (
            ((0, 0, C, 0), "0.2", "bed"),
            ((0, 0, 0, W), "0.2", None),
            ((C, 0, C, W), "0.2", None),
            ((L, 0, L, W), "firebrick", "gate"),
        ):
            X, Y = to_world(np.array([x0, x1]), np.array([y0, y1]), a)
            ax.plot(X, Y, color=col, lw=2.5, label=lab)
        title = f"{case.name}: initial set-up (geometry; no particle snapshot)"
    ax.set_aspect("equal")
    ax.set_xlabel("horizontal, m")
    ax.set_ylabel("vertical, m")
    ax.set_title(title + f"\nslope {a:g}°, L = {case.reservoir_length:g} m, H = {case.fill_depth:g} m"
                 + (" (reconstructed geometry)" if case.reconstructed else ""), fontsize=9)
    ax.legend(fontsize=7, loc="upper right", markerscale=3)
    return finish(fig, out / f"setup_{slug(case.name)}.png"), note


def _nearest(times, want):
    return min(times, key=lambda t: abs(t - want)) if times else None


def _span(v, unit="m") -> str:
    lo, hi = f"{v.min():.2f}", f"{v.max():.2f}"
    return f"{lo} {unit}" if lo == hi else f"{lo}–{hi} {unit}"


def _left_out_text(c: Case, t: float, how: dict) -> str:
    """One sentence on the fluid a bed-resting profile left out (empty when none was)."""
    n = how.get("left_out", 0)
    if not how.get("bed") or not n:
        return ""
    g = how.get("on_gate", 0)
    text = (f"{c.label}, t = {t:g} s: {n} of {how['fluid']} fluid particles ({how['left_out_area']:.2g} m², "
            f"{n / max(1, how['fluid']):.1%} of the fluid) at x = {_span(how['x_out'])}, "
            f"{_span(how['y_out'])} above the bed")
    if g:
        text += (", all" if g == n else f", {g} of them") + f" on the gate (within {profiles.NEAR_GATE:g} l0 of its wall)"
    return text


def profile_figure(slope: float, cases, out: Path, want=(0.5, 20.0)) -> tuple:
    """h(x) at the profile times nearest 0.5 s and 20 s, every gate method of one slope: the depth
    of the fluid resting on the bed where a snapshot falls on the profile time (profiles.depth_at).
    Returns (path, note, lines): lines say what was left out; the note, which curves count every
    particle of a column and whether the 20 s profile is missing."""
    all_times = sorted({t for c in cases for t in c.profiles if t > 0})
    if not all_times:
        return None, f"slope {slope:g}°: no depth profiles after t = 0 in the case folders", []
    shown = []
    for w in want:
        n = _nearest(all_times, w)
        if n not in shown:
            shown.append(n)
    many = len({c.spacing for c in cases}) > 1
    lines, whole = [], []
    fig, axes = plt.subplots(len(shown), 1, figsize=(8, 2.8 * len(shown)), squeeze=False)
    for ax, tw in zip(axes[:, 0], shown):
        for c in cases:
            tc = _nearest([t for t in c.profiles if t > 0], tw)
            if tc is None:
                continue
            x, h, how = profiles.depth_at(c, tc)
            if how["bed"]:
                left = _left_out_text(c, tc, how)
                if left:
                    lines.append(left)
            else:
                whole.append(f"{c.label}, t = {tc:g} s")
            st = GATE_STYLE.get(c.gate, {})
            ax.plot(x, h, label=_label(c, many) + (f" (t = {tc:g} s)" if abs(tc - tw) > 1e-6 else "")
                    + ("" if how["bed"] else ", every particle of a column"), **st)
        if any(0.0 in c.profiles for c in cases):
            c0 = next(c for c in cases if 0.0 in c.profiles)
            x, h = c0.profiles[0.0]
            ax.plot(x, h, color="0.6", lw=0.8, label="t = 0")
        ax.set_xlim(0, max(1e-3, max(_extent(c) for c in cases)))
        style_axes(ax, None, "h, m (bed-normal)", f"slope {slope:g}°: depth profile at t = {tw:g} s", legend=8)
    axes[-1, 0].set_xlabel("x along the bed from the back wall, m")
    notes = []
    if max(shown) < 20.0 - 1e-6:
        notes.append(f"slope {slope:g}°: the latest profile is at t = {max(shown):g} s (no 20 s profile in these runs)")
    if whole:
        notes.append(f"slope {slope:g}°: no snapshot at the profile time, so the solver's profile, which counts every "
                     "fluid particle of a column (syrup on the gate included): " + "; ".join(whole))
    note = ". ".join(notes)
    return finish(fig, out / f"profiles_slope{slug(slope)}.png"), note, lines


def _extent(c: Case) -> float:
    xf = c.series["front_x"]
    xf = xf[np.isfinite(xf)]
    return 1.15 * float(xf.max()) if len(xf) else c.canal_length


def _measured(c: Case, campaign_dir):
    path, why = find_measured_fronts(c, campaign_dir)
    if path is None:
        return None, why
    t, x = read_measured_fronts(path)
    return (t, x, path), ""


def front_figure(slope: float, cases, out: Path, wcmps: Path, campaign_dir=None) -> tuple:
    """x_f(t) on log–log axes, every gate method of one slope, with Huppert's and Debiane's laws, each
    where it applies (analysis.applicable_fronts). Returns (path, notes on measured fronts, caption)."""
    fig, ax = plt.subplots(figsize=(7, 4.8))
    many = len({c.spacing for c in cases}) > 1
    tmax = max(float(c.series["t"][-1]) for c in cases)
    tmin = min(float(c.series["t"][c.series["t"] > 0][0]) if (c.series["t"] > 0).any() else tmax for c in cases)
    notes = []
    for c in cases:
        t, xf = c.series["t"], c.series["front_x"]
        m = t > 0
        ax.loglog(t[m], xf[m], lw=2, label=_label(c, many), **GATE_STYLE.get(c.gate, {}))
        meas, why = _measured(c, campaign_dir)
        if meas:
            mt, mx, mp = meas
            ax.loglog(mt, mx, "o", ms=4, mfc="none", color=GATE_STYLE.get(c.gate, {}).get("color", "k"),
                      label=f"measured ({mp.name})")
        else:
            notes.append(f"{c.name}: {why}")
    ref = cases[0]
    tt = np.geomspace(max(tmin, 1e-3), tmax * 1.5, 120)
    curves, starts = analysis.applicable_fronts(ref, tt, wcmps)
    for law, (tv, xv) in curves.items():
        lab = analysis.LAW_LABELS.get(law, law)
        if law in starts and len(tv):
            lab += f", from t = {starts[law][0]:.3g} s"
        if len(tv):
            ax.loglog(tv, xv, label=lab, **LAW_STYLE.get(law, {}))
    for law, (ts, xs, _) in starts.items():
        if math.isfinite(ts) and ts <= tt[-1]:
            col = LAW_STYLE.get(law, {}).get("color", "k")
            ax.loglog([ts], [xs], "o", ms=7, mfc="white", mec=col, mew=1.6, zorder=5)
            when = r"$\hat h_{Fk}$ = 1" if starts[law][2] == analysis.SHOCK_AT_DEPTH else "its minimum"
            ax.annotate(f"applies from here:\nt = {ts:.3g} s, {when}", (ts, xs),
                        xytext=(-8, 8), textcoords="offset points", ha="right", va="bottom", fontsize=7.5, color=col)
    caption = f"Front position, slope {slope:g}°."
    for law, (ts, xs, why) in starts.items():
        name = plain(analysis.LAW_LABELS.get(law, law))
        if not math.isfinite(ts):
            caption += f" {name}: not drawn ({why})."
            continue
        if ts <= tt[-1]:
            caption += f" {name} is drawn only from t = {ts:.3g} s on (the open circle, x_f = {xs:.3g} m), where {why}."
        else:
            caption += (f" {name} applies only from t = {ts:.3g} s on (x_f = {xs:.3g} m), where {why}, after these "
                        "runs end: it is not drawn.")
        caption += (" Its head correction (ĥ_Fk/(2L̂))(ln 4 − 1) holds only once the kinematic shock is no higher "
                    "than the initial depth (ĥ_Fk ≤ 1) and the front advances (physics.md §3.4); before that the "
                    "formula's front falls with time.")
    allx = np.concatenate([c.series["front_x"][c.series["t"] > 0] for c in cases])
    allx = allx[np.isfinite(allx)]
    if len(allx):
        ax.set_ylim(0.8 * allx.min(), 2.0 * allx.max())
    style_axes(ax, "t, s", "front $x_f$ from the back wall, m",
               f"Front position, slope {slope:g}° (q = {ref.q:.3f} m², L = {ref.reservoir_length:g} m)",
               loc="upper left", grid=0.25, which="both")
    return finish(fig, out / f"front_slope{slug(slope)}.png"), notes, caption


def fronts_all_figure(cases, out: Path) -> Path:
    """The fronts of all slopes on one plot (one panel per gate method), as the thesis's Fig. 4-19."""
    gates = sorted({c.gate for c in cases})
    fig, axes = plt.subplots(1, len(gates), figsize=(6 * len(gates), 4.6), squeeze=False, sharey=True)
    slopes = sorted({c.slope_deg for c in cases})
    cmap = plt.get_cmap("viridis")
    for ax, g in zip(axes[0], gates):
        for c in cases:
            if c.gate != g:
                continue
            k = slopes.index(c.slope_deg) / max(1, len(slopes) - 1)
            t, xf = c.series["t"], c.series["front_x"]
            m = t > 0
            lab = f"{c.slope_deg:g}°" + (f", l0 {c.spacing:g}" if len({d.spacing for d in cases}) > 1 else "")
            ax.loglog(t[m], xf[m], color=cmap(0.9 * k), lw=2, label=lab)
        style_axes(ax, "t, s", None, f"all slopes, {g} gate", grid=0.25, which="both", legend=None)
        ax.legend(fontsize=8, title="bed slope")
    axes[0, 0].set_ylabel("front $x_f$, m")
    return finish(fig, out / "fronts_all_slopes.png")

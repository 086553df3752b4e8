"""Sound speed and side-wall friction (issue 9): the fronts x_f(t) for each c0, the compression of
the fluid column (the density error) and the time step each c0 allows; the fronts with and without
the side-wall drag −ν κ(h/W) u of scene.canal_width (κ from the exact open-channel flux at the local
depth h).

The report calls :func:`section` when a campaign has cases that differ only in numerics.c0
(:func:`c0_groups`) or only in scene.canal_width (:func:`wall_pairs`); campaigns/c0-friction.yaml is
such a campaign.

Density error: the fluid column's area from series.csv ``fluid_volume`` against its t = 0 value,
|V(t)/V(0) − 1| (the mean compression, since the particles' mass is fixed), and the peak compression
estimated from the largest pressure, p_max / (ρ c0²) (the Tait equation linearised: Δρ/ρ ≈ p / (ρ c0²);
at rest the bottom pressure ρ g H gives g H / c0², 1 % at the default c0 = 10 √(g H)).
"""

from __future__ import annotations

import copy
import html
import json
import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from . import analysis
from .common import G, finish, img, num, plt, slug

#: Density-error bound the default c0 must keep (issue 9).
BOUND = 0.01
#: Time at which fronts and errors are tabulated (s), or the runs' end if earlier.
T_REPORT = 20.0
#: The largest particle density error is also given from this time on (after the start-up and
#: gate-release acoustic transient), s.
T_SETTLED = 0.5


# --- what a case is, without c0 and canal_width ----------------------------------------------------


def c0_given(c):
    """numerics.c0 as given in the case (None: the default)."""
    v = c.resolved.get("numerics", {}).get("c0")
    return None if v is None else float(v)


def canal_width(c):
    v = c.resolved.get("scene", {}).get("canal_width")
    return None if v is None else float(v)


def c0_of(c) -> float:
    """The sound speed the run used: numerics.c0, else case.h5's root attribute c0, else the default
    rule for a dam-break, 10 √(g H)."""
    v = c0_given(c)
    if v is not None:
        return v
    h5 = Path(c.dir) / "case.h5"
    if h5.is_file():
        try:
            import h5py

            with h5py.File(h5, "r") as f:
                if "c0" in f.attrs:
                    return float(np.asarray(f.attrs["c0"]).ravel()[0])
        except Exception:
            pass
    return 10.0 * math.sqrt(G * c.fill_depth)


def _key(c, drop_c0=True, drop_wall=True) -> str:
    d = copy.deepcopy(c.resolved)
    for k in ("name", "output"):
        d.pop(k, None)
    if drop_c0:
        d.get("numerics", {}).pop("c0", None)
    if drop_wall:
        d.get("scene", {}).pop("canal_width", None)
    return json.dumps(d, sort_keys=True, default=str)


def c0_groups(cases) -> list:
    """Groups (lists by increasing c0) of two or more cases without side-wall friction that differ only
    in numerics.c0 (the default counted as one value)."""
    g = defaultdict(list)
    for c in cases:
        if canal_width(c) is None:
            g[_key(c)].append(c)
    out = []
    for cs in g.values():
        if len({round(c0_of(c), 6) for c in cs}) >= 2:
            out.append(sorted(cs, key=c0_of))
    return sorted(out, key=lambda cs: cs[0].slope_deg)


def wall_pairs(cases) -> list:
    """(without, with) pairs of cases that differ only in scene.canal_width (same c0 setting)."""
    without = {}
    for c in cases:
        if canal_width(c) is None:
            without.setdefault(_key(c, drop_c0=False), c)
    out = []
    for c in cases:
        if canal_width(c) is not None:
            w = without.get(_key(c, drop_c0=False))
            if w is not None:
                out.append((w, c))
    return sorted(out, key=lambda p: (p[0].slope_deg, canal_width(p[1])))


def applies(cases) -> bool:
    return bool(c0_groups(cases) or wall_pairs(cases))


# --- numbers per case ------------------------------------------------------------------------------


def volume_error(c):
    """|V(t)/V(0) − 1| over the series (NaN array without fluid_volume)."""
    v = np.asarray(c.series.get("fluid_volume", []), float)
    if not len(v) or not (v[0] > 0):
        return np.full(len(c.series["t"]), np.nan)
    return np.abs(v / v[0] - 1.0)


def density_errors(c):
    """(mean compression max(n/n0 − 1, 0) of the interior fluid, largest n/n0 − 1) over the series, from the
    density_error_mean/max columns; without them, (NaN, the linearised p_max/(ρc0²))."""
    n = len(c.series["t"])
    m = c.series.get("density_error_mean")
    x = c.series.get("density_error_max")
    if m is None or x is None:
        return np.full(n, np.nan), pressure_error(c)
    return np.asarray(m, float), np.asarray(x, float)


def pressure_error(c):
    p = np.asarray(c.series.get("max_pressure", []), float)
    if not len(p):
        return np.full(len(c.series["t"]), np.nan)
    return p / (c.rho * c0_of(c) ** 2)


def dt_effective(c):
    """(t mid-points, mean Δt over each output interval) = Δt_out / Δsteps. The dt column is the last
    step before each output time, which the solver may shorten to land on it, so it is not used."""
    t = np.asarray(c.series["t"], float)
    st = np.asarray(c.series.get("steps", np.full(len(t), np.nan)), float)
    dn = np.diff(st)
    ok = dn > 0
    return 0.5 * (t[1:] + t[:-1])[ok], np.diff(t)[ok] / dn[ok]


def dt_limits(c) -> list:
    """The dt_limit labels (acoustic, viscous, force, cap) met after t = 0, from series.csv."""
    import csv

    f = Path(c.dir) / "series.csv"
    try:
        with open(f, newline="") as fh:
            rows = list(csv.DictReader(fh))
        return sorted({r["dt_limit"] for r in rows[1:] if r.get("dt_limit")})
    except Exception:
        return []


def _nanmax(a) -> float:
    a = np.asarray(a, float)
    return float(np.nanmax(a)) if np.isfinite(a).any() else float("nan")


def _t_report(c) -> float:
    return min(T_REPORT, float(c.series["t"][-1]))


def numbers(c) -> dict:
    t = np.asarray(c.series["t"], float)
    tr = _t_report(c)
    ve, pe = volume_error(c), pressure_error(c)
    dm, dx = density_errors(c)
    late = t >= T_SETTLED
    _, dt = dt_effective(c)
    moving = np.ones(len(dt), bool)
    limits = dt_limits(c)
    return {
        "case": c.name, "slope": c.slope_deg, "c0": c0_of(c), "default": c0_given(c) is None,
        "W": canal_width(c), "t": tr,
        "front": analysis.interp_at(t, c.series["front_x"], tr),
        "vol_err_t": analysis.interp_at(t, ve, tr),
        "vol_err_max": float(np.nanmax(ve)) if np.isfinite(ve).any() else float("nan"),
        "p_err_max": float(np.nanmax(pe)) if np.isfinite(pe).any() else float("nan"),
        "rho_mean_max": _nanmax(dm),
        "rho_max": _nanmax(dx),
        "rho_max_late": _nanmax(dx[late]),
        "dt_median": float(np.nanmedian(dt[moving])) if moving.any() else float("nan"),
        "dt_min": float(np.nanmin(dt[moving])) if moving.any() else float("nan"),
        "dt_limit": ", ".join(limits),
        "steps": c.steps, "wall_s": c.wall_s,
    }


# --- figures ---------------------------------------------------------------------------------------


def _c0_label(c) -> str:
    return f"c0 = {c0_of(c):.3g} m/s" + (" (default)" if c0_given(c) is None else "")


def c0_figure(cs, out: Path) -> Path:
    """Three panels for one group: x_f(t), density error(t), Δt(t), one line per c0."""
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.3))
    for i, c in enumerate(cs):
        t = np.asarray(c.series["t"], float)
        col = f"C{i}"
        lw = 2.2 if c0_given(c) is None else 1.3
        ax[0].plot(t, c.series["front_x"], color=col, lw=lw, label=_c0_label(c))
        dm, dx = density_errors(c)
        ax[1].plot(t, 100 * dm, color=col, lw=lw, label=_c0_label(c) + ": mean compression")
        ax[1].plot(t, 100 * dx, color=col, lw=0.9, ls="--", label=_c0_label(c) + ": largest ρ/ρ0 − 1")
        tm, dte = dt_effective(c)
        ax[2].plot(tm, dte, color=col, lw=lw, label=_c0_label(c))
    ax[1].axhline(100 * BOUND, color="k", ls=":", lw=1, label="1 %")
    ax[0].set(xlabel="t (s)", ylabel="front $x_f$ (m)", title="Front position")
    ax[1].set(xlabel="t (s)", ylabel="density error (%)", title="Compression of the fluid (interior particles)")
    ax[1].set_yscale("log")
    ax[2].set(xlabel="t (s)", ylabel="mean Δt per output interval (s)", title="Time step")
    ax[2].set_yscale("log")
    for a in ax:
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    ax[1].legend(fontsize=6.5)
    ax[2].legend(fontsize=8)
    c = cs[0]
    fig.suptitle(f"Sound speed, slope {c.slope_deg:g}°, {c.gate} gate, $l_0$ = {c.spacing:g} m")
    return finish(fig, out / f"c0_slope{slug(c.slope_deg)}_{c.gate}_dx{slug(c.spacing)}.png")


def wall_figure(pairs, out: Path) -> Path:
    """One panel per pair: fronts with and without side-wall friction, at most four panels a row
    (a ten-case study reads as three rows, not one strip)."""
    n = len(pairs)
    ncol = min(n, 4)
    nrow = -(-n // ncol)
    fig, ax = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.6 * nrow), squeeze=False)
    for a in ax.flat[n:]:
        a.set_visible(False)
    for a, (w0, w1) in zip(ax.flat, pairs):
        W = canal_width(w1)
        a.plot(w0.series["t"], w0.series["front_x"], color="C0", lw=1.8, label="no side walls")
        a.plot(w1.series["t"], w1.series["front_x"], color="C3", lw=1.8, ls="--",
               label=f"side-wall drag −νκ(h/W)u, W = {W:g} m")
        a.set(xlabel="t (s)", ylabel="front $x_f$ (m)",
              title=f"slope {w0.slope_deg:g}°, {w0.gate} gate, $l_0$ = {w0.spacing:g} m")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    return finish(fig, out / "side_wall_friction_fronts.png")


# --- the section -----------------------------------------------------------------------------------


def section(cases, out: Path, log=print) -> tuple:
    """(html, [figure paths], [notes]) for the sound-speed and side-wall friction section."""
    out = Path(out)
    body, figs, notes = [], [], []
    groups = c0_groups(cases)
    pairs = wall_pairs(cases)
    if groups:
        body.append(
            "<h2>Sound speed c<sub>0</sub>: fronts, compression and time step</h2>"
            "<p>Cases that differ only in <code>numerics.c0</code>. The density error is ρ/ρ0 − 1 = n/n0 − 1 of the "
            "interior (non-surface) fluid particles, from series.csv: the mean of its positive part (the compression "
            "of the column; the equation of state clips the deficit near the free surface) and, dashed, the largest particle's (which carries the pressure noise of a weakly compressible "
            "method and the acoustic transient when the gate opens). The default c<sub>0</sub> = 10 √(g H) makes "
            "the hydrostatic compression at the bed g H / c<sub>0</sub>² = 1 % (mean over the column about 0.5 %); "
            f"'largest after {T_SETTLED:g} s' leaves out the start-up transient. "
            "Δt = min(C l0/(c0+u), C l0²/ν, C √(l0/a), dt_max): "
            "the acoustic limit shrinks as c<sub>0</sub> grows; below it the viscous one sets the step. Δt is the "
            "mean step over each output interval (interval / steps taken in it).</p>")
        for cs in groups:
            try:
                p = c0_figure(cs, out)
                figs.append(p)
                body.append(img(p, f"Sound speed, slope {cs[0].slope_deg:g}°: fronts, density error, time step"))
            except Exception as e:
                notes.append(f"c0 figure at {cs[0].slope_deg:g}° failed: {type(e).__name__}: {e}")
        body.append("<table><tr><th class=l>case</th><th>slope °</th><th>c<sub>0</sub> m/s</th>"
                    "<th>x<sub>f</sub>(t) m</th><th>t s</th><th>|V/V0−1| at t</th><th>max |V/V0−1|</th>"
                    "<th>max p/(ρc0²)</th><th>mean compression, max over t</th><th>largest ρ/ρ0−1</th>"
                    f"<th>largest after {T_SETTLED:g} s</th><th>median Δt s</th><th>min Δt s</th><th class=l>limits met</th>"
                    "<th>steps</th><th>wall s</th></tr>")
        for cs in groups:
            for c in cs:
                r = numbers(c)
                body.append(
                    f"<tr><td class=l>{html.escape(r['case'])}</td><td>{r['slope']:g}</td>"
                    f"<td>{r['c0']:.3g}{' (default)' if r['default'] else ''}</td><td>{num(r['front'])}</td>"
                    f"<td>{r['t']:g}</td><td>{num(r['vol_err_t'], '{:.2%}')}</td><td>{num(r['vol_err_max'], '{:.2%}')}</td>"
                    f"<td>{num(r['p_err_max'], '{:.2%}')}</td><td>{num(r['rho_mean_max'], '{:.2%}')}</td>"
                    f"<td>{num(r['rho_max'], '{:.2%}')}</td><td>{num(r['rho_max_late'], '{:.2%}')}</td>"
                    f"<td>{num(r['dt_median'], '{:.3g}')}</td>"
                    f"<td>{num(r['dt_min'], '{:.3g}')}</td><td class=l>{html.escape(r['dt_limit'])}</td>"
                    f"<td>{num(r['steps'], '{:.0f}')}</td><td>{num(r['wall_s'], '{:.1f}')}</td></tr>")
        body.append("</table>")
        verdicts = []
        for cs in groups:
            d = [c for c in cs if c0_given(c) is None]
            if not d:
                continue
            r = numbers(d[0])
            ok = r["rho_mean_max"] < BOUND
            verdicts.append(
                f"<li>{r['slope']:g}°: default c<sub>0</sub> = {r['c0']:.3g} m/s, mean compression at most "
                f"{num(r['rho_mean_max'], '{:.2%}')} ({'under' if ok else '<b>over</b>'} 1 %); largest particle "
                f"{num(r['rho_max'], '{:.2%}')} ({num(r['rho_max_late'], '{:.2%}')} after {T_SETTLED:g} s); largest "
                f"|V/V0 − 1| {num(r['vol_err_max'], '{:.2%}')}.</li>")
        if verdicts:
            body.append("<ul>" + "".join(verdicts) + "</ul>")
    if pairs:
        Ws = sorted({canal_width(b) for _, b in pairs})
        rec = all(b.reconstructed for _, b in pairs)  # say "reconstructed" only where the cases say so
        body.append(
            "<h2>Side-wall friction</h2><p>The thesis's 2D model leaves out the friction of the canal's side "
            "walls. <code>scene.canal_width</code> W adds a drag −ν κ(h/W) u per unit mass to the fluid "
            "particles, with κ chosen at each particle's local depth h so that steady uniform flow carries the "
            "exact flux of an open rectangular channel (half of a 2h × W duct): κ W² → 12 where the current is "
            "deep (h ≫ W, plane Poiseuille across the width), κ ≈ 3.15/(h W) where it is thin (h ≪ W, the "
            "late current and the nose here: the side walls then take about h/W of the flux). W = "
            + ", ".join(f"{w:g}" for w in Ws) + " m" + (": the canal width of a <b>reconstructed</b> geometry "
            "(scene.reconstructed_geometry; the thesis's table is lost)" if rec else "") + ".</p>")
        try:
            p = wall_figure(pairs, out)
            figs.append(p)
            body.append(img(p, "Fronts with and without side-wall friction, W = "
                             + ", ".join(f"{w:g}" for w in Ws) + " m" + (" (reconstructed)" if rec else "")))
        except Exception as e:
            notes.append(f"side-wall friction figure failed: {type(e).__name__}: {e}")
        body.append("<table><tr><th class=l>without</th><th class=l>with</th><th>slope °</th><th>W m</th>"
                    "<th>t s</th><th>x<sub>f</sub> without m</th><th>x<sub>f</sub> with m</th><th>difference</th></tr>")
        for a, b in pairs:
            ra, rb = numbers(a), numbers(b)
            t = min(ra["t"], rb["t"])
            fa = analysis.interp_at(a.series["t"], a.series["front_x"], t)
            fb = analysis.interp_at(b.series["t"], b.series["front_x"], t)
            body.append(
                f"<tr><td class=l>{html.escape(a.name)}</td><td class=l>{html.escape(b.name)}</td>"
                f"<td>{a.slope_deg:g}</td><td>{canal_width(b):g}</td><td>{t:g}</td><td>{num(fa)}</td><td>{num(fb)}</td>"
                f"<td>{num((fb - fa) / fa if fa else float('nan'), '{:+.1%}')}</td></tr>")
        body.append("</table>")
    return "\n".join(body), figs, notes

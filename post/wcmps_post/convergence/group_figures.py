"""Figures of one group of spacings: fronts, depth profiles and front error against l0."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import analysis
from ..common import colours, finish, plt, slug, style_axes
from ..io import InputError
from ..profiles import depth_at
from .data import front_at

def tag(key) -> str:
    """File-name part of a group: slope and gate, and `_implicit` (implicit viscosity) or
    `_semi-implicit` (semi-implicit pressure)."""
    slope, gate, scheme = key
    return f"slope{slug(slope)}_{gate}" + ("" if scheme == "explicit" else f"_{scheme}")


SCHEME_WORDS = {"explicit": "WC-MPS with explicit viscosity", "implicit": "WC-MPS with implicit viscosity",
                "semi-implicit": "semi-implicit pressure (PPE)"}


def scheme_words(scheme: str) -> str:
    """A scheme's name in words."""
    return SCHEME_WORDS.get(scheme, f"{scheme} viscosity")


def title(key) -> str:
    """A group's name in words: slope, gate method and viscosity scheme."""
    slope, gate, scheme = key
    return f"slope {slope:g}°, {gate} gate, {scheme_words(scheme)}"


def fronts_figure(key, cs, st, out: Path, wcmps) -> Path:
    """Left: x_f(t) per spacing with the late-time law; right: x_f at the fixed times against l0 with
    the extrapolated values and their GCI bands."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.6))
    cols = colours(len(cs))
    tmax = max(float(c.series["t"][-1]) for c in cs)
    for c, col in zip(cs, cols):
        t, x = c.series["t"], c.series["front_x"]
        m = t > 0
        a.loglog(t[m], x[m], color=col, lw=1.6, label=f"$l_0$ = {c.spacing:g} m ({c.fluid_particles:.0f} particles)")
    tt = np.geomspace(0.05, tmax * 1.3, 100)
    try:
        law = st["law"]
        xv = analysis.analytic_fronts(cs[0], tt, wcmps, [law])[law]
        ok = np.isfinite(xv) & (xv > 0)
        a.loglog(tt[ok], xv[ok], "k:", lw=1.2, label=analysis.LAW_LABELS.get(law, law))
    except InputError:
        pass
    for t in st["times"]:
        a.axvline(t, color="0.85", lw=0.8, zorder=0)
    style_axes(a, "t, s", "front $x_f$, m", f"{title(key)}: front against l0", loc="upper left", grid=0.25,
               which="both")
    h = np.array([c.spacing for c in cs])
    tc = colours(max(1, len(st["times"])))
    for t, col in zip(st["times"], tc):
        xs = np.array([front_at(c, t) for c in cs])
        b.plot(h, xs, "o-", color=col, label=f"t = {t:g} s")
        rr = st["rich"].get(t)
        if rr and rr["status"] == "monotone":
            b.plot([0], [rr["f_ext"]], "*", ms=11, color=col)
            band = rr["gci"] * abs(rr["f"][0])
            b.errorbar([h.min()], [rr["f"][0]], yerr=[[band], [band]], color=col, capsize=4, lw=1)
            hh = np.linspace(0, h.max(), 50)
            b.plot(hh, rr["f_ext"] + (rr["f"][0] - rr["f_ext"]) * (hh / rr["h"][0]) ** rr["p"], ":", color=col, lw=1)
        elif rr and rr["status"] == "oscillatory":
            b.errorbar([h.min()], [rr["f"][0]], yerr=[[rr["band"]], [rr["band"]]], color=col, capsize=4, lw=1, ls="none")
    b.set_xlim(left=-0.0005)
    style_axes(b, "$l_0$, m", "$x_f$ at fixed t, m",
               "front at fixed times; ★ Richardson extrapolation (l0 → 0), bar: GCI of the finest", fontsize=9,
               legend=None)
    b.legend(fontsize=7, ncol=2)
    return finish(fig, out / f"conv_fronts_{tag(key)}.png")


def profiles_figure(key, cs, out: Path):
    """h(x) per spacing at the latest profile time all the runs have, and at 1 s."""
    common = set.intersection(*[{round(t, 6) for t in c.profiles if t > 0} for c in cs]) if cs else set()
    if not common:
        return None
    want = sorted({min(common, key=lambda t: abs(t - 1.0)), max(common)})
    fig, axes = plt.subplots(len(want), 1, figsize=(8, 2.8 * len(want)), squeeze=False)
    cols = colours(len(cs))
    for ax, tw in zip(axes[:, 0], want):
        xmax = 0.0
        for c, col in zip(cs, cols):
            tc = min(c.profiles, key=lambda t: abs(t - tw))
            x, hh, _ = depth_at(c, tc)
            ax.plot(x, hh, color=col, lw=1.4, label=f"$l_0$ = {c.spacing:g} m")
            nz = x[hh > 0]
            if len(nz):
                xmax = max(xmax, float(nz.max()))
        ax.set_xlim(0, max(0.1, 1.1 * xmax))
        style_axes(ax, None, "h, m", f"{title(key)}: depth profile at t = {tw:g} s against l0")
    axes[-1, 0].set_xlabel("x along the bed from the back wall, m")
    return finish(fig, out / f"conv_profiles_{tag(key)}.png")


def error_figure(key, st, out: Path) -> Path:
    """Relative front error at the reference time against l0: vs the extrapolated (or finest) answer
    and vs the analytical late-time law."""
    rows = st["rows"]
    h = np.array([r["l0"] for r in rows])
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    e1 = np.array([r["err_ref"] for r in rows])
    e2 = np.array([r["err_law"] for r in rows])
    ok1 = np.isfinite(e1) & (e1 > 0)
    ok2 = np.isfinite(e2) & (e2 > 0)
    ax.loglog(h[ok1], e1[ok1], "o-", label=f"vs the {st['ref_kind']} answer at t = {st['t_ref']:g} s")
    ax.loglog(h[ok2], e2[ok2], "s--", label=f"vs {analysis.LAW_LABELS.get(st['law'], st['law'])} at t = {st['t_ref']:g} s")
    rr = st["rich"].get(st["t_ref"])
    if rr and rr["status"] == "monotone" and ok1.any():
        hh = np.geomspace(h.min(), h.max(), 10)
        k = int(np.argmin(h))
        ax.loglog(hh, e1[k] * (hh / h[k]) ** rr["p"], "k:", lw=1, label=f"slope p = {rr['p']:.2f}")
    style_axes(ax, "$l_0$, m", "relative front error", f"{title(key)}: front error against l0", grid=0.25,
               which="both")
    return finish(fig, out / f"conv_error_{tag(key)}.png")


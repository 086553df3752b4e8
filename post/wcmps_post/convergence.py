"""Resolution convergence (issue 6): fronts and depth profiles against the particle spacing l0, the
observed order of convergence of the front at fixed times (Richardson extrapolation from the three
finest spacings with Roache's grid-convergence index), errors against the extrapolated answer and the
analytical late-time laws, speed against error with the Pareto front, and the water dam-break at
several spacings against Martin & Moyce (1952).

The report calls :func:`section` when a campaign has several spacings of the same slope and gate
method (:func:`groups`), or when a water campaign folder is given.
"""

from __future__ import annotations

import html
import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from . import analysis
from .figures import _save, plt, slug
from .io import InputError, _read_csv_numeric, read_campaign

#: Roache's safety factor for the GCI with three or more grids.
FS = 1.25
#: Fixed times (s) at which the front is compared across spacings (those every finest run reaches).
COMPARE_TIMES = (0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0)
#: Water dam-break: Martin & Moyce compared for T = t sqrt(2g/a) <= this.
WATER_T_MAX = 3.0
G = 9.81


# --- Richardson extrapolation and the GCI ---------------------------------------------------------


def richardson(h, f, fs: float = FS, max_iter: int = 200) -> dict:
    """Observed order, extrapolated value and GCI from three solutions f at spacings h (any order).

    The procedure of Celik et al. (2008, J. Fluids Eng. 130, 078001), after Roache (1994): with
    h1 < h2 < h3, e21 = f2 − f1, e32 = f3 − f2, r21 = h2/h1, r32 = h3/h2, the order p solves
    p = |ln|e32/e21| + q(p)| / ln r21, q(p) = ln((r21^p − s)/(r32^p − s)), s = sign(e32/e21) (solved by
    bisection; q = 0 for a constant ratio). The convergence ratio R = e21/e32 classifies the triple:

    * ``monotone``: 0 < R < 1; p, the extrapolated f_ext = (r21^p f1 − f2)/(r21^p − 1) and
      GCI_fine = Fs |(f1 − f2)/f1| / (r21^p − 1) are given.
    * ``oscillatory``: R < 0; no order is claimed (p, f_ext NaN); the uncertainty is bounded by half the
      range of the three values (``band``), GCI = Fs × band / |f1|.
    * ``divergent``: R ≥ 1 (differences grow with refinement); nothing is extrapolated.
    * ``converged``: the two finest agree to rounding (e21 ≈ 0); f_ext = f1, GCI 0.
    * ``invalid``: a missing or non-finite value.

    Returns {status, p, f_ext, gci, R, h, f, band, asymptotic} (asymptotic: GCI32 / (r21^p GCI21),
    ≈ 1 in the asymptotic range; NaN when not monotone)."""
    hf = sorted(zip((float(v) for v in h), (float(v) for v in f)))
    nan = float("nan")
    out = {"status": "invalid", "p": nan, "f_ext": nan, "gci": nan, "R": nan, "band": nan, "asymptotic": nan,
           "h": [a for a, _ in hf], "f": [b for _, b in hf]}
    if len(hf) != 3 or not all(math.isfinite(a) and a > 0 and math.isfinite(b) for a, b in hf):
        return out
    (h1, f1), (h2, f2), (h3, f3) = hf
    if not (h1 < h2 < h3):
        return out
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    scale = max(abs(f1), abs(f2), abs(f3), 1e-300)
    out["band"] = 0.5 * (max(f1, f2, f3) - min(f1, f2, f3))
    if abs(e21) <= 1e-12 * scale:
        out.update(status="converged", f_ext=f1, gci=0.0, R=0.0)
        return out
    if abs(e32) <= 1e-12 * scale:
        out.update(status="divergent", R=math.inf)
        return out
    R = e21 / e32
    out["R"] = R
    if R < 0:
        out.update(status="oscillatory", gci=fs * out["band"] / max(abs(f1), 1e-300))
        return out
    if R >= 1:
        out["status"] = "divergent"
        return out
    # Monotone: e32/e21 = r21^p (r32^p − 1)/(r21^p − 1) for f = f_ext + C h^p (Celik's equation with
    # s = 1), solved by bisection, which unlike the fixed-point iteration also converges when r32 >> r21.
    target = math.log(e32 / e21)

    def F(p):
        return p * math.log(r21) + math.log(math.expm1(p * math.log(r32)) / math.expm1(p * math.log(r21))) - target

    lo, hi = 1e-6, 50.0
    if F(lo) >= 0:  # the differences shrink too slowly for any positive order
        out["status"] = "divergent"
        return out
    if F(hi) <= 0:
        hi = 200.0
        if F(hi) <= 0:
            out["status"] = "invalid"
            return out
    for _ in range(max_iter):
        mid = 0.5 * (lo + hi)
        if F(mid) < 0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13 * max(1.0, hi):
            break
    p = 0.5 * (lo + hi)
    rp = r21**p
    f_ext = (rp * f1 - f2) / (rp - 1)
    gci21 = fs * abs(e21 / f1) / (rp - 1)
    gci32 = fs * abs(e32 / f2) / (r32**p - 1)
    out.update(status="monotone", p=p, f_ext=f_ext, gci=gci21, asymptotic=gci32 / (rp * gci21))
    return out


def describe(rr: dict) -> str:
    """A plain-words reading of a :func:`richardson` result, for tables and notes."""
    st = rr["status"]
    if st == "monotone":
        extra = ""
        if rr["p"] > 6 or rr["p"] < 0.3:
            extra = " (order outside 0.3–6: the spacings are probably not in the asymptotic range; treat with care)"
        return f"monotone, p = {rr['p']:.2f}{extra}"
    if st == "oscillatory":
        return (f"oscillatory (R = {rr['R']:.2f}): no order is claimed; uncertainty ± half the range, "
                f"{rr['band']:.3g}")
    if st == "divergent":
        return "not converging (the differences grow as l0 falls): nothing extrapolated"
    if st == "converged":
        return "the two finest agree: converged to output precision"
    return "not enough finite values (a run ends before this time, or fewer than three spacings)"


# --- Pareto front ----------------------------------------------------------------------------------


def pareto_mask(cost, err) -> np.ndarray:
    """True for the points no other point beats on both cost and error (lower is better on both; a
    point equal on one and better on the other dominates). NaNs are never on the front."""
    cost = np.asarray(cost, float)
    err = np.asarray(err, float)
    n = len(cost)
    ok = np.isfinite(cost) & np.isfinite(err)
    mask = np.zeros(n, bool)
    for i in range(n):
        if not ok[i]:
            continue
        dominated = ok & (cost <= cost[i]) & (err <= err[i]) & ((cost < cost[i]) | (err < err[i]))
        mask[i] = not dominated.any()
    return mask


# --- grouping and sampling -------------------------------------------------------------------------


def _kind(c) -> str:
    return str(c.resolved.get("scene", {}).get("kind", "dam_break"))


def groups(cases) -> dict:
    """{(slope, gate, viscosity scheme): [cases by decreasing l0]} for dam-break groups with two or
    more spacings."""
    g = defaultdict(list)
    for c in cases:
        if _kind(c) == "dam_break":
            g[(c.slope_deg, c.gate, c.viscosity_scheme)].append(c)
    out = {}
    for k, cs in sorted(g.items()):
        cs = sorted(cs, key=lambda c: -c.spacing)
        if len({c.spacing for c in cs}) >= 2:
            out[k] = cs
    return out


def has_study(cases) -> bool:
    return bool(groups(cases))


def front_at(c, t: float) -> float:
    return analysis.interp_at(c.series["t"], c.series["front_x"], t)


def cost_at(c, t: float) -> tuple:
    """(wall seconds, particle-steps) spent to reach simulated time t, from series.csv
    (wall_s, steps and fluid_particles columns); falls back to the whole run scaled by t / t_end."""
    s = c.series
    tt = s["t"]
    if t > tt[-1] + 1e-9:
        return float("nan"), float("nan")
    if "wall_s" in s and np.isfinite(s["wall_s"]).any():
        wall = float(np.interp(t, tt, s["wall_s"]))
    else:
        wall = c.wall_s * t / max(tt[-1], 1e-300)
    if "steps" in s:
        steps = float(np.interp(t, tt, s["steps"]))
    else:
        steps = c.steps * t / max(tt[-1], 1e-300)
    fluid = float(s["fluid_particles"][0]) if "fluid_particles" in s else c.fluid_particles
    return wall, fluid * steps


def compare_times(cs) -> list:
    """Fixed times every one of the three finest runs reaches."""
    fin = cs[-3:]
    tmax = min(float(c.series["t"][-1]) for c in fin)
    return [t for t in COMPARE_TIMES if t <= tmax + 1e-9]


def study(cs, wcmps) -> dict:
    """Richardson at the fixed times, the reference time and the error rows of one group."""
    times = compare_times(cs)
    rich = {}
    if len(cs) >= 3:
        for t in times:
            fin = cs[-3:]
            rich[t] = richardson([c.spacing for c in fin], [front_at(c, t) for c in fin])
    mono = [t for t in times if rich.get(t, {}).get("status") == "monotone"]
    if mono:
        t_ref, ref_kind = mono[-1], "extrapolated"
        x_ref = rich[t_ref]["f_ext"]
    elif times:
        t_ref, ref_kind = times[-1], "finest"
        x_ref = front_at(cs[-1], t_ref)
    else:
        t_ref, ref_kind, x_ref = float("nan"), "none", float("nan")
    law = analysis.late_law(cs[0])
    law_x = {}
    if times:
        try:
            vals = analysis.analytic_fronts(cs[0], times, wcmps, [law])[law]
            law_x = dict(zip(times, (float(v) for v in vals)))
        except InputError:
            law_x = {}
    rows = []
    for c in cs:
        xf = front_at(c, t_ref) if math.isfinite(t_ref) else float("nan")
        wall, ps = cost_at(c, t_ref) if math.isfinite(t_ref) else (float("nan"), float("nan"))
        lx = law_x.get(t_ref, float("nan"))
        try:
            t0, err_vo, _ = analysis.virtual_origin_error(c.series["t"], c.series["front_x"], c, wcmps)
        except InputError:
            t0, err_vo = float("nan"), float("nan")
        rows.append({
            "case": c.name, "l0": c.spacing, "gate": c.gate, "slope": c.slope_deg, "xf": xf,
            # Against the finest run itself (no extrapolation) the finest's error is not measured: NaN.
            "err_ref": (abs(xf - x_ref) / abs(x_ref) if math.isfinite(x_ref) and x_ref
                        and not (ref_kind == "finest" and c is cs[-1]) else float("nan")),
            "err_law": abs(xf - lx) / lx if math.isfinite(lx) and lx > 0 else float("nan"),
            "err_law_late": err_vo, "t0": t0, "t_end": float(c.series["t"][-1]),
            "wall": wall, "ps": ps, "wall_total": c.wall_s, "psps": c.particle_steps_per_s,
            "fluid": c.fluid_particles,
        })
    return {"times": times, "rich": rich, "t_ref": t_ref, "ref_kind": ref_kind, "x_ref": x_ref,
            "law": law, "law_x": law_x, "rows": rows}


# --- figures ---------------------------------------------------------------------------------------


def _tag(key) -> str:
    """File-name part of a group: slope and gate, and `_implicit` for implicit viscosity."""
    slope, gate, scheme = key
    return f"slope{slug(slope)}_{gate}" + ("" if scheme == "explicit" else f"_{scheme}")


def _title(key) -> str:
    slope, gate, scheme = key
    return f"slope {slope:g}°, {gate} gate, {scheme} viscosity"


def _colours(n):
    cmap = plt.get_cmap("viridis")
    return [cmap(0.85 * k / max(1, n - 1)) for k in range(n)]


def fronts_figure(key, cs, st, out: Path, wcmps) -> Path:
    """Left: x_f(t) per spacing with the late-time law; right: x_f at the fixed times against l0 with
    the extrapolated values and their GCI bands."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.6))
    cols = _colours(len(cs))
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
    a.set_xlabel("t, s")
    a.set_ylabel("front $x_f$, m")
    a.set_title(f"{_title(key)}: front against l0", fontsize=10)
    a.grid(which="both", alpha=0.25)
    a.legend(fontsize=7, loc="upper left")
    h = np.array([c.spacing for c in cs])
    tc = _colours(max(1, len(st["times"])))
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
    b.set_xlabel("$l_0$, m")
    b.set_ylabel("$x_f$ at fixed t, m")
    b.set_title("front at fixed times; ★ Richardson extrapolation (l0 → 0), bar: GCI of the finest", fontsize=9)
    b.grid(alpha=0.3)
    b.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return _save(fig, out / f"conv_fronts_{_tag(key)}.png")


def profiles_figure(key, cs, out: Path):
    """h(x) per spacing at the latest profile time all the runs have, and at 1 s."""
    common = set.intersection(*[{round(t, 6) for t in c.profiles if t > 0} for c in cs]) if cs else set()
    if not common:
        return None
    want = sorted({min(common, key=lambda t: abs(t - 1.0)), max(common)})
    fig, axes = plt.subplots(len(want), 1, figsize=(8, 2.8 * len(want)), squeeze=False)
    cols = _colours(len(cs))
    for ax, tw in zip(axes[:, 0], want):
        xmax = 0.0
        for c, col in zip(cs, cols):
            tc = min(c.profiles, key=lambda t: abs(t - tw))
            x, hh = c.profiles[tc]
            ax.plot(x, hh, color=col, lw=1.4, label=f"$l_0$ = {c.spacing:g} m")
            nz = x[hh > 0]
            if len(nz):
                xmax = max(xmax, float(nz.max()))
        ax.set_xlim(0, max(0.1, 1.1 * xmax))
        ax.set_ylabel("h, m")
        ax.set_title(f"{_title(key)}: depth profile at t = {tw:g} s against l0", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("x along the bed from the back wall, m")
    fig.tight_layout()
    return _save(fig, out / f"conv_profiles_{_tag(key)}.png")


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
    ax.set_xlabel("$l_0$, m")
    ax.set_ylabel("relative front error")
    ax.set_title(f"{_title(key)}: front error against l0", fontsize=10)
    ax.grid(which="both", alpha=0.25)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, out / f"conv_error_{_tag(key)}.png")


def speed_error_figure(points, out: Path, name: str, title: str, err_label: str) -> Path:
    """Wall time (left) and particle-steps (right) against error, one point per spacing and gate
    method, the Pareto front joined and ringed. points: [{cost_wall, cost_ps, err, l0, gate, label}]."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    gates = sorted({p["gate"] for p in points})
    markers = dict(zip(gates, "osD^v<>"))
    l0s = sorted({p["l0"] for p in points}, reverse=True)
    cols = dict(zip(l0s, _colours(len(l0s))))
    err = np.array([p["err"] for p in points], float)
    for ax, key, xl in ((axes[0], "cost_wall", "wall time to reach it, s"),
                        (axes[1], "cost_ps", "particle-steps to reach it")):
        cost = np.array([p[key] for p in points], float)
        for p, c, e in zip(points, cost, err):
            if np.isfinite(c) and np.isfinite(e) and c > 0 and e > 0:
                ax.loglog(c, e, markers[p["gate"]], color=cols[p["l0"]], ms=8)
        pm = pareto_mask(np.where(cost > 0, cost, np.nan), np.where(err > 0, err, np.nan))
        if pm.any():
            o = np.argsort(cost[pm])
            ax.loglog(cost[pm][o], err[pm][o], "-", color="crimson", lw=1.2, zorder=0, label="Pareto front")
            ax.loglog(cost[pm], err[pm], "o", ms=14, mfc="none", mec="crimson", mew=1.5)
        for p, c, e in zip(points, cost, err):
            if np.isfinite(c) and np.isfinite(e) and c > 0 and e > 0:
                ax.annotate(f"{p['l0']:g}", (c, e), textcoords="offset points", xytext=(6, 4), fontsize=7)
        ax.set_xlabel(xl)
        ax.set_ylabel(err_label)
        ax.grid(which="both", alpha=0.25)
    handles = [plt.Line2D([], [], marker=markers[g], ls="none", color="0.3", label=f"{g}") for g in gates]
    handles += [plt.Line2D([], [], marker="o", ls="none", color=cols[h], label=f"$l_0$ = {h:g} m") for h in l0s]
    handles += [plt.Line2D([], [], color="crimson", marker="o", mfc="none", label="Pareto front")]
    axes[1].legend(handles=handles, fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, out / name)


# --- implicit against explicit viscosity (issue 9) ------------------------------------------------


def scheme_pairs(cases) -> list:
    """[(explicit case, implicit case)] of dam-break cases alike but for numerics.viscosity, by
    slope, gate and decreasing l0."""
    by = defaultdict(dict)
    for c in cases:
        if _kind(c) == "dam_break":
            by[(c.slope_deg, c.gate, c.spacing)][c.viscosity_scheme] = c
    return [(d["explicit"], d["implicit"]) for k, d in sorted(by.items(), key=lambda kv: (kv[0][0], kv[0][1], -kv[0][2]))
            if "explicit" in d and "implicit" in d]


def shifted_difference(xe, xi, k: int = 1):
    """|x_i − x_e| / x_e at each sample, allowing either series a shift of up to k samples (the
    smallest over the shifts, both ways): two fronts that make the same jump one sample apart
    differ by 0 here."""
    xe, xi = np.asarray(xe, float), np.asarray(xi, float)
    n = len(xe)
    best = np.abs(xi - xe)
    for s in range(1, k + 1):
        for a, b in ((xe, xi), (xi, xe)):
            d = np.full(n, np.inf)
            d[s:] = np.minimum(d[s:], np.abs(b[s:] - a[:-s]))
            d[:-s] = np.minimum(d[:-s], np.abs(b[:-s] - a[s:]))
            best = np.minimum(best, d)
    return best / np.abs(xe)


def scheme_row(ex, im) -> dict:
    """Steps, wall time, CG iterations and front difference of one explicit/implicit pair. The
    front is a particle's position and jumps by a spacing or more when a near-bed particle joins or
    leaves the current: the largest difference is given raw and allowing a shift of one output
    interval (see shifted_difference)."""
    t_end = min(float(ex.series["t"][-1]), float(im.series["t"][-1]))
    tt = np.array([t for t in ex.series["t"] if 0.5 - 1e-9 <= t <= t_end + 1e-9])
    xe = np.array([front_at(ex, t) for t in tt])
    xi = np.array([front_at(im, t) for t in tt])
    rel = np.abs(xi - xe) / np.abs(xe) if len(tt) else np.array([np.nan])
    rel_med = shifted_difference(xe, xi) if len(tt) else np.array([np.nan])
    return {"slope": ex.slope_deg, "gate": ex.gate, "l0": ex.spacing, "fluid": ex.fluid_particles, "t_end": t_end,
            "steps_ex": ex.steps, "steps_im": im.steps, "dt_ex": t_end / ex.steps if ex.steps else float("nan"),
            "dt_im": t_end / im.steps if im.steps else float("nan"), "cg": im.cg_per_step,
            "wall_ex": ex.wall_s, "wall_im": im.wall_s, "speedup": ex.wall_s / im.wall_s if im.wall_s else float("nan"),
            "xf_ex": front_at(ex, t_end), "xf_im": front_at(im, t_end),
            "diff_end": front_at(im, t_end) / front_at(ex, t_end) - 1.0,
            "diff_max": float(np.nanmax(rel)) if len(rel) else float("nan"),
            "diff_max_shifted": float(np.nanmax(rel_med)) if len(rel_med) else float("nan")}


def scheme_figure(rows, out: Path) -> Path:
    """Wall-time speed-up of implicit viscosity (left) and the largest front difference (right)
    against l0, one line per slope and gate."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.4))
    keys = sorted({(r["slope"], r["gate"]) for r in rows})
    cols = _colours(len(keys))
    for k, col in zip(keys, cols):
        rs = sorted([r for r in rows if (r["slope"], r["gate"]) == k], key=lambda r: r["l0"])
        h = [r["l0"] for r in rs]
        a.semilogx(h, [r["speedup"] for r in rs], "o-", color=col, label=f"{k[0]:g}°, {k[1]}")
        b.loglog(h, [max(r["diff_max_shifted"], 1e-6) for r in rs], "s-", color=col, label=f"{k[0]:g}°, {k[1]}")
        b.loglog(h, [max(r["diff_max"], 1e-6) for r in rs], ":", color=col, lw=0.8)
    a.axhline(1.0, color="0.5", lw=0.8, ls=":")
    a.set_xlabel("$l_0$, m")
    a.set_ylabel("wall time explicit / implicit")
    a.set_title("speed-up of implicit viscosity (same t_end, one thread each)", fontsize=10)
    b.axhline(0.02, color="crimson", lw=0.8, ls="--", label="2 % (issue 9)")
    b.set_xlabel("$l_0$, m")
    b.set_ylabel("max |x_f implicit / x_f explicit − 1|, t ≥ 0.5 s")
    b.text(0.02, 0.02, "solid: allowing a shift of one output interval; dotted: raw", transform=b.transAxes,
           fontsize=7)
    b.set_title("front difference, implicit against explicit", fontsize=10)
    for ax in (a, b):
        ax.grid(which="both", alpha=0.25)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, out / "implicit_vs_explicit.png")


def scheme_section(cases, out: Path) -> tuple:
    """(html, figures) of the implicit-against-explicit comparison; empty without pairs."""
    pairs = scheme_pairs(cases)
    if not pairs:
        return "", []
    rows = [scheme_row(ex, im) for ex, im in pairs]
    p = scheme_figure(rows, out)
    h = ["<h3>Implicit against explicit viscosity</h3>",
         "<p>Each pair runs the same case with <code>numerics.viscosity: explicit</code> and <code>implicit</code> "
         "(conjugate gradient, relative tolerance from the case). Steps, mean Δt, CG iterations per step, wall time "
         "(one thread, two cases side by side), and the front x<sub>f</sub>: at the common end time and the largest "
         "relative difference over the output times from 0.5 s on, raw and allowing either front a shift of one output "
         "interval (the front is a particle's position: it jumps by several spacings when a near-bed part of the current "
         "joins it, and two runs that make the same jump one output apart differ for that one sample).</p>",
         _fig(p, "Speed-up of implicit viscosity and the front difference against l0"),
         "<table><tr><th>slope °</th><th>gate</th><th>l0 m</th><th>fluid</th><th>t_end s</th><th>steps explicit</th>"
         "<th>steps implicit</th><th>mean Δt explicit s</th><th>mean Δt implicit s</th><th>CG it./step</th>"
         "<th>wall explicit s</th><th>wall implicit s</th><th>speed-up</th><th>x<sub>f</sub>(t_end) explicit m</th>"
         "<th>x<sub>f</sub>(t_end) implicit m</th><th>difference at t_end</th><th>largest difference, raw</th>"
         "<th>largest, one-interval shift allowed</th></tr>"]
    for r in rows:
        h.append(f"<tr><td>{r['slope']:g}</td><td>{html.escape(r['gate'])}</td><td>{r['l0']:g}</td><td>{_g(r['fluid'], '{:.0f}')}</td>"
                 f"<td>{r['t_end']:g}</td><td>{_g(r['steps_ex'], '{:.0f}')}</td><td>{_g(r['steps_im'], '{:.0f}')}</td>"
                 f"<td>{_g(r['dt_ex'], '{:.3g}')}</td><td>{_g(r['dt_im'], '{:.3g}')}</td><td>{_g(r['cg'], '{:.1f}')}</td>"
                 f"<td>{_g(r['wall_ex'], '{:.1f}')}</td><td>{_g(r['wall_im'], '{:.1f}')}</td><td>{_g(r['speedup'], '{:.2f}')}×</td>"
                 f"<td>{_g(r['xf_ex'], '{:.4f}')}</td><td>{_g(r['xf_im'], '{:.4f}')}</td>"
                 f"<td>{r['diff_end']:+.2%}</td><td>{_pct(r['diff_max'])}</td><td>{_pct(r['diff_max_shifted'])}</td></tr>")
    h.append("</table>")
    return "\n".join(h), [p]


# --- water: Martin & Moyce -------------------------------------------------------------------------


def martin_moyce_path() -> Path | None:
    here = Path(__file__).resolve()
    for up in here.parents:
        for cand in (up.parent / "shared" / "reference" / "data" / "martin_moyce_1952_n2_2.csv",
                     up / "tests" / "data" / "martin_moyce_1952_n2_2.csv"):
            if cand.is_file():
                return cand
    return None


def water_error(c, mm_T, mm_Z) -> tuple:
    """(RMS relative error of Z = x_f/a against Martin & Moyce for T <= 3, points, a, k = sqrt(2g/a))."""
    a = float(c.resolved.get("scene", {}).get("column_width", 0.146))
    k = math.sqrt(2 * G / a)
    T = c.series["t"] * k
    Z = c.series["front_x"] / a
    m = (mm_T <= WATER_T_MAX) & (mm_T >= T[0]) & (mm_T <= T[-1])
    if not m.any():
        return float("nan"), 0, a, k
    zs = np.interp(mm_T[m], T, Z)
    return float(np.sqrt(np.mean((zs / mm_Z[m] - 1) ** 2))), int(m.sum()), a, k


def water_section(water_dir, out: Path, log=print) -> tuple:
    """(html, figures, notes) for a water campaign folder at several spacings."""
    camp = read_campaign(water_dir)
    cs = sorted([c for c in camp.cases if _kind(c) == "water_column"], key=lambda c: -c.spacing)
    if not cs:
        raise InputError(f"{water_dir}: no water_column cases in this folder")
    mp = martin_moyce_path()
    if mp is None:
        raise InputError("martin_moyce_1952_n2_2.csv not found (../shared/reference/data or tests/data)")
    d = _read_csv_numeric(mp, "Martin & Moyce data")
    mm_T, mm_Z = d["T"], d["Z"]
    rows, pts = [], []
    for c in cs:
        err, n, a, k = water_error(c, mm_T, mm_Z)
        t3 = min(WATER_T_MAX / k, float(c.series["t"][-1]))
        wall, ps = cost_at(c, t3)
        rows.append((c, err, n, wall, ps, t3))
        pts.append({"cost_wall": wall, "cost_ps": ps, "err": err, "l0": c.spacing, "gate": "water"})
    figs = []
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    cols = _colours(len(cs))
    for (c, err, n, *_), col in zip(rows, cols):
        a = float(c.resolved.get("scene", {}).get("column_width", 0.146))
        k = math.sqrt(2 * G / a)
        ax.plot(c.series["t"] * k, c.series["front_x"] / a, color=col, lw=1.6,
                label=f"$l_0$ = {c.spacing:g} m (RMS {err:.1%})")
    ax.plot(mm_T, mm_Z, "ko", mfc="none", label="Martin & Moyce (1952), $n^2$ = 2")
    ax.axvline(WATER_T_MAX, color="0.7", ls=":", lw=1)
    ax.set_xlim(0, max(WATER_T_MAX * 1.2, float(mm_T.max())))
    ax.set_ylim(0.9, 4.2)
    ax.set_xlabel(r"$T = t\sqrt{2g/a}$")
    ax.set_ylabel("$Z = x_f / a$")
    ax.set_title("Water dam-break: surge front against l0", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    figs.append(_save(fig, out / "water_convergence.png"))
    figs.append(speed_error_figure(pts, out, "water_speed_error.png",
                                   f"Water dam-break: cost to T = {WATER_T_MAX:g} against RMS error vs Martin & Moyce",
                                   f"RMS relative error of Z, T ≤ {WATER_T_MAX:g}"))
    h = ["<h3>Water dam-break against Martin &amp; Moyce (1952)</h3>",
         f"<p>Campaign <code>{html.escape(str(camp.dir))}</code>: column a = {float(cs[0].resolved.get('scene', {}).get('column_width', 0.146)):g} m. "
         f"Z = x<sub>f</sub>/a against T = t√(2g/a); RMS relative error of Z at the measured points with T ≤ {WATER_T_MAX:g} "
         f"(data <code>{html.escape(mp.name)}</code>). Cost is the wall time and particle-steps each run took to reach T = {WATER_T_MAX:g}.</p>",
         "<table><tr><th>l0 m</th><th>fluid particles</th><th>RMS error</th><th>points</th><th>wall s to T=3</th>"
         "<th>particle-steps to T=3</th><th>particle-steps/s</th><th>t_end s</th><th class=l>status</th></tr>"]
    pm = pareto_mask([r[3] for r in rows], [r[1] for r in rows])
    for (c, err, n, wall, ps, _), on in zip(rows, pm):
        h.append(f"<tr><td>{c.spacing:g}{' ★' if on else ''}</td><td>{c.fluid_particles:.0f}</td><td>{_pct(err)}</td><td>{n}</td>"
                 f"<td>{_g(wall, '{:.2f}')}</td><td>{_g(ps, '{:.3g}')}</td><td>{_g(c.particle_steps_per_s, '{:.3g}')}</td>"
                 f"<td>{float(c.series['t'][-1]):.3g}</td><td class=l>{html.escape(str(c.entry.get('status', 'done')))}"
                 f"{': ' + html.escape(str(c.entry.get('diagnosis', ''))[:300]) if c.entry.get('diagnosis') else ''}</td></tr>")
    h.append("</table><p>★ on the Pareto front (no cheaper run is more accurate).</p>")
    short = [c for c, *_ in rows if float(c.series["t"][-1]) * math.sqrt(2 * G / float(c.resolved.get("scene", {}).get("column_width", 0.146))) < WATER_T_MAX]
    if short:
        h.append('<p class="note">Run(s) ending before T = 3, compared over the measured points they reach only: '
                 + ", ".join(f"l0 = {c.spacing:g} m (t_end {float(c.series['t'][-1]):.3g} s)" for c in short) + ".</p>")
    if len(cs) >= 3:
        T_fix = [1.0, 2.0, 3.0]
        h.append("<p>Observed order of Z at fixed T (three finest): ")
        parts = []
        for Tq in T_fix:
            fin = cs[-3:]
            zs = []
            for c in fin:
                a = float(c.resolved.get("scene", {}).get("column_width", 0.146))
                zs.append(analysis.interp_at(c.series["t"], c.series["front_x"] / a, Tq / math.sqrt(2 * G / a)))
            rr = richardson([c.spacing for c in fin], zs)
            parts.append(f"T = {Tq:g}: {html.escape(describe(rr))}"
                         + (f", Z<sub>ext</sub> = {rr['f_ext']:.3f}, GCI {rr['gci']:.1%}" if rr["status"] == "monotone" else ""))
        h.append("; ".join(parts) + ".</p>")
    h += [_fig(figs[0], "Water dam-break: Z(T) at each spacing against Martin & Moyce"),
          _fig(figs[1], "Water dam-break: speed against error, Pareto front marked")]
    return "\n".join(h), figs, []


# --- the report section ----------------------------------------------------------------------------


def _g(v, fmt="{:.3g}"):
    return fmt.format(v) if v is not None and isinstance(v, (int, float)) and math.isfinite(v) else "—"


def _pct(v):
    return _g(v, "{:.2%}") if v is not None and math.isfinite(v) and abs(v) < 0.01 else _g(v, "{:.1%}")


def _plain(label: str) -> str:
    return label.replace("$", "").replace("^{", "^(").replace("}", ")")


def _fig(p: Path, alt: str) -> str:
    return (f'<figure><img src="{html.escape(p.name)}" alt="{html.escape(alt)}" style="max-width:100%">'
            f"<figcaption>{html.escape(alt)}</figcaption></figure>")


def section(cases, out: Path, wcmps, water_dir=None, log=print) -> tuple:
    """(html, figures, notes) of the convergence section; figures that fail are noted, the rest goes on."""
    out = Path(out)
    figs, notes, h = [], [], []
    gs = groups(cases)
    h.append("<h2>Convergence in the particle spacing, and speed against error</h2>")
    if gs:
        h.append(
            "<p>For each slope and gate method run at several spacings l0: the front x<sub>f</sub>(t) and depth profiles "
            "against l0; the observed order p of the front at fixed times from the three finest spacings by Richardson "
            "extrapolation (Celik et al. 2008, after Roache), with the grid-convergence index GCI<sub>fine</sub> "
            f"(safety factor {FS}); the relative error at a reference time against the extrapolated answer and against the "
            "late-time law (from <code>wcmps analytic front</code>); and the cost of each answer (wall time and "
            "particle-steps to reach the reference time, from series.csv) against its error, with the Pareto front "
            "(no cheaper point is more accurate). The front is the position of a particle, so it moves in steps of "
            "about l0: a non-monotone sequence is said so, and no order is claimed from it.</p>")
    points_by_slope = defaultdict(list)
    for key, cs in gs.items():
        slope, gate, scheme = key
        try:
            st = study(cs, wcmps)
        except Exception as e:
            notes.append(f"convergence study of {_title(key)}: {type(e).__name__}: {e}")
            continue
        h.append(f"<h3>Slope {slope:g}°, {html.escape(gate)} gate, {html.escape(scheme)} viscosity: l0 = "
                 + ", ".join(f"{c.spacing:g}" for c in cs) + " m</h3>")
        for fn, args, what in ((fronts_figure, (key, cs, st, out, wcmps), "fronts against l0"),
                               (profiles_figure, (key, cs, out), "profiles against l0"),
                               (error_figure, (key, st, out), "error against l0")):
            try:
                p = fn(*args)
            except Exception as e:
                notes.append(f"{what} at {_title(key)} failed: {type(e).__name__}: {e}")
                log(f"warning: {what} failed: {e}")
                continue
            if p:
                figs.append(p)
                h.append(_fig(p, f"{_title(key)}: {what}"))
        if st["rich"]:
            fin = cs[-3:]
            h.append("<table><tr><th>t s</th>" + "".join(f"<th>x<sub>f</sub> l0={c.spacing:g}</th>" for c in fin)
                     + "<th>R = e21/e32</th><th>observed p</th><th>x<sub>f</sub> extrapolated</th><th>GCI fine</th>"
                     "<th>asymptotic (≈1)</th><th class=l>reading</th></tr>")
            for t, rr in st["rich"].items():
                fs = rr["f"]  # fine to coarse
                h.append(f"<tr><td>{t:g}</td>" + "".join(f"<td>{v:.4f}</td>" for v in fs[::-1])
                         + f"<td>{_g(rr['R'], '{:.3f}')}</td><td>{_g(rr['p'], '{:.2f}')}</td><td>{_g(rr['f_ext'], '{:.4f}')}</td>"
                         f"<td>{_pct(rr['gci'])}</td><td>{_g(rr['asymptotic'], '{:.3f}')}</td>"
                         f"<td class=l>{html.escape(describe(rr))}</td></tr>")
            h.append("</table>")
        else:
            h.append('<p class="note">Fewer than three spacings reach a common fixed time: no Richardson extrapolation.</p>')
        if st["ref_kind"] == "finest":
            h.append(f'<p class="note">No fixed time gives monotone convergence; errors are against the finest run '
                     f'(l0 = {cs[-1].spacing:g} m) at t = {st["t_ref"]:g} s, which understates the finest run\'s own error.</p>')
        h.append(f"<p>Errors at t<sub>ref</sub> = {st['t_ref']:g} s against the {st['ref_kind']} front "
                 f"x<sub>f</sub> = {_g(st['x_ref'], '{:.4f}')} m and against {html.escape(_plain(analysis.LAW_LABELS.get(st['law'], st['law'])))} "
                 f"= {_g(st['law_x'].get(st['t_ref'], float('nan')), '{:.4f}')} m; the late-law error is also given as the rms "
                 "over each run's last half after fitting the virtual origin (the report's definition; each run's own window).</p>")
        h.append(f"<table><tr><th>l0 m</th><th>fluid</th><th>t_end s</th><th>x<sub>f</sub>(t<sub>ref</sub>) m</th>"
                 f"<th>error vs {st['ref_kind']}</th><th>error vs law at t<sub>ref</sub></th><th>rms vs law, last half</th>"
                 "<th>wall s to t<sub>ref</sub></th><th>particle-steps to t<sub>ref</sub></th><th>wall s, whole run</th>"
                 "<th>particle-steps/s</th></tr>")
        for r in st["rows"]:
            h.append(f"<tr><td>{r['l0']:g}</td><td>{_g(r['fluid'], '{:.0f}')}</td><td>{r['t_end']:g}</td><td>{_g(r['xf'], '{:.4f}')}</td>"
                     f"<td>{_pct(r['err_ref'])}</td><td>{_pct(r['err_law'])}</td><td>{_pct(r['err_law_late'])}</td>"
                     f"<td>{_g(r['wall'], '{:.1f}')}</td><td>{_g(r['ps'], '{:.3g}')}</td><td>{_g(r['wall_total'], '{:.1f}')}</td>"
                     f"<td>{_g(r['psps'], '{:.3g}')}</td></tr>")
            points_by_slope[slope].append({"cost_wall": r["wall"], "cost_ps": r["ps"], "err": r["err_ref"],
                                           "l0": r["l0"], "gate": f"{gate}, {scheme}"})
        h.append("</table>")
    for slope, pts in sorted(points_by_slope.items()):
        try:
            p = speed_error_figure(pts, out, f"speed_error_slope{slug(slope)}.png",
                                   f"Slope {slope:g}°: cost of the front at t_ref against its error (each gate method and viscosity scheme vs its own reference)",
                                   "relative front error vs extrapolated")
        except Exception as e:
            notes.append(f"speed-error figure at {slope:g}° failed: {type(e).__name__}: {e}")
            continue
        figs.append(p)
        h.append(f"<h3>Speed against error, slope {slope:g}°</h3>" + _fig(
            p, f"Slope {slope:g}°: wall time and particle-steps against the front error, one point per spacing, gate "
               "method and viscosity scheme (marker: gate and scheme; label: l0); the Pareto front in red"))
    try:
        sh, sf = scheme_section(cases, out)
        h.append(sh)
        figs += sf
    except Exception as e:
        notes.append(f"implicit against explicit viscosity: {type(e).__name__}: {e}")
    if water_dir is not None:
        try:
            wh, wf, wn = water_section(water_dir, out, log)
            h.append(wh)
            figs += wf
            notes += wn
        except Exception as e:
            msg = f"water convergence from {water_dir}: {type(e).__name__}: {e}"
            notes.append(msg)
            h.append(f'<p class="note">{html.escape(msg)}</p>')
    return "\n".join(h), figs, notes


def has_water(cases) -> bool:
    """True when the campaign itself holds water-column cases at two or more spacings."""
    return len({c.spacing for c in cases if _kind(c) == "water_column"}) >= 2


def only_water(cases) -> bool:
    return bool(cases) and all(_kind(c) == "water_column" for c in cases)


def water_report(camp, out: Path, wcmps, css: str, t_start: float, log=print) -> dict:
    """index.html for a campaign of water dam-breaks only (`make report CAMPAIGN=runs/water`): the
    Martin & Moyce comparison against l0 with speed against error."""
    import time

    h, figs, notes = water_section(camp.dir, out, log)
    secs = time.time() - t_start
    body = [f"<h1>wcmps report: water dam-break campaign <code>{html.escape(str(camp.name))}</code></h1>",
            f"<p>{len(camp.cases)} case(s) at l0 = " + ", ".join(f"{c.spacing:g}" for c in sorted(camp.cases, key=lambda c: -c.spacing))
            + " m.</p>", "<h2>Convergence in the particle spacing, and speed against error</h2>", h]
    if camp.skipped:
        notes += [f"{n}: {w}" for n, w in camp.skipped]
    if notes:
        body.append("<h2>Notes</h2><ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>")
    body.append(f"<p style='color:#777;font-size:.85em'>Built by wcmps_post in {secs:.1f} s.</p>")
    index = out / "index.html"
    index.write_text("<!DOCTYPE html><html><head><meta charset='utf-8'><title>wcmps report: "
                     + html.escape(str(camp.name)) + f"</title><style>{css}</style></head><body>"
                     + "\n".join(body) + "</body></html>\n")
    return {"index": index, "figures": figs, "notes": notes, "seconds": secs, "rows": [], "gifs": []}

"""Implicit viscosity (issue 9) and the semi-implicit pressure (issue 15) against explicit
viscosity: pairs of cases alike but for the scheme, their cost and front difference, the figure and
the report part."""

from __future__ import annotations

import html
from collections import defaultdict
from pathlib import Path

import numpy as np

from ..common import colours, finish, img, num, pct, plt, style_axes
from ..profiles import COUNTED, depth_at
from .data import dam_breaks, front_at

OTHERS = ("implicit", "semi-implicit")


def scheme_pairs(cases) -> list:
    """[(explicit case, other case)] of dam-break cases alike but for the scheme (the other:
    implicit viscosity, then the semi-implicit pressure), by slope, gate and decreasing l0."""
    by = defaultdict(dict)
    for c in dam_breaks(cases):
        by[(c.slope_deg, c.gate, c.spacing)][c.scheme] = c
    return [(d["explicit"], d[o]) for k, d in sorted(by.items(), key=lambda kv: (kv[0][0], kv[0][1], -kv[0][2]))
            for o in OTHERS if "explicit" in d and o in d]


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
    front is the nose of the smoothed depth; the largest difference is given raw and allowing a
    shift of one output interval (see shifted_difference), which also absorbs a sub-spacing lag of
    a thin nose."""
    t_end = min(float(ex.series["t"][-1]), float(im.series["t"][-1]))
    tt = np.array([t for t in ex.series["t"] if 0.5 - 1e-9 <= t <= t_end + 1e-9])
    xe = np.array([front_at(ex, t) for t in tt])
    xi = np.array([front_at(im, t) for t in tt])
    rel = np.abs(xi - xe) / np.abs(xe) if len(tt) else np.array([np.nan])
    rel_med = shifted_difference(xe, xi) if len(tt) else np.array([np.nan])
    return {"scheme": im.scheme, "ppe": im.ppe_per_step if im.scheme == "semi-implicit" else float("nan"),
            "slope": ex.slope_deg, "gate": ex.gate, "l0": ex.spacing, "fluid": ex.fluid_particles, "t_end": t_end,
            "steps_ex": ex.steps, "steps_im": im.steps, "dt_ex": t_end / ex.steps if ex.steps else float("nan"),
            "dt_im": t_end / im.steps if im.steps else float("nan"), "cg": im.cg_per_step,
            "wall_ex": ex.wall_s, "wall_im": im.wall_s, "speedup": ex.wall_s / im.wall_s if im.wall_s else float("nan"),
            "xf_ex": front_at(ex, t_end), "xf_im": front_at(im, t_end),
            "diff_end": front_at(im, t_end) / front_at(ex, t_end) - 1.0,
            "diff_max": float(np.nanmax(rel)) if len(rel) else float("nan"),
            "diff_max_shifted": float(np.nanmax(rel_med)) if len(rel_med) else float("nan")}


def scheme_figure(rows, out: Path) -> Path:
    """Wall-time speed-up over explicit viscosity (left) and the largest front difference (right)
    against l0, one line per scheme, slope and gate (solid: implicit viscosity; dashed:
    semi-implicit pressure)."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.4))
    keys = sorted({(r["slope"], r["gate"]) for r in rows})
    cols = colours(len(keys))
    for k, col in zip(keys, cols):
        for scheme, ls in (("implicit", "-"), ("semi-implicit", "--")):
            rs = sorted([r for r in rows if (r["slope"], r["gate"]) == k and r["scheme"] == scheme],
                        key=lambda r: r["l0"])
            if not rs:
                continue
            h = [r["l0"] for r in rs]
            lab = f"{k[0]:g}°, {k[1]}, {scheme}"
            a.semilogx(h, [r["speedup"] for r in rs], "o" + ls, color=col, label=lab)
            b.loglog(h, [max(r["diff_max_shifted"], 1e-6) for r in rs], "s" + ls, color=col, label=lab)
            b.loglog(h, [max(r["diff_max"], 1e-6) for r in rs], ":", color=col, lw=0.8)
    a.axhline(1.0, color="0.5", lw=0.8, ls=":")
    style_axes(a, "$l_0$, m", "wall time explicit / scheme",
               "speed-up over explicit viscosity (same t_end, one thread each)", grid=0.25, which="both")
    b.axhline(0.02, color="crimson", lw=0.8, ls="--", label="2 % (issue 9)")
    b.text(0.02, 0.02, "solid: allowing a shift of one output interval; dotted: raw", transform=b.transAxes,
           fontsize=7)
    style_axes(b, "$l_0$, m", "max |x_f scheme / x_f explicit − 1|, t ≥ 0.5 s",
               "front difference against explicit viscosity", grid=0.25, which="both")
    return finish(fig, out / "implicit_vs_explicit.png")


def profile_pairs(pairs) -> list:
    """Per slope and gate, the semi-implicit pair with the latest common profile time (the
    finer spacing on a tie), for the depth-profile comparison."""
    best = {}
    for ex, im in pairs:
        if im.scheme != "semi-implicit":
            continue
        common = {round(t, 6) for t in ex.profiles if t > 0} & {round(t, 6) for t in im.profiles if t > 0}
        if not common:
            continue
        k = (ex.slope_deg, ex.gate)
        rank = (max(common), -ex.spacing)
        if k not in best or rank > best[k][0]:
            best[k] = (rank, ex, im, sorted(common))
    return [best[k][1:] for k in sorted(best)]


def profiles_figure(chosen, out: Path):
    """h(x) of WC-MPS (explicit viscosity, solid) and the semi-implicit pressure (dashed) at the
    earliest and the latest common profile time, one panel per slope and gate."""
    if not chosen:
        return None
    fig, axes = plt.subplots(len(chosen), 1, figsize=(8, 2.8 * len(chosen)), squeeze=False)
    for ax, (ex, im, times) in zip(axes[:, 0], chosen):
        want = sorted({times[0], times[-1]})
        xmax = 0.0
        for tw, col in zip(want, colours(len(want))):
            for c, ls, who in ((ex, "-", "WC-MPS"), (im, "--", "semi-implicit")):
                tc = min(c.profiles, key=lambda t: abs(t - tw))
                x, hh, _ = depth_at(c, tc)
                ax.plot(x, hh, ls, color=col, lw=1.4, label=f"{who}, t = {tw:g} s")
                nz = x[hh > 0]
                if len(nz):
                    xmax = max(xmax, float(nz.max()))
        ax.set_xlim(0, max(0.1, 1.1 * xmax))
        style_axes(ax, None, "h, m", f"slope {ex.slope_deg:g}°, {ex.gate} gate, l0 = {ex.spacing:g} m: "
                                     "depth profiles, WC-MPS and semi-implicit")
    axes[-1, 0].set_xlabel("x along the bed from the back wall, m")
    return finish(fig, out / "semi_implicit_profiles.png")


def scheme_section(cases, out: Path) -> tuple:
    """(html, figures) of the schemes against explicit viscosity; empty without pairs."""
    pairs = scheme_pairs(cases)
    if not pairs:
        return "", []
    rows = [scheme_row(ex, im) for ex, im in pairs]
    p = scheme_figure(rows, out)
    h = ["<h3>Implicit viscosity and the semi-implicit pressure against explicit viscosity</h3>",
         "<p>Each pair runs the same case with <code>numerics.viscosity: explicit</code> and either <code>implicit</code> "
         "viscosity (conjugate gradient, relative tolerance from the case) or <code>numerics.pressure: semi_implicit</code> "
         "(a pressure Poisson equation, no sound speed; its viscosity implicit). Steps, mean Δt, CG iterations per step "
         "(viscous; PPE for the semi-implicit pressure), wall time "
         "(one thread, two cases side by side), and the front x<sub>f</sub>: at the common end time and the largest "
         "relative difference over the output times from 0.5 s on, raw and allowing either front a shift of one output "
         "interval (the front is the nose of the smoothed depth; a thin nose of two to five rows is fixed only to about "
         "±0.5 l0, so two runs can differ by that much for a sample or two).</p>",
         img(p, "Speed-up over explicit viscosity and the front difference against l0"),
         "<table><tr><th>scheme</th><th>slope °</th><th>gate</th><th>l0 m</th><th>fluid</th><th>t_end s</th><th>steps explicit</th>"
         "<th>steps scheme</th><th>mean Δt explicit s</th><th>mean Δt scheme s</th><th>viscous CG it./step</th>"
         "<th>PPE it./step</th><th>wall explicit s</th><th>wall scheme s</th><th>speed-up</th><th>x<sub>f</sub>(t_end) explicit m</th>"
         "<th>x<sub>f</sub>(t_end) scheme m</th><th>difference at t_end</th><th>largest difference, raw</th>"
         "<th>largest, one-interval shift allowed</th></tr>"]
    for r in rows:
        h.append(f"<tr><td>{html.escape(r['scheme'])}</td><td>{r['slope']:g}</td><td>{html.escape(r['gate'])}</td><td>{r['l0']:g}</td><td>{num(r['fluid'], '{:.0f}')}</td>"
                 f"<td>{r['t_end']:g}</td><td>{num(r['steps_ex'], '{:.0f}')}</td><td>{num(r['steps_im'], '{:.0f}')}</td>"
                 f"<td>{num(r['dt_ex'], '{:.3g}')}</td><td>{num(r['dt_im'], '{:.3g}')}</td><td>{num(r['cg'], '{:.1f}')}</td><td>{num(r['ppe'], '{:.1f}')}</td>"
                 f"<td>{num(r['wall_ex'], '{:.1f}')}</td><td>{num(r['wall_im'], '{:.1f}')}</td><td>{num(r['speedup'], '{:.2f}')}×</td>"
                 f"<td>{num(r['xf_ex'], '{:.4f}')}</td><td>{num(r['xf_im'], '{:.4f}')}</td>"
                 f"<td>{r['diff_end']:+.2%}</td><td>{pct(r['diff_max'])}</td><td>{pct(r['diff_max_shifted'])}</td></tr>")
    h.append("</table>")
    figs = [p]
    chosen = profile_pairs(pairs)
    pp = profiles_figure(chosen, out)
    if pp:
        figs.append(pp)
        h += ["<h3>Depth profiles: the semi-implicit pressure beside WC-MPS</h3>",
              "<p>The smoothed depth h(x) of the same case with WC-MPS (explicit viscosity, solid) and the "
              "semi-implicit pressure (dashed), at the first and the last profile time both runs have, at the "
              "spacing that reaches the latest time. " + COUNTED + "</p>",
              img(pp, "Depth profiles of WC-MPS and the semi-implicit pressure")]
    return "\n".join(h), figs


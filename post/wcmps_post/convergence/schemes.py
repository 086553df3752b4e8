"""Implicit against explicit viscosity (issue 9): pairs of cases alike but for numerics.viscosity,
their cost and front difference, the figure and the report part."""

from __future__ import annotations

import html
from collections import defaultdict
from pathlib import Path

import numpy as np

from ..common import colours, finish, img, num, pct, plt, style_axes
from .data import dam_breaks, front_at

def scheme_pairs(cases) -> list:
    """[(explicit case, implicit case)] of dam-break cases alike but for numerics.viscosity, by
    slope, gate and decreasing l0."""
    by = defaultdict(dict)
    for c in dam_breaks(cases):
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
    cols = colours(len(keys))
    for k, col in zip(keys, cols):
        rs = sorted([r for r in rows if (r["slope"], r["gate"]) == k], key=lambda r: r["l0"])
        h = [r["l0"] for r in rs]
        a.semilogx(h, [r["speedup"] for r in rs], "o-", color=col, label=f"{k[0]:g}°, {k[1]}")
        b.loglog(h, [max(r["diff_max_shifted"], 1e-6) for r in rs], "s-", color=col, label=f"{k[0]:g}°, {k[1]}")
        b.loglog(h, [max(r["diff_max"], 1e-6) for r in rs], ":", color=col, lw=0.8)
    a.axhline(1.0, color="0.5", lw=0.8, ls=":")
    style_axes(a, "$l_0$, m", "wall time explicit / implicit",
               "speed-up of implicit viscosity (same t_end, one thread each)", grid=0.25, which="both")
    b.axhline(0.02, color="crimson", lw=0.8, ls="--", label="2 % (issue 9)")
    b.text(0.02, 0.02, "solid: allowing a shift of one output interval; dotted: raw", transform=b.transAxes,
           fontsize=7)
    style_axes(b, "$l_0$, m", "max |x_f implicit / x_f explicit − 1|, t ≥ 0.5 s",
               "front difference, implicit against explicit", grid=0.25, which="both")
    return finish(fig, out / "implicit_vs_explicit.png")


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
         img(p, "Speed-up of implicit viscosity and the front difference against l0"),
         "<table><tr><th>slope °</th><th>gate</th><th>l0 m</th><th>fluid</th><th>t_end s</th><th>steps explicit</th>"
         "<th>steps implicit</th><th>mean Δt explicit s</th><th>mean Δt implicit s</th><th>CG it./step</th>"
         "<th>wall explicit s</th><th>wall implicit s</th><th>speed-up</th><th>x<sub>f</sub>(t_end) explicit m</th>"
         "<th>x<sub>f</sub>(t_end) implicit m</th><th>difference at t_end</th><th>largest difference, raw</th>"
         "<th>largest, one-interval shift allowed</th></tr>"]
    for r in rows:
        h.append(f"<tr><td>{r['slope']:g}</td><td>{html.escape(r['gate'])}</td><td>{r['l0']:g}</td><td>{num(r['fluid'], '{:.0f}')}</td>"
                 f"<td>{r['t_end']:g}</td><td>{num(r['steps_ex'], '{:.0f}')}</td><td>{num(r['steps_im'], '{:.0f}')}</td>"
                 f"<td>{num(r['dt_ex'], '{:.3g}')}</td><td>{num(r['dt_im'], '{:.3g}')}</td><td>{num(r['cg'], '{:.1f}')}</td>"
                 f"<td>{num(r['wall_ex'], '{:.1f}')}</td><td>{num(r['wall_im'], '{:.1f}')}</td><td>{num(r['speedup'], '{:.2f}')}×</td>"
                 f"<td>{num(r['xf_ex'], '{:.4f}')}</td><td>{num(r['xf_im'], '{:.4f}')}</td>"
                 f"<td>{r['diff_end']:+.2%}</td><td>{pct(r['diff_max'])}</td><td>{pct(r['diff_max_shifted'])}</td></tr>")
    h.append("</table>")
    return "\n".join(h), [p]


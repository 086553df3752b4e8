"""The water dam-break at several spacings against Martin & Moyce (1952): the error, the figures,
the report part and the page of a water-only campaign."""

from __future__ import annotations

import html
import math
import time
from pathlib import Path

import numpy as np

from .. import analysis
from ..common import G, colours, finish, img, notes_html, num, pct, plt, style_axes, write_page
from ..io import InputError, _read_csv_numeric, read_campaign
from .data import cost_at, scene_kind
from .richardson import describe, richardson
from .speed import pareto_mask, speed_error_figure

#: Water dam-break: Martin & Moyce compared for T = t sqrt(2g/a) <= this.
WATER_T_MAX = 3.0


def martin_moyce_path() -> Path | None:
    """The Martin & Moyce (1952) data file (n² = 2 column): ../shared/reference/data above the
    package, else a tests/data folder; None when neither is found."""
    here = Path(__file__).resolve()
    for up in here.parents:
        for cand in (up.parent / "shared" / "reference" / "data" / "martin_moyce_1952_n2_2.csv",
                     up / "tests" / "data" / "martin_moyce_1952_n2_2.csv"):
            if cand.is_file():
                return cand
    return None


def column(c) -> tuple:
    """(column width a in m, k = sqrt(2g/a) in 1/s) of a water case: T = k t, Z = x_f / a."""
    a = float(c.resolved.get("scene", {}).get("column_width", 0.146))
    return a, math.sqrt(2 * G / a)


def water_error(c, mm_T, mm_Z) -> tuple:
    """(RMS relative error of Z = x_f/a against Martin & Moyce for T <= 3, points, a, k = sqrt(2g/a))."""
    a, k = column(c)
    T = c.series["t"] * k
    Z = c.series["front_x"] / a
    m = (mm_T <= WATER_T_MAX) & (mm_T >= T[0]) & (mm_T <= T[-1])
    if not m.any():
        return float("nan"), 0, a, k
    zs = np.interp(mm_T[m], T, Z)
    return float(np.sqrt(np.mean((zs / mm_Z[m] - 1) ** 2))), int(m.sum()), a, k


def _water_figure(rows, mm_T, mm_Z, out: Path) -> Path:
    """Z(T) at each spacing against the measured points."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    cols = colours(len(rows))
    for (c, err, n, *_), col in zip(rows, cols):
        a, k = column(c)
        ax.plot(c.series["t"] * k, c.series["front_x"] / a, color=col, lw=1.6,
                label=f"$l_0$ = {c.spacing:g} m (RMS {err:.1%})")
    ax.plot(mm_T, mm_Z, "ko", mfc="none", label="Martin & Moyce (1952), $n^2$ = 2")
    ax.axvline(WATER_T_MAX, color="0.7", ls=":", lw=1)
    ax.set_xlim(0, max(WATER_T_MAX * 1.2, float(mm_T.max())))
    ax.set_ylim(0.9, 4.2)
    style_axes(ax, r"$T = t\sqrt{2g/a}$", "$Z = x_f / a$", "Water dam-break: surge front against l0")
    return finish(fig, out / "water_convergence.png")


def _water_table(rows) -> list:
    """The table rows per spacing, ★ on the Pareto front, and the note on runs ending before T = 3."""
    h = ["<table><tr><th>l0 m</th><th>fluid particles</th><th>RMS error</th><th>points</th><th>wall s to T=3</th>"
         "<th>particle-steps to T=3</th><th>particle-steps/s</th><th>t_end s</th><th class=l>status</th></tr>"]
    pm = pareto_mask([r[3] for r in rows], [r[1] for r in rows])
    for (c, err, n, wall, ps, _), on in zip(rows, pm):
        h.append(f"<tr><td>{c.spacing:g}{' ★' if on else ''}</td><td>{c.fluid_particles:.0f}</td><td>{pct(err)}</td><td>{n}</td>"
                 f"<td>{num(wall, '{:.2f}')}</td><td>{num(ps, '{:.3g}')}</td><td>{num(c.particle_steps_per_s, '{:.3g}')}</td>"
                 f"<td>{float(c.series['t'][-1]):.3g}</td><td class=l>{html.escape(str(c.entry.get('status', 'done')))}"
                 f"{': ' + html.escape(str(c.entry.get('diagnosis', ''))[:300]) if c.entry.get('diagnosis') else ''}</td></tr>")
    h.append("</table><p>★ on the Pareto front (no cheaper run is more accurate).</p>")
    short = [c for c, *_ in rows if float(c.series["t"][-1]) * column(c)[1] < WATER_T_MAX]
    if short:
        h.append('<p class="note">Run(s) ending before T = 3, compared over the measured points they reach only: '
                 + ", ".join(f"l0 = {c.spacing:g} m (t_end {float(c.series['t'][-1]):.3g} s)" for c in short) + ".</p>")
    return h


def _water_orders(cs) -> str:
    """The observed order of Z at T = 1, 2, 3 from the three finest spacings, in words."""
    parts = []
    for Tq in (1.0, 2.0, 3.0):
        fin = cs[-3:]
        zs = []
        for c in fin:
            a, k = column(c)
            zs.append(analysis.interp_at(c.series["t"], c.series["front_x"] / a, Tq / k))
        rr = richardson([c.spacing for c in fin], zs)
        parts.append(f"T = {Tq:g}: {html.escape(describe(rr))}"
                     + (f", Z<sub>ext</sub> = {rr['f_ext']:.3f}, GCI {rr['gci']:.1%}" if rr["status"] == "monotone" else ""))
    return "<p>Observed order of Z at fixed T (three finest): \n" + "; ".join(parts) + ".</p>"


def water_section(water_dir, out: Path, log=print) -> tuple:
    """(html, figures, notes) for a water campaign folder at several spacings."""
    camp = read_campaign(water_dir)
    cs = sorted([c for c in camp.cases if scene_kind(c) == "water_column"], key=lambda c: -c.spacing)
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
    figs = [_water_figure(rows, mm_T, mm_Z, out),
            speed_error_figure(pts, out, "water_speed_error.png",
                               f"Water dam-break: cost to T = {WATER_T_MAX:g} against RMS error vs Martin & Moyce",
                               f"RMS relative error of Z, T ≤ {WATER_T_MAX:g}")]
    h = ["<h3>Water dam-break against Martin &amp; Moyce (1952)</h3>",
         f"<p>Campaign <code>{html.escape(str(camp.dir))}</code>: column a = {column(cs[0])[0]:g} m. "
         f"Z = x<sub>f</sub>/a against T = t√(2g/a); RMS relative error of Z at the measured points with T ≤ {WATER_T_MAX:g} "
         f"(data <code>{html.escape(mp.name)}</code>). Cost is the wall time and particle-steps each run took to reach T = {WATER_T_MAX:g}.</p>"]
    h += _water_table(rows)
    if len(cs) >= 3:
        h.append(_water_orders(cs))
    h += [img(figs[0], "Water dam-break: Z(T) at each spacing against Martin & Moyce"),
          img(figs[1], "Water dam-break: speed against error, Pareto front marked")]
    return "\n".join(h), figs, []


def water_report(camp, out: Path, wcmps, css: str, t_start: float, log=print) -> dict:
    """index.html for a campaign of water dam-breaks only (`make report CAMPAIGN=runs/water`): the
    Martin & Moyce comparison against l0 with speed against error."""
    h, figs, notes = water_section(camp.dir, out, log)
    secs = time.time() - t_start
    body = [f"<h1>wcmps report: water dam-break campaign <code>{html.escape(str(camp.name))}</code></h1>",
            f"<p>{len(camp.cases)} case(s) at l0 = " + ", ".join(f"{c.spacing:g}" for c in sorted(camp.cases, key=lambda c: -c.spacing))
            + " m.</p>", "<h2>Convergence in the particle spacing, and speed against error</h2>", h]
    if camp.skipped:
        notes += [f"{n}: {w}" for n, w in camp.skipped]
    if notes:
        body.append(notes_html(notes))
    body.append(f"<p style='color:#777;font-size:.85em'>Built by wcmps_post in {secs:.1f} s.</p>")
    index = write_page(out, str(camp.name), css, body)
    return {"index": index, "figures": figs, "notes": notes, "seconds": secs, "rows": [], "gifs": []}

"""Build report/index.html and its figures from a campaign folder."""

from __future__ import annotations

import html
import time
import traceback
from pathlib import Path

from . import analysis, convergence, figures, profiles
from .common import img, notes_html, num, plain, write_page
from .convergence.group_figures import scheme_words
from .io import Campaign, find_measured_fronts, read_campaign, read_measured_fronts


CSS = """
body{font-family:system-ui,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:1em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:.25em .6em;text-align:right}
th{background:#f0f0f0}td.l,th.l{text-align:left}figure{margin:1em 0}figcaption{font-size:.85em;color:#555}
.note{background:#fff7e0;border-left:4px solid #e0a800;padding:.5em 1em;margin:.8em 0}
.row{display:flex;flex-wrap:wrap;gap:1em}.row figure{flex:1 1 45%}
code{background:#f4f4f4;padding:0 .2em}
"""


class _Page:
    """What the report's parts share: the campaign, the cases shown, the output folder, the binary
    and the page being built (body parts, figure paths, notes)."""

    def __init__(self, camp, cases, out: Path, wbin: Path, log):
        self.camp, self.cases, self.out, self.wbin, self.log = camp, cases, out, wbin, log
        self.body, self.figs, self.notes = [], [], []

    def fig_ok(self, fn, *a, what=""):
        """fn(*a), or None when it fails: the failure goes to the notes and the log, the rest goes on."""
        try:
            return fn(*a)
        except Exception as e:  # a figure that fails is reported, the rest goes on
            msg = f"{what} failed: {type(e).__name__}: {e}"
            self.notes.append(msg)
            self.log("warning: " + msg)
            self.log(traceback.format_exc(limit=3))
            return None


def _values(vs, fmt="{:g}") -> str:
    """Distinct values, formatted, in order: `0.51` or `0.5, 0.51`."""
    out = []
    for v in vs:
        t = fmt.format(v)
        if t not in out:
            out.append(t)
    return ", ".join(out)


def geometry_banner(cases) -> str:
    """The note on a reconstructed geometry, every figure in it from the resolved cases (L, H, α,
    the fluid area q = L (H − (L/2) tan α), the canal width where one is set); '' when no case is
    marked scene.reconstructed_geometry."""
    rec = [c for c in cases if c.reconstructed]
    if not rec:
        return ""
    L = _values(sorted({c.reservoir_length for c in rec}))
    qs = [c.q_resolved for c in rec]
    q_lo, q_hi = min(qs), max(qs)
    slopes = sorted({c.slope_deg for c in rec})
    if q_hi - q_lo <= 0.01 * q_hi:
        q = (f"the same fluid area per unit width q = L (H − (L/2) tan α) = {sum(qs) / len(qs):.4f} m² for every "
             f"slope" + (f" ({q_lo:.4f}–{q_hi:.4f} m²)" if f"{q_lo:.4f}" != f"{q_hi:.4f}" else ""))
    else:
        q = "fluid areas per unit width q = L (H − (L/2) tan α) of " + "; ".join(
            f"{s:g}°: {_values(sorted({c.q_resolved for c in rec if c.slope_deg == s}), '{:.4f}')} m²" for s in slopes)
    H = "; ".join(f"{s:g}°: {_values(sorted({c.fill_depth for c in rec if c.slope_deg == s}), '{:.3g}')} m"
                  for s in slopes)
    widths = sorted({c.canal_width for c in rec if c.canal_width is not None})
    W = f", canal width W = {_values(widths)} m (side-wall friction)" if widths else ""
    who = "these runs" if len(rec) == len(cases) else f"{len(rec)} of the {len(cases)} cases"
    return ('<p class="note"><b>The geometry is reconstructed</b> (scene.reconstructed_geometry). The thesis\'s '
            "Tables 4-1, 4-2 and A.1 (reservoir length, canal width, H and h0 per slope) are lost; "
            f"{who} use, from their resolved cases: L = {html.escape(L)} m, {html.escape(q)}, "
            f"H at the gate {html.escape(H)}{html.escape(W)}. With the published tables, only the campaign file "
            "changes.</p>")


def _cases_part(pg: _Page, by_slope):
    """Title, the checks of every case and the table of cases and numerics."""
    body, notes, camp, cases, wbin = pg.body, pg.notes, pg.camp, pg.cases, pg.wbin
    body.append(f"<h1>wcmps study report: campaign <code>{html.escape(str(camp.name))}</code></h1>")
    schemes = _values((scheme_words(c.scheme) for c in cases), "{}")
    body.append(
        f"<p>Campaign folder <code>{html.escape(str(camp.dir))}</code>; {len(cases)} case(s) read"
        + (f", {len(camp.skipped)} not read" if camp.skipped else "")
        + f". 2D dam-breaks ({html.escape(schemes)}) of a fluid of "
        f"ρ = {_values(c.rho for c in cases)} kg/m³ and μ = {_values(c.mu for c in cases)} Pa·s on beds of "
        f"{', '.join(f'{s:g}°' for s in by_slope)}; "
        "x runs along the bed from the reservoir's back wall, fronts are distances from that wall.</p>"
    )
    banner = geometry_banner(cases)
    if banner:
        body.append(banner)
    # The checks of every case (cheap: series.csv and the last checkpoint, by the binary).
    from . import checks as hard_checks

    try:
        body.append(hard_checks.checks_html(hard_checks.run_checks(wbin, camp.dir)))
    except Exception as e:  # no binary, or an old one: the report goes on without the table
        notes.append(f"checks not run: {type(e).__name__}: {e}")
    if camp.skipped:
        body.append('<p class="note">Cases not in this report: '
                    + "; ".join(f"<code>{html.escape(n)}</code>: {html.escape(w)}" for n, w in camp.skipped) + "</p>")
    body.append("<h2>Cases and numerics</h2><table><tr><th class=l>case</th><th>slope °</th><th class=l>gate</th>"
                "<th>L m</th><th>H m</th><th>q m²</th><th>l0 m</th><th>ρ kg/m³</th><th>μ Pa·s</th>"
                "<th>ν m²/s</th><th>t_end s</th><th>fluid particles</th><th>snapshots</th><th class=l>notes</th></tr>")
    for c in cases:
        body.append(
            f"<tr><td class=l>{html.escape(c.name)}</td><td>{c.slope_deg:g}</td><td class=l>{c.gate}</td>"
            f"<td>{c.reservoir_length:g}</td><td>{c.fill_depth:g}</td><td>{c.q:.4f}</td><td>{c.spacing:g}</td>"
            f"<td>{c.rho:g}</td><td>{c.mu:g}</td><td>{c.nu:.5f}</td><td>{float(c.series['t'][-1]):g}</td>"
            f"<td>{num(c.fluid_particles, '{:.0f}')}</td><td>{len(c.snapshots)}</td>"
            f"<td class=l>{html.escape('; '.join(c.notes))}</td></tr>"
        )
    body.append("</table>")
    numerics = cases[0].resolved.get("numerics", {})
    body.append("<p>Numerics of the first case (resolved): "
                + ", ".join(f"{html.escape(str(k))} = {html.escape(str(v))}" for k, v in numerics.items()) + ".</p>")


def _setup_part(pg: _Page):
    """The particles (or geometry) at t = 0 of every case."""
    body, figs, notes, cases, out, fig_ok = pg.body, pg.figs, pg.notes, pg.cases, pg.out, pg.fig_ok
    body.append("<h2>Initial set-up</h2><p>Particles at t = 0 (thesis Fig. 4-7 and Appendix A), drawn in the world frame.</p><div class=row>")
    for c in cases:
        r = fig_ok(figures.setup_figure, c, out, what=f"set-up of {c.name}")
        if r:
            p, note = r
            figs.append(p)
            body.append(img(p, f"Initial set-up, {c.name} ({c.label})"))
            if note:
                notes.append(f"{c.name}: {note}")
    body.append("</div>")


def _gates(cases) -> str:
    """The gate methods of the cases, for "gate method...": `s instant and lift` or ` lift`."""
    g = sorted({c.gate for c in cases})
    return f" {g[0]}" if len(g) == 1 else "s " + ", ".join(g[:-1]) + " and " + g[-1]


def _profiles_part(pg: _Page, by_slope):
    """Depth profiles h(x) per slope."""
    body, figs, out, fig_ok = pg.body, pg.figs, pg.out, pg.fig_ok
    body.append(
        "<h2>Depth profiles h(x)</h2><p>Bed-normal depth at the profile times nearest 0.5 s and 20 s, gate "
        f"method{_gates(pg.cases)} (thesis Figs. 4-8 to 4-11). The depth counts the fluid that rests on the bed: a fluid particle "
        f"counts when a chain of fluid particles, each at most {profiles.GAP:g} l0 from the next, joins it to the "
        "bed; the depth is the solver's smoothed depth (cubic B-spline over ±2 l0) of those particles, from the "
        "VTK snapshot at the profile time. Fluid not joined to the bed, such as syrup hanging on the raised gate, is "
        "left out; each caption says how much, where, and how much of it is on the gate. Without a snapshot at a profile time the curve is the "
        "solver's profile (profiles/h_t*.csv), which counts every fluid particle of a column.</p>")
    for s, cs in by_slope.items():
        r = fig_ok(figures.profile_figure, s, cs, out, what=f"profiles at {s:g}°")
        if r:
            p, note, lines = r
            if p:
                figs.append(p)
                cap = f"Depth profiles, slope {s:g}°, of the fluid resting on the bed."
                cap += (" Left out: " + "; ".join(lines) + ".") if lines else " No fluid was left out."
                body.append(img(p, f"Depth profiles, slope {s:g}°", "80%", caption=cap))
            if note:
                body.append(f'<p class="note">{html.escape(note)}</p>')


def measured_fronts_note(cases, campaign_dir) -> str:
    """One paragraph on the cases without measured fronts, each reason said once (with the cases it
    applies to); '' when every case has them."""
    why = {}
    for c in cases:
        path, reason = find_measured_fronts(c, campaign_dir)
        if path is None:
            why.setdefault(reason, []).append(c.name)
    if not why:
        return ""
    n = sum(len(v) for v in why.values())
    parts = []
    for reason, names in why.items():
        who = "all of them" if len(names) == n else ", ".join(html.escape(x) for x in names)
        parts.append(f"{who}: {html.escape(reason)}")
    return ('<p class="note"><b>No measured fronts</b> for ' + f"{n} of {len(cases)} case(s), and none is invented ("
            + "; ".join(parts) + ").</p>")


def _fronts_part(pg: _Page, by_slope):
    """Fronts x_f(t) per slope with the analytical laws and any measured fronts."""
    body, figs, camp, cases, out, wbin, fig_ok = pg.body, pg.figs, pg.camp, pg.cases, pg.out, pg.wbin, pg.fig_ok
    body.append(f"<h2>Front position x<sub>f</sub>(t)</h2><p>Log–log, gate method{_gates(cases)} beside Huppert's "
                "and Debiane's solutions (thesis Figs. 4-12, 4-14 to 4-17). The analytical curves come from the crate's one "
                "implementation through <code>wcmps analytic front</code>.</p>")
    for s, cs in by_slope.items():
        r = fig_ok(figures.front_figure, s, cs, out, wbin, camp.dir, what=f"fronts at {s:g}°")
        if r:
            p, _, caption = r
            figs.append(p)
            body.append(img(p, f"Front position, slope {s:g}°", "75%", caption=caption))
    have_measured = [c for c in cases if find_measured_fronts(c, camp.dir)[0] is not None]
    if have_measured:
        body.append(f"<p>Measured fronts overlaid for: {', '.join(html.escape(c.name) for c in have_measured)}.</p><ul>")
        for c in have_measured:
            mp = find_measured_fronts(c, camp.dir)[0]
            try:
                mt, mx = read_measured_fronts(mp)
                err, n = analysis.measured_error(c.series["t"], c.series["front_x"], mt, mx)
                body.append(f"<li>{html.escape(c.name)} against <code>{html.escape(str(mp))}</code>: rms relative error "
                            f"{num(err, '{:.1%}')} over {n} measured point(s) within the run.</li>")
            except Exception as e:
                body.append(f"<li>{html.escape(c.name)}: cannot read {html.escape(str(mp))}: {html.escape(str(e))}</li>")
        body.append("</ul>")
    missing = measured_fronts_note(cases, camp.dir)
    if missing:
        body.append(missing)
    if len(cases) > 1:
        p = fig_ok(figures.fronts_all_figure, cases, out, what="fronts of all slopes")
        if p:
            figs.append(p)
            body.append("<h3>Effect of slope</h3>" + img(p, "Fronts of all slopes (thesis Fig. 4-19)", "90%"))


def _renders_part(pg: _Page, render: bool, max_frames: int) -> list:
    """The flow rendered at t = 0.5 s and the animations; returns the GIF paths."""
    body, figs, notes, cases, out, fig_ok = pg.body, pg.figs, pg.notes, pg.cases, pg.out, pg.fig_ok
    body.append("<h2>The flow at t = 0.5 s</h2><p>Rendered off-screen from the VTK snapshots with pyvista: fluid particles "
                "coloured by pressure and by speed, walls dark grey, ghosts light grey, the gate red, bed and end walls as lines "
                "(thesis Figs. 4-13, 4-18, B.1 to B.5).</p>")
    gifs = []
    if not render:
        body.append('<p class="note">Renders and animations were not made (--no-render).</p>')
    elif not any(c.snapshots for c in cases):
        msg = ("No VTK snapshots in the case folders (snapshots.pvd and snapshots/step_*.vtu): the flow renders and "
               "the animations are skipped. Set output.snapshot_every in the campaign to get them.")
        body.append(f'<p class="note">{msg}</p>')
        notes.append(msg)
    else:
        from . import render as rnd

        for c in cases:
            if not c.snapshots:
                body.append(f'<p class="note">{html.escape(c.name)}: no snapshots; no render.</p>')
                continue
            snap = rnd.nearest_snapshot(c, 0.5)
            ps = fig_ok(rnd.render_flow, c, out, 0.5, what=f"render of {c.name}")
            if ps:
                figs += ps
                body.append(f"<h3>{html.escape(c.name)} ({c.label}), snapshot at t = {snap.t:g} s</h3><div class=row>"
                            + "".join(img(p, f"{c.name}: {p.stem.rsplit('_', 1)[-1]} at t = {snap.t:g} s") for p in ps)
                            + "</div>")
        body.append("<h2>Animations</h2><div class=row>")
        for c in cases:
            if not c.snapshots:
                continue
            g = fig_ok(rnd.animate, c, out, max_frames, what=f"animation of {c.name}")
            if g:
                figs.append(g)
                gifs.append(g)
                body.append(img(g, f"{c.name} ({c.label}): {len(c.snapshots)} snapshots, coloured by speed"))
        body.append("</div>")
    return gifs


def _table_part(pg: _Page) -> list:
    """The table of fronts, errors, exponents and cost per case; returns its rows."""
    body, notes, cases, wbin = pg.body, pg.notes, pg.cases, pg.wbin
    body.append("<h2>Fronts, errors, exponents and cost</h2>")
    rows = []
    for c in cases:
        try:
            rows.append(analysis.case_table_row(c, wbin))
        except Exception as e:
            notes.append(f"table row of {c.name} failed: {e}")
    body.append("<table><tr><th class=l>case</th><th>slope °</th><th class=l>gate</th><th>l0 m</th>"
                "<th>x<sub>f</sub>(1 s) m</th><th>x<sub>f</sub>(5 s) m</th><th>x<sub>f</sub>(20 s) m</th>"
                "<th class=l>late-time law</th><th>virtual origin t<sub>0</sub> s</th><th>rms error vs law</th>"
                "<th>exponent early</th><th>exponent late</th><th>steps</th><th>mean Δt s</th><th>viscous CG it./step</th>"
                "<th>PPE it./step</th><th>wall time s</th><th>particle-steps/s</th></tr>")
    for r in rows:
        body.append(
            f"<tr><td class=l>{html.escape(r['case'])}</td><td>{r['slope']:g}</td><td class=l>{r['gate']}</td><td>{r['l0']:g}</td>"
            f"<td>{num(r['x1'])}</td><td>{num(r['x5'])}</td><td>{num(r['x20'])}</td>"
            f"<td class=l>{plain(analysis.LAW_LABELS[r['law']])}</td>"
            f"<td>{num(r['t0'], '{:.3g}')}</td><td>{num(r['err'], '{:.1%}')}</td>"
            f"<td title='{r['win_early'][0]:.3g}-{r['win_early'][1]:.3g} s'>{num(r['p_early'], '{:.3f}')}</td>"
            f"<td title='{r['win_late'][0]:.3g}-{r['win_late'][1]:.3g} s'>{num(r['p_late'], '{:.3f}')}</td>"
            f"<td>{num(r['steps'], '{:.0f}')}</td><td>{num(r['mean_dt'], '{:.3g}')}</td>"
            f"<td>{num(r['cg'], '{:.1f}')}</td><td>{num(r['ppe'], '{:.1f}')}</td>"
            f"<td>{num(r['wall_s'], '{:.1f}')}</td><td>{num(r['psps'], '{:.3g}')}</td></tr>"
        )
    body.append("</table>")
    if rows:
        we, wl = rows[0]["win_early"], rows[0]["win_late"]
        body.append(
            f"<p>Fronts beyond a run's end are shown as —. The error is the rms relative difference over the last half of "
            f"each run between x<sub>f</sub> and the late-time law C (t − t<sub>0</sub>)<sup>p</sup> (C from the law, "
            f"p = 1/5 on the horizontal bed, 1/3 on slopes) after fitting the virtual origin t<sub>0</sub>. Exponents are "
            f"log–log slopes of x<sub>f</sub>(t) over {we[0]:.3g}–{we[1]:.3g} s (early) and {wl[0]:.3g}–{wl[1]:.3g} s (late) "
            f"for the first case's duration. Steps, mean Δt (t_end / steps), conjugate-gradient iterations per step of the "
            f"implicit viscosity and of the pressure Poisson equation (semi-implicit pressure), wall time and "
            f"particle-steps/s (fluid particles × steps / wall time) come from campaign.json, else from series.csv.</p>"
        )
    return rows


def _regimes_part(pg: _Page, rows):
    """The spreading regimes each run shows against the theory."""
    body = pg.body
    body.append("<h2>Regimes observed</h2>")
    body.append("<p>Theory (physics.md §3): a viscous current of fixed volume spreads as t<sup>1/5</sup> on a horizontal bed "
                "(Huppert 1982a) and, on a slope, first as t<sup>1/5</sup> and later as t<sup>1/3</sup> once gravity along "
                "the bed dominates (Huppert 1982b). In these runs:</p><ul>")
    for r in rows:
        expect = "1/3 late" if r["slope"] > 0 else "1/5"
        body.append(f"<li>{html.escape(r['case'])} ({r['slope']:g}°, {r['gate']}): early exponent "
                    f"{num(r['p_early'], '{:.3f}')} ({analysis.regime(r['p_early'])}), late exponent "
                    f"{num(r['p_late'], '{:.3f}')} ({analysis.regime(r['p_late'])}); expected {expect}.</li>")
    body.append("</ul>")
    short = [r for r in rows if r["t_end"] < 10]
    if short:
        body.append('<p class="note">Some runs end before 10 s; their fronts are still in the transient after the gate opens '
                    "and their exponents do not measure the self-similar regimes.</p>")


def _optional_parts(pg: _Page, water):
    """The sections that apply to some campaigns only (convergence, c0 and side-wall friction)."""
    body, figs, notes, camp, cases, out, wbin, log = pg.body, pg.figs, pg.notes, pg.camp, pg.cases, pg.out, pg.wbin, pg.log
    water_dir = water if water is not None else (camp.dir if convergence.has_water(cases) else None)
    from . import c0_friction

    # Optional sections: (applies, what, builder of (html, figures, notes)); a failing one is noted.
    for applies, what, build in (
        (convergence.has_study(cases) or water_dir is not None, "convergence",
         lambda: convergence.section(cases, out, wbin, water_dir=water_dir, log=log)),
        (c0_friction.applies(cases), "sound-speed / side-wall friction",
         lambda: c0_friction.section(cases, out, log=log)),
    ):
        if not applies:
            continue
        try:
            sh, sfigs, snotes = build()
            body.append(sh)
            figs += sfigs
            notes += snotes
        except Exception as e:
            notes.append(f"{what} section failed: {type(e).__name__}: {e}")
            log(traceback.format_exc(limit=3))


def build(campaign_dir, out_dir, wcmps=None, render=True, max_frames=60, log=print, water=None) -> dict:
    """Write out_dir/index.html and the figures; returns {'index': path, 'figures': [...], 'notes': [...], 'seconds': s}."""
    t_start = time.time()
    camp: Campaign = read_campaign(campaign_dir)
    wbin = analysis.find_wcmps(wcmps)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for old in list(out.glob("*.png")) + list(out.glob("*.gif")):
        old.unlink()
    cases = camp.cases
    if convergence.only_water(cases):  # a water dam-break campaign: its convergence page only
        return convergence.water_report(camp, out, wbin, CSS, t_start, log)
    pg = _Page(camp, cases, out, wbin, log)
    # A mixed campaign (the hard suite): the dam-break figures take the dam-break cases only; every
    # case is in the table of checks.
    others = [c for c in cases if convergence.scene_kind(c) not in (None, "dam_break")]
    if others and len(others) < len(cases):
        pg.cases = cases = [c for c in cases if c not in others]
        pg.notes.append("not in the dam-break figures (another scene; see the checks): "
                        + ", ".join(c.name for c in others))
    by_slope = figures.group_by_slope(cases)
    _cases_part(pg, by_slope)
    _setup_part(pg)
    _profiles_part(pg, by_slope)
    _fronts_part(pg, by_slope)
    gifs = _renders_part(pg, render, max_frames)
    rows = _table_part(pg)
    _regimes_part(pg, rows)
    _optional_parts(pg, water)
    body, notes = pg.body, pg.notes
    if notes:
        body.append(notes_html(notes))
    secs = time.time() - t_start
    body.append(f"<p style='color:#777;font-size:.85em'>Built by wcmps_post in {secs:.1f} s from {len(cases)} case(s); "
                f"analytical fronts from <code>{html.escape(str(wbin))}</code>.</p>")
    index = write_page(out, str(camp.name), CSS, body)
    return {"index": index, "figures": pg.figs, "notes": notes, "seconds": secs, "rows": rows, "gifs": gifs}

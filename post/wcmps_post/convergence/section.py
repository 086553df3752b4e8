"""The report's convergence section: per group the figures, the Richardson table and the error
rows; speed against error per slope; implicit against explicit; the water comparison."""

from __future__ import annotations

import html
from collections import defaultdict
from pathlib import Path

from .. import analysis
from ..common import img, num, pct, plain, slug
from ..profiles import COUNTED
from .data import groups, study
from .group_figures import error_figure, fronts_figure, profiles_figure, scheme_words, title
from .richardson import FS, describe
from .schemes import scheme_section
from .speed import speed_error_figure
from .water import water_section

_INTRO = (
    "<p>For each slope and gate method run at several spacings l0: the front x<sub>f</sub>(t) and depth profiles "
    "against l0; the observed order p of the front at fixed times from the three finest spacings by Richardson "
    "extrapolation (Celik et al. 2008, after Roache), with the grid-convergence index GCI<sub>fine</sub> "
    f"(safety factor {FS}); the relative error at a reference time against the extrapolated answer and against the "
    "late-time law (from <code>wcmps analytic front</code>); and the cost of each answer (wall time and "
    "particle-steps to reach the reference time, from series.csv) against its error, with the Pareto front "
    "(no cheaper point is more accurate). The front is the nose of the smoothed depth (series.csv "
    "<code>front_x</code>, continuous and within 0.2 l0 of the exact nose on sampled Huppert profiles), so a "
    "sequence is no longer broken by whole-particle jumps; a sequence that still is not monotone is said so, and "
    "no order is claimed from it. " + COUNTED + "</p>")


def _richardson_table(cs, st) -> list:
    """The observed order at each fixed time from the three finest spacings, or a note without it."""
    if not st["rich"]:
        return ['<p class="note">Fewer than three spacings reach a common fixed time: no Richardson extrapolation.</p>']
    fin = cs[-3:]
    h = ["<table><tr><th>t s</th>" + "".join(f"<th>x<sub>f</sub> l0={c.spacing:g}</th>" for c in fin)
         + "<th>R = e21/e32</th><th>observed p</th><th>x<sub>f</sub> extrapolated</th><th>GCI fine</th>"
         "<th>asymptotic (≈1)</th><th class=l>reading</th></tr>"]
    for t, rr in st["rich"].items():
        fs = rr["f"]  # fine to coarse
        h.append(f"<tr><td>{t:g}</td>" + "".join(f"<td>{v:.4f}</td>" for v in fs[::-1])
                 + f"<td>{num(rr['R'], '{:.3f}')}</td><td>{num(rr['p'], '{:.2f}')}</td><td>{num(rr['f_ext'], '{:.4f}')}</td>"
                 f"<td>{pct(rr['gci'])}</td><td>{num(rr['asymptotic'], '{:.3f}')}</td>"
                 f"<td class=l>{html.escape(describe(rr))}</td></tr>")
    h.append("</table>")
    return h


def _error_table(cs, st) -> list:
    """The errors at the reference time against the reference front and the late-time law, and the cost."""
    h = []
    if st["ref_kind"] == "finest":
        h.append(f'<p class="note">No fixed time gives monotone convergence; errors are against the finest run '
                 f'(l0 = {cs[-1].spacing:g} m) at t = {st["t_ref"]:g} s, which understates the finest run\'s own error.</p>')
    h.append(f"<p>Errors at t<sub>ref</sub> = {st['t_ref']:g} s against the {st['ref_kind']} front "
             f"x<sub>f</sub> = {num(st['x_ref'], '{:.4f}')} m and against {html.escape(plain(analysis.LAW_LABELS.get(st['law'], st['law'])))} "
             f"= {num(st['law_x'].get(st['t_ref'], float('nan')), '{:.4f}')} m; the late-law error is also given as the rms "
             "over each run's last half after fitting the virtual origin (the report's definition; each run's own window).</p>")
    h.append(f"<table><tr><th>l0 m</th><th>fluid</th><th>t_end s</th><th>x<sub>f</sub>(t<sub>ref</sub>) m</th>"
             f"<th>error vs {st['ref_kind']}</th><th>error vs law at t<sub>ref</sub></th><th>rms vs law, last half</th>"
             "<th>wall s to t<sub>ref</sub></th><th>particle-steps to t<sub>ref</sub></th><th>wall s, whole run</th>"
             "<th>particle-steps/s</th></tr>")
    for r in st["rows"]:
        h.append(f"<tr><td>{r['l0']:g}</td><td>{num(r['fluid'], '{:.0f}')}</td><td>{r['t_end']:g}</td><td>{num(r['xf'], '{:.4f}')}</td>"
                 f"<td>{pct(r['err_ref'])}</td><td>{pct(r['err_law'])}</td><td>{pct(r['err_law_late'])}</td>"
                 f"<td>{num(r['wall'], '{:.1f}')}</td><td>{num(r['ps'], '{:.3g}')}</td><td>{num(r['wall_total'], '{:.1f}')}</td>"
                 f"<td>{num(r['psps'], '{:.3g}')}</td></tr>")
    h.append("</table>")
    return h


def _group(key, cs, out: Path, wcmps, figs: list, notes: list, log) -> tuple:
    """(html parts, speed-error points) of one group; figures are appended to figs, failures to notes."""
    slope, gate, scheme = key
    try:
        st = study(cs, wcmps)
    except Exception as e:
        notes.append(f"convergence study of {title(key)}: {type(e).__name__}: {e}")
        return [], []
    h = [f"<h3>Slope {slope:g}°, {html.escape(gate)} gate, {html.escape(scheme_words(scheme))}: l0 = "
         + ", ".join(f"{c.spacing:g}" for c in cs) + " m</h3>"]
    for fn, args, what in ((fronts_figure, (key, cs, st, out, wcmps), "fronts against l0"),
                           (profiles_figure, (key, cs, out), "profiles against l0"),
                           (error_figure, (key, st, out), "error against l0")):
        try:
            p = fn(*args)
        except Exception as e:
            notes.append(f"{what} at {title(key)} failed: {type(e).__name__}: {e}")
            log(f"warning: {what} failed: {e}")
            continue
        if p:
            figs.append(p)
            h.append(img(p, f"{title(key)}: {what}"))
    h += _richardson_table(cs, st)
    h += _error_table(cs, st)
    points = [{"cost_wall": r["wall"], "cost_ps": r["ps"], "err": r["err_ref"], "l0": r["l0"],
               "gate": f"{gate}, {scheme}"} for r in st["rows"]]
    return h, points


def section(cases, out: Path, wcmps, water_dir=None, log=print) -> tuple:
    """(html, figures, notes) of the convergence section; figures that fail are noted, the rest goes on."""
    out = Path(out)
    figs, notes, h = [], [], []
    gs = groups(cases)
    h.append("<h2>Convergence in the particle spacing, and speed against error</h2>")
    if gs:
        h.append(_INTRO)
    points_by_slope = defaultdict(list)
    for key, cs in gs.items():
        gh, points = _group(key, cs, out, wcmps, figs, notes, log)
        h += gh
        if points:
            points_by_slope[key[0]] += points
    for slope, pts in sorted(points_by_slope.items()):
        try:
            p = speed_error_figure(pts, out, f"speed_error_slope{slug(slope)}.png",
                                   f"Slope {slope:g}°: cost of the front at t_ref against its error (each gate method and scheme vs its own reference)",
                                   "relative front error vs extrapolated")
        except Exception as e:
            notes.append(f"speed-error figure at {slope:g}° failed: {type(e).__name__}: {e}")
            continue
        figs.append(p)
        h.append(f"<h3>Speed against error, slope {slope:g}°</h3>" + img(
            p, f"Slope {slope:g}°: wall time and particle-steps against the front error, one point per spacing, gate "
               "method and scheme (explicit or implicit viscosity, semi-implicit pressure; marker: gate and scheme; label: l0); the Pareto front in red"))
    try:
        sh, sf = scheme_section(cases, out)
        h.append(sh)
        figs += sf
    except Exception as e:
        notes.append(f"schemes against explicit viscosity: {type(e).__name__}: {e}")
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

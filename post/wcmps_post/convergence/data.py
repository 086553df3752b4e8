"""The study of one group of spacings: grouping the cases, sampling the front and the cost at fixed
times, and the reference answer and error rows (:func:`study`)."""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

from .. import analysis
from ..io import InputError
from .richardson import richardson

#: Fixed times (s) at which the front is compared across spacings (those every finest run reaches).
COMPARE_TIMES = (0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0)


def scene_kind(c) -> str:
    """The case's scene kind (`dam_break`, `water_column`, ...)."""
    return str(c.resolved.get("scene", {}).get("kind", "dam_break"))


def dam_breaks(cases) -> list:
    """The dam-break cases, in their order."""
    return [c for c in cases if scene_kind(c) == "dam_break"]


def groups(cases) -> dict:
    """{(slope, gate, scheme (explicit, implicit, semi-implicit)): [cases by decreasing l0]} for dam-break groups with two or
    more spacings."""
    g = defaultdict(list)
    for c in dam_breaks(cases):
        g[(c.slope_deg, c.gate, c.scheme)].append(c)
    out = {}
    for k, cs in sorted(g.items()):
        cs = sorted(cs, key=lambda c: -c.spacing)
        if len({c.spacing for c in cs}) >= 2:
            out[k] = cs
    return out


def has_study(cases) -> bool:
    """True when some slope and gate method is run at two or more spacings."""
    return bool(groups(cases))


def front_at(c, t: float) -> float:
    """The front x_f (m) at time t (s), interpolated in series.csv (NaN beyond the run)."""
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


def has_water(cases) -> bool:
    """True when the campaign itself holds water-column cases at two or more spacings."""
    return len({c.spacing for c in cases if scene_kind(c) == "water_column"}) >= 2


def only_water(cases) -> bool:
    """True for a campaign of water-column cases only."""
    return bool(cases) and all(scene_kind(c) == "water_column" for c in cases)


"""Fronts: the analytical laws (from the Rust crate, through `wcmps analytic front`), front extraction
from particles, virtual origins and fitted exponents."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from .io import KIND_FLUID, Case, InputError

#: Late-time law per bed: horizontal t^(1/5) (Huppert 1982a), inclined t^(1/3) (Huppert 1982b).
LAW_LABELS = {
    "huppert": "Huppert (1982a), $t^{1/5}$",
    "huppert_inclined": "Huppert (1982b), $t^{1/3}$",
    "debiane": "Debiane (2000)",
    "debiane_inclined": "Debiane (2000) / Hunt (1994)",
}


def find_wcmps(explicit: str | None = None) -> Path:
    """The wcmps binary: --wcmps, $WCMPS_BIN, target/release/wcmps above here or in the cwd, PATH."""
    cands = []
    if explicit:
        cands.append(Path(explicit))
    if os.environ.get("WCMPS_BIN"):
        cands.append(Path(os.environ["WCMPS_BIN"]))
    here = Path(__file__).resolve()
    for up in [Path.cwd(), *here.parents]:
        cands.append(up / "target" / "release" / "wcmps")
    for c in cands:
        if c.is_file() and os.access(c, os.X_OK):
            return c
    w = shutil.which("wcmps")
    if w:
        return Path(w)
    raise InputError(
        "the wcmps binary was not found (build it with `cargo build --release`, or pass --wcmps PATH / set WCMPS_BIN)"
    )


def laws_for(case: Case) -> list:
    if case.slope_deg > 0:
        # Debiane's horizontal law does not apply on a slope; Huppert's horizontal t^(1/5) stays as the
        # early-time reference with the same q.
        return ["huppert", "huppert_inclined", "debiane_inclined"]
    return ["huppert", "debiane"]


def late_law(case: Case) -> str:
    return "huppert_inclined" if case.slope_deg > 0 else "huppert"


def analytic_fronts(case: Case, t, wcmps: Path, laws=None) -> dict:
    """{law: x_f(t)} from `wcmps analytic front` with the case's parameters."""
    laws = laws or laws_for(case)
    t = np.asarray(t, dtype=float)
    cmd = [
        str(wcmps), "analytic", "front",
        "--law", ",".join(l.replace("_", "-") for l in laws),
        "--q", repr(case.q),
        "--nu", repr(case.nu),
        "--slope-deg", repr(case.slope_deg),
        "--H", repr(case.fill_depth),
        "--L", repr(case.reservoir_length),
        "--mu", repr(case.mu),
        "--rho", repr(case.rho),
        "--t", ",".join(repr(float(v)) for v in t),
    ]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    except OSError as e:
        raise InputError(f"cannot run {wcmps}: {e}") from None
    if r.returncode != 0:
        raise InputError(f"`wcmps analytic front` failed for case {case.name}: {r.stderr.strip()}")
    lines = r.stdout.strip().splitlines()
    head = lines[0].split(",")
    vals = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]], dtype=float)
    return {h: vals[:, j] for j, h in enumerate(head) if h != "t"}


#: (ln 4 − 1)/2: the head correction of the inclined front is (ĥ_Fk/L̂) HEAD (physics.md §3.4).
HEAD = (math.log(4.0) - 1.0) / 2.0
#: Why the inclined front starts where the kinematic shock's height reaches the initial depth.
SHOCK_AT_DEPTH = "ĥ_Fk = 1"


def debiane_inclined_scales(case: Case):
    """(L̂, seconds per unit t̂) of physics.md §3.4 for the case: L̂ = L tan α / H and
    t = t̂ · 12 μ L² / (ρ g H³ cos α)."""
    a = math.radians(case.slope_deg)
    H, L = case.fill_depth, case.reservoir_length
    return L * math.tan(a) / H, 12.0 * case.mu * L * L / (case.rho * 9.81 * H**3 * math.cos(a))


def debiane_inclined_shock_height(case: Case, t):
    """ĥ_Fk(t̂) = [(2 − L̂)/(16 L̂ t̂)]^(1/3), the kinematic shock's height over H, at t (s)."""
    lh, ts = debiane_inclined_scales(case)
    return np.cbrt((2.0 - lh) / (16.0 * lh * (np.asarray(t, dtype=float) / ts)))


def debiane_inclined_start(case: Case):
    """(t, why): the time (s) from which the Debiane (2000) / Hunt (1994) front applies, and which
    condition sets it (physics.md §3.4, "Where it applies"). Its head correction holds once the
    kinematic shock is no higher than the initial depth, ĥ_Fk ≤ 1, i.e. t̂ ≥ (2 − L̂)/(16 L̂), and
    the front advances: x̂_f = A t̂^(1/3) + B t̂^(−1/3), A = [(27/4) L̂ (2 − L̂)²]^(1/3),
    B = [(2 − L̂)/(16 L̂)]^(1/3) HEAD/L̂, falls until t̂ = (B/A)^(3/2). NaN (with why) where the
    law does not apply at all (horizontal bed, or L̂ > 1: the reservoir's bottom is not wet)."""
    if case.slope_deg <= 0:
        return float("nan"), "horizontal bed"
    lh, ts = debiane_inclined_scales(case)
    if not 0.0 < lh <= 1.0:
        return float("nan"), f"L tan α / H = {lh:.3g} > 1: the back wall is dry"
    t_shock = (2.0 - lh) / (16.0 * lh)
    a = (27.0 / 4.0 * lh * (2.0 - lh) ** 2) ** (1.0 / 3.0)
    b = t_shock ** (1.0 / 3.0) * HEAD / lh
    t_min = (b / a) ** 1.5
    if t_shock >= t_min:
        return t_shock * ts, SHOCK_AT_DEPTH
    return t_min * ts, "the formula's front has its minimum (ĥ_Fk < 1 already)"


def applicable_fronts(case: Case, t, wcmps: Path) -> tuple:
    """The analytical fronts of the case's laws (laws_for) at the times t (s) where each applies:
    ({law: (t, x_f)}, {law: (t_start, x_f(t_start), why)}). The inclined Debiane / Hunt front
    starts at debiane_inclined_start (that time is added to t); the others at every t."""
    laws = laws_for(case)
    t = np.asarray(t, dtype=float)
    starts = {}
    if "debiane_inclined" in laws:
        ts, why = debiane_inclined_start(case)
        starts["debiane_inclined"] = (ts, why)
        if math.isfinite(ts):
            t = np.union1d(t, [ts])
    vals = analytic_fronts(case, t, wcmps, laws)
    curves, info = {}, {}
    for law in laws:
        x = vals[law]
        keep = np.isfinite(x) & (x > 0)
        if law in starts:
            ts, why = starts[law]
            keep &= t >= ts if math.isfinite(ts) else np.zeros_like(keep)
            xs = float(x[np.argmin(abs(t - ts))]) if math.isfinite(ts) else float("nan")
            info[law] = (ts, xs, why)
        curves[law] = (t[keep], x[keep])
    return curves, info


def front_from_particles(x, y, kind, l0: float, gap: float) -> float:
    """The solver's particle front (series column front_x_particle, src/analysis/diagnostics.rs
    front_x): the furthest fluid particle within
    3 l0 of the bed joined to the body by near-bed particles no more than `gap` apart, plus l0/2."""
    x = np.asarray(x, float)
    sel = (np.asarray(kind) == KIND_FLUID) & (np.asarray(y, float) < 3.0 * l0)
    xs = np.sort(x[sel])
    if len(xs) == 0:
        return float("nan")
    jumps = np.nonzero(np.diff(xs) > gap)[0]
    front = xs[jumps[0]] if len(jumps) else xs[-1]
    return float(front + 0.5 * l0)


def interp_at(t, y, tq: float) -> float:
    t = np.asarray(t)
    if len(t) == 0 or tq < t[0] - 1e-9 or tq > t[-1] + 1e-9:
        return float("nan")
    return float(np.interp(tq, t, y))


def fit_exponent(t, x, t0: float, t1: float) -> float:
    """Slope of ln x_f against ln t over [t0, t1] (NaN with fewer than 3 points)."""
    t = np.asarray(t)
    x = np.asarray(x)
    m = (t >= t0) & (t <= t1) & (t > 0) & np.isfinite(x) & (x > 0)
    if m.sum() < 3:
        return float("nan")
    return float(np.polyfit(np.log(t[m]), np.log(x[m]), 1)[0])


def exponent_windows(t_end: float):
    """Early and late fit windows: the first and last parts of the log-time range up to t_end
    (20 s: 0.1 to 1 s and 5 to 20 s)."""
    if t_end >= 10:
        return (0.1, 1.0), (t_end / 4, t_end)
    lo = max(t_end / 200, 1e-3)
    mid = math.sqrt(lo * t_end)
    return (lo, mid), (mid, t_end)


def virtual_origin_error(t, x, case: Case, wcmps: Path):
    """Fit the late-time law C (t − t0)^p to the last half (in time) of the front, with C from the
    analytical law and t0 the virtual origin; returns (t0, rms relative error, law)."""
    law = late_law(case)
    t = np.asarray(t)
    x = np.asarray(x)
    m = (t >= 0.5 * t[-1]) & (t > 0) & np.isfinite(x)
    if m.sum() < 2:
        return float("nan"), float("nan"), law
    p = 1 / 3 if law == "huppert_inclined" else 1 / 5
    # C from the law at t = 1 s (x = C t^p).
    c = float(analytic_fronts(case, [1.0], wcmps, [law])[law][0])
    if not (c > 0 and math.isfinite(c)):
        return float("nan"), float("nan"), law
    t_of_x = (x[m] / c) ** (1 / p)  # the law's time for the measured front
    t0 = float(np.median(t[m] - t_of_x))
    model = c * np.clip(t[m] - t0, 0, None) ** p
    err = float(np.sqrt(np.mean(((x[m] - model) / model) ** 2)))
    return t0, err, law


def case_table_row(case: Case, wcmps: Path) -> dict:
    s = case.series
    t, xf = s["t"], s["front_x"]
    (e0, e1), (l0_, l1) = exponent_windows(float(t[-1]))
    t0, err, law = virtual_origin_error(t, xf, case, wcmps)
    return {
        "case": case.name,
        "slope": case.slope_deg,
        "gate": case.gate,
        "l0": case.spacing,
        "x1": interp_at(t, xf, 1.0),
        "x5": interp_at(t, xf, 5.0),
        "x20": interp_at(t, xf, 20.0),
        "law": law,
        "t0": t0,
        "err": err,
        "p_early": fit_exponent(t, xf, e0, e1),
        "p_late": fit_exponent(t, xf, l0_, l1),
        "win_early": (e0, e1),
        "win_late": (l0_, l1),
        "wall_s": case.wall_s,
        "psps": case.particle_steps_per_s,
        "steps": case.steps,
        "mean_dt": float(case.series["t"][-1]) / case.steps if case.steps else float("nan"),
        "cg": case.cg_per_step,
        "ppe": case.ppe_per_step,
        "fluid": case.fluid_particles,
        "steps": case.steps,
        "t_end": float(t[-1]),
    }


def measured_error(t, x, mt, mx):
    """rms relative difference of the simulated front from measured (t, x_f) within the run's span;
    (error, points compared)."""
    mt, mx = np.asarray(mt, float), np.asarray(mx, float)
    m = (mt >= t[0]) & (mt <= t[-1]) & np.isfinite(mx) & (mx > 0)
    if not m.any():
        return float("nan"), 0
    sim = np.interp(mt[m], t, x)
    return float(np.sqrt(np.mean(((sim - mx[m]) / mx[m]) ** 2))), int(m.sum())


def regime(p: float) -> str:
    """Name the regime an exponent is nearest: t^(1/5), t^(1/3), or the transient after release."""
    if not math.isfinite(p):
        return "not measured (too few points)"
    if p < 0.12:
        return "transient (front barely moving yet)"
    return "close to t^(1/5)" if abs(p - 0.2) <= abs(p - 1 / 3) else "close to t^(1/3)"

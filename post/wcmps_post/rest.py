"""The rest state side by side (issue 32 item 5): `python -m wcmps_post rest RUNS --out REPORT`.

The still tank (cases/hydrostatic.yaml) with water and with syrup, under `numerics.boundary: thesis`
and `extrapolated` with the weakly-compressible pressure, and `thesis` with the semi-implicit pressure
(`extrapolated` has no semi-implicit form: wcmps refuses it, exit 2). Each run is made only when its
folder is missing. From the VTK snapshots: the fluid pressure against depth at chosen times, and the
drift of the surface (the top particle of each column at the start, followed by particle id); from
series.csv the kinetic energy over the column's potential energy. Everything on the page is measured
from the runs.

Measures (those of tests/start.rs, on the snapshots):
* depth of a fluid particle: H − y0, y0 its height at t = 0 (the bed at y = 0, the free surface at
  y = H); the mass above a particle, hence its hydrostatic pressure ρ g (H − y0), does not change
  as the fluid compresses. Rows are the start's lattice rows, floor(depth / l0).
* worst row error at t: max over the rows deeper than 2 l0 of |mean(p / (ρ g (H − y0))) − 1|.
* surface drift at t: max over the columns (floor(x0 / l0)) of |r(t) − r0| / l0 of the column's
  top particle at t = 0.
* KE/PE: series.csv's kinetic_energy over PE = Σ ρ l0² g y0 of the fluid at t = 0, largest after
  0.1 s.
"""

from __future__ import annotations

import html
import json
import math
import os
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .common import DPI, G, plt
from .io import KIND_FLUID, InputError, read_case, read_snapshot

#: The case every run starts from, relative to the repository root.
CASE = "cases/hydrostatic.yaml"
FLUIDS = {
    "water": [],
    "syrup": ["fluid.density=1420", "fluid.viscosity=350"],
}
#: (boundary, pressure scheme): the variants run for each fluid.
VARIANTS = [
    ("thesis", "weakly_compressible"),
    ("extrapolated", "weakly_compressible"),
    ("thesis", "semi_implicit"),
]
SCHEME_WORDS = {"weakly_compressible": "weakly compressible", "semi_implicit": "semi-implicit"}
SCHEME_SHORT = {"weakly_compressible": "wc", "semi_implicit": "si"}
#: Plot style: colour by boundary treatment, line style by pressure scheme.
COLOUR = {"thesis": "#c0392b", "extrapolated": "#1f6fb4"}
LINE = {"weakly_compressible": "-", "semi_implicit": "--"}
MARK = {("thesis", "weakly_compressible"): "o", ("extrapolated", "weakly_compressible"): "s",
        ("thesis", "semi_implicit"): "^"}
#: Rows at most this many l0 deep are left out of the row error (the issue's criterion).
SKIP_DEPTH = 2.0
#: KE/PE counts after this many seconds.
KE_SKIP = 0.1
#: Drifts below this (l0) are drawn at it on the log axis.
DRIFT_FLOOR = 1e-6

CSS = """
body{font-family:system-ui,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:1em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:.25em .6em;text-align:right}
th{background:#f0f0f0}td.l,th.l{text-align:left}figure{margin:1em 0}figcaption{font-size:.9em;color:#444}
.note{background:#fff7e0;border-left:4px solid #e0a800;padding:.5em 1em;margin:.8em 0}
code{background:#f4f4f4;padding:0 .2em}
"""


def run_name(fluid: str, boundary: str, pressure: str) -> str:
    """The run's folder name: `water-thesis-wc`, `syrup-thesis-si`, ..."""
    return f"{fluid}-{boundary}-{SCHEME_SHORT[pressure]}"


def run_sets(fluid: str, boundary: str, pressure: str, t_end: float, snapshot_every: float, interval: float,
             extra=()) -> list:
    """The --set values of one run."""
    return [*FLUIDS[fluid], f"numerics.boundary={boundary}", f"numerics.pressure={pressure}",
            f"run.t_end={t_end:g}", f"output.snapshot_every={snapshot_every:g}", f"output.interval={interval:g}",
            *extra]


def _case_file(case) -> Path:
    if case is not None:
        return Path(case)
    here = Path(__file__).resolve()
    for up in [Path.cwd(), *here.parents]:
        if (up / CASE).is_file():
            return up / CASE
    raise InputError(f"{CASE} not found (run from the repository root, or pass the case file)")


def _status_path(runs: Path, name: str) -> Path:
    return runs / f"{name}.status.json"


def run_missing(runs: Path, wbin: Path, case: Path, t_end: float, snapshot_every: float, interval: float,
                extra=(), log=print) -> dict:
    """Run every variant whose folder runs/<name> is missing; {name: status} for every variant, the
    status (rc, wall_s, stderr, cmd) from runs/<name>.status.json (written here when it runs)."""
    runs.mkdir(parents=True, exist_ok=True)
    out = {}
    for fluid in FLUIDS:
        for boundary, pressure in VARIANTS:
            name = run_name(fluid, boundary, pressure)
            d = runs / name
            sp = _status_path(runs, name)
            if d.exists():
                try:
                    out[name] = json.loads(sp.read_text()) if sp.is_file() else {"rc": None}
                except json.JSONDecodeError:
                    out[name] = {"rc": None}
                out[name]["ran_now"] = False
                continue
            cmd = [str(wbin), "run", str(case), "--out", str(d), "-q"]
            for s in run_sets(fluid, boundary, pressure, t_end, snapshot_every, interval, extra):
                cmd += ["--set", s]
            log(f"running {name}")
            t0 = time.time()
            r = subprocess.run(cmd, capture_output=True, text=True)
            st = {"rc": r.returncode, "wall_s": time.time() - t0, "stderr": r.stderr.strip()[-2000:],
                  "cmd": " ".join(cmd)}
            sp.write_text(json.dumps(st, indent=1) + "\n")
            log(f"  {name}: exit {r.returncode} in {st['wall_s']:.1f} s")
            st["ran_now"] = True
            out[name] = st
    return out


def refusal(wbin: Path, case: Path, runs: Path) -> dict:
    """What wcmps says to `extrapolated` with the semi-implicit pressure: {'rc', 'message', 'written'}."""
    d = runs / ".refused-extrapolated-si"
    r = subprocess.run([str(wbin), "run", str(case), "--out", str(d), "-q", "--set", "numerics.boundary=extrapolated",
                        "--set", "numerics.pressure=semi_implicit"], capture_output=True, text=True)
    msg = r.stderr.strip().splitlines()
    return {"rc": r.returncode, "message": msg[0] if msg else "", "written": d.exists()}


# --- measures ---------------------------------------------------------------------------------------


@dataclass
class Run:
    name: str
    fluid: str
    boundary: str
    pressure: str
    case: object = None  # io.Case
    status: dict = field(default_factory=dict)
    ids0: np.ndarray = None
    y0: dict = None  # id -> y0
    rows: dict = field(default_factory=dict)  # t -> (depth/H of rows, p/(ρgH) row means, worst row error,
    #                                             (depth/H, relative error) of the rows deeper than SKIP_DEPTH l0)
    drift_t: np.ndarray = None
    drift: np.ndarray = None  # the largest top-particle displacement (over the columns), l0, at drift_t
    ke_t: np.ndarray = None
    ke_pe: np.ndarray = None
    notes: list = field(default_factory=list)

    @property
    def label(self) -> str:
        return f"{self.boundary}, {SCHEME_WORDS[self.pressure]}"

    @property
    def t_reached(self) -> float:
        return float(self.case.series["t"][-1])

    @property
    def ke_pe_max(self) -> float:
        m = self.ke_t > KE_SKIP + 1e-9
        return float(np.max(self.ke_pe[m])) if m.any() else float("nan")

    @property
    def drift_end(self) -> float:
        return float(self.drift[-1]) if self.drift is not None and len(self.drift) else float("nan")

    @property
    def drift_max(self) -> float:
        return float(np.nanmax(self.drift)) if self.drift is not None and len(self.drift) else float("nan")


def _fluid_by_id(d: dict):
    f = d["kind"] == KIND_FLUID
    ids = d["id"].astype(np.int64).ravel()[f]
    order = np.argsort(ids)
    return ids[order], d["x"][f][order], d["y"][f][order], np.asarray(d["pressure"]).ravel()[f][order]


def _snapshot_near(case, t: float):
    """The snapshot nearest t, when within 1e-6 s (else None)."""
    best = min(case.snapshots, key=lambda s: abs(s.t - t), default=None)
    return best if best is not None and abs(best.t - t) <= 1e-6 else None


def measure(run: Run, times) -> Run:
    c = run.case
    H, l0, rho = c.fill_depth, c.spacing, c.rho
    if not c.snapshots or abs(c.snapshots[0].t) > 1e-9:
        raise InputError(f"{c.dir}: no snapshot at t = 0 (snapshots.pvd)")
    ids0, x0, y0, _ = _fluid_by_id(read_snapshot(c.snapshots[0].path))
    depth0 = H - y0
    row = np.floor(depth0 / l0 + 1e-9).astype(int)
    deep = depth0 > SKIP_DEPTH * l0 + 1e-12
    # The top particle of each column at the start.
    col = np.floor(x0 / l0 + 1e-9).astype(int)
    tops = {}
    for k in range(len(ids0)):
        if col[k] not in tops or y0[k] > y0[tops[col[k]]]:
            tops[col[k]] = k
    top = np.array(sorted(tops.values()))
    cache = {}

    def snap(s):
        if s.path not in cache:
            cache[s.path] = _fluid_by_id(read_snapshot(s.path))
        return cache[s.path]

    for t in times:
        s = _snapshot_near(c, t)
        if s is None:
            run.notes.append(f"no snapshot at t = {t:g} s (the run reached {run.t_reached:g} s)")
            continue
        ids, _, _, p = snap(s)
        pos = np.searchsorted(ids, ids0)
        ok = (pos < len(ids)) & (ids[np.minimum(pos, len(ids) - 1)] == ids0)
        pk = np.where(ok, p[np.minimum(pos, len(ids) - 1)], np.nan)
        depths, means, worst, errs = [], [], 0.0, []
        for r in np.unique(row):
            m = (row == r) & ok
            if not m.any():
                continue
            depths.append(float(depth0[m].mean()) / H)
            means.append(float(pk[m].mean()) / (rho * G * H))
            if deep[m].all():
                e = float(np.mean(pk[m] / (rho * G * depth0[m]))) - 1.0
                worst = max(worst, abs(e))
                errs.append((depths[-1], e))
        run.rows[t] = (np.array(depths), np.array(means), worst, np.array(errs).reshape(-1, 2))
    # Surface drift: every snapshot.
    dt, dr = [], []
    for s in c.snapshots:
        ids, x, y, _ = snap(s)
        pos = np.searchsorted(ids, ids0[top])
        ok = (pos < len(ids)) & (ids[np.minimum(pos, len(ids) - 1)] == ids0[top])
        pos = np.minimum(pos, len(ids) - 1)
        disp = np.hypot(x[pos] - x0[top], y[pos] - y0[top]) / l0
        if not ok.all():
            run.notes.append(f"t = {s.t:g} s: {int((~ok).sum())} surface particle(s) gone from the snapshot")
        dt.append(s.t)
        dr.append(float(disp[ok].max()) if ok.any() else float("nan"))
    run.drift_t, run.drift = np.array(dt), np.array(dr)
    # KE/PE from series.csv against the start's potential energy.
    pe = float(np.sum(rho * l0 * l0 * G * y0))
    ke = c.series.get("kinetic_energy")
    if ke is None:
        raise InputError(f"{c.dir}/series.csv: no kinetic_energy column")
    run.ke_t, run.ke_pe = np.asarray(c.series["t"]), np.asarray(ke) / pe
    return run


# --- figures ----------------------------------------------------------------------------------------


def _by_fluid(runs):
    out = {}
    for r in runs:
        out.setdefault(r.fluid, []).append(r)
    return out


def pressure_figure(runs, times, out: Path) -> Path:
    fl = _by_fluid(runs)
    fig, axes = plt.subplots(len(fl), len(times), figsize=(4.0 * len(times), 4.2 * len(fl)), squeeze=False,
                             sharey=True)
    for i, (fluid, rs) in enumerate(fl.items()):
        for j, t in enumerate(times):
            ax = axes[i][j]
            z = np.linspace(0.0, 1.0, 11)
            ax.plot(z, z, color="k", lw=1.0, label="exact ρ g (H − y)")
            for r in rs:
                if t not in r.rows:
                    continue
                d, p, w, _ = r.rows[t]
                ax.plot(p, d, LINE[r.pressure], marker=MARK[(r.boundary, r.pressure)], ms=3.5, lw=1.0,
                        color=COLOUR[r.boundary], label=f"{r.label} (worst row {100 * w:.2f} %)")
            ax.set_ylim(1.02, -0.02)
            ax.set_xlabel("p / (ρ g H)")
            if j == 0:
                ax.set_ylabel("depth / H")
            ax.set_title(f"{fluid}, t = {t:g} s", fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6.5, loc="upper right")
    fig.tight_layout()
    path = out / "rest_pressure.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def row_error_figure(runs, times, out: Path, l0_over_h: float) -> Path:
    """The rows' relative error against depth, those deeper than SKIP_DEPTH l0."""
    fl = _by_fluid(runs)
    fig, axes = plt.subplots(len(fl), len(times), figsize=(4.0 * len(times), 3.8 * len(fl)), squeeze=False,
                             sharey=True)
    for i, (fluid, rs) in enumerate(fl.items()):
        for j, t in enumerate(times):
            ax = axes[i][j]
            ax.axvline(0.0, color="k", lw=1.0)
            for b in (-3.0, 3.0):
                ax.axvline(b, color="0.5", lw=0.8, ls=":")
            for r in rs:
                if t not in r.rows:
                    continue
                de = r.rows[t][3]
                ax.plot(100.0 * de[:, 1], de[:, 0], LINE[r.pressure], marker=MARK[(r.boundary, r.pressure)], ms=3.5,
                        lw=1.0, color=COLOUR[r.boundary], label=f"{r.label} (worst {100 * r.rows[t][2]:.2f} %)")
            ax.set_ylim(1.02, SKIP_DEPTH * l0_over_h - 0.02)
            ax.set_xlabel("row mean p / (ρ g (H − y0)) − 1  (%)")
            if j == 0:
                ax.set_ylabel("depth / H")
            ax.set_title(f"{fluid}, t = {t:g} s", fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6.5, loc="best", framealpha=0.6)
    fig.tight_layout()
    path = out / "rest_row_error.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def drift_figure(runs, out: Path) -> Path:
    fl = _by_fluid(runs)
    fig, axes = plt.subplots(1, len(fl), figsize=(6.0 * len(fl), 4.0), squeeze=False)
    for ax, (fluid, rs) in zip(axes[0], fl.items()):
        for r in rs:
            ax.semilogy(r.drift_t, np.maximum(r.drift, DRIFT_FLOOR), LINE[r.pressure],
                        marker=MARK[(r.boundary, r.pressure)], ms=3, color=COLOUR[r.boundary],
                        label=f"{r.label} ({r.drift_end:.3g} l0 at {r.drift_t[-1]:g} s)")
        ax.axhline(0.1, color="0.4", lw=0.8, ls=":", label="0.1 l0 (the issue's bound)")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("largest drift of a column's top particle (l0)")
        ax.set_title(fluid, fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.tight_layout()
    path = out / "rest_drift.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def energy_figure(runs, out: Path) -> Path:
    fl = _by_fluid(runs)
    fig, axes = plt.subplots(1, len(fl), figsize=(6.0 * len(fl), 3.6), squeeze=False)
    for ax, (fluid, rs) in zip(axes[0], fl.items()):
        for r in rs:
            m = r.ke_t > 0
            ax.semilogy(r.ke_t[m], np.maximum(r.ke_pe[m], 1e-20), LINE[r.pressure], color=COLOUR[r.boundary], lw=1.0,
                        label=f"{r.label} (max {r.ke_pe_max:.2g} after {KE_SKIP:g} s)")
        ax.axhline(1e-6, color="0.4", lw=0.8, ls=":", label="10⁻⁶ (the issue's bound)")
        ax.axvline(KE_SKIP, color="0.7", lw=0.8)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("KE / PE")
        ax.set_title(fluid, fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.tight_layout()
    path = out / "rest_energy.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# --- the page ---------------------------------------------------------------------------------------


def _pct(v) -> str:
    if v is None or not math.isfinite(v):
        return "—"
    a = abs(v)
    return f"{100 * v:.3f} %" if a < 0.01 else f"{100 * v:.2f} %" if a < 0.1 else f"{100 * v:.1f} %"


def _g(v, fmt="{:.3g}") -> str:
    return "—" if v is None or not math.isfinite(v) else fmt.format(v)


def _fig(path: Path, alt: str, caption: str) -> str:
    return (f'<figure><img src="{html.escape(path.name)}" alt="{html.escape(alt)}" style="max-width:100%">'
            f"<figcaption>{caption}</figcaption></figure>")


def build(runs_dir, out_dir, wcmps=None, case=None, t_end=10.0, times=(0.0, 1.0, 10.0), snapshot_every=0.5,
          interval=0.05, extra=(), log=print) -> dict:
    """Run what is missing into runs_dir, write out_dir/rest.html and its figures. Returns
    {'page', 'figures', 'runs' ({name: Run}), 'notes', 'seconds'}."""
    from .analysis import find_wcmps

    t_start = time.time()
    if wcmps is not None and not (Path(wcmps).is_file() and os.access(wcmps, os.X_OK)):
        raise InputError(f"{wcmps}: the wcmps binary was not found (or is not executable)")
    wbin = find_wcmps(wcmps)
    case = _case_file(case)
    runs_dir, out = Path(runs_dir), Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    status = run_missing(runs_dir, wbin, case, t_end, snapshot_every, interval, extra, log)
    times = tuple(float(t) for t in times)
    notes, runs = [], []
    for fluid in FLUIDS:
        for boundary, pressure in VARIANTS:
            name = run_name(fluid, boundary, pressure)
            st = status.get(name, {})
            if st.get("rc") not in (0, None):
                last = (st.get("stderr") or "").strip().splitlines()[-1:]
                notes.append(f"{name}: wcmps exited {st['rc']}" + (f": {last[0]}" if last else ""))
            try:
                c = read_case(runs_dir / name, name=name)
                r = measure(Run(name, fluid, boundary, pressure, case=c, status=st), times)
            except InputError as e:
                notes.append(f"{name} not shown: {e}")
                continue
            if r.t_reached < t_end - 1e-9:
                notes.append(f"{name} reached t = {r.t_reached:g} s of {t_end:g} s")
            notes += [f"{name}: {n}" for n in r.notes]
            runs.append(r)
    if not runs:
        raise InputError(f"{runs_dir}: no rest run could be read ({'; '.join(notes)})")
    ref = refusal(wbin, case, runs_dir)
    c0 = runs[0].case
    figs = [pressure_figure(runs, times, out), drift_figure(runs, out), energy_figure(runs, out),
            row_error_figure(runs, times, out, c0.spacing / c0.fill_depth)]
    page = _page(runs, times, figs, ref, case, runs_dir, wbin, notes, t_end, snapshot_every, interval, extra,
                 time.time() - t_start)
    path = out / "rest.html"
    path.write_text(page)
    return {"page": path, "figures": figs, "runs": {r.name: r for r in runs}, "notes": notes,
            "seconds": time.time() - t_start}


def _page(runs, times, figs, ref, case, runs_dir, wbin, notes, t_end, snapshot_every, interval, extra, secs) -> str:
    r0 = runs[0].case
    H, W, l0 = r0.fill_depth, float(r0._get("scene", "tank_width", default=float("nan"))), r0.spacing
    e = html.escape
    body = ["<h1>The rest state side by side: <code>thesis</code> against <code>extrapolated</code></h1>"]
    fluids = ", ".join(f"{f} (ρ = {rs[0].case.rho:g} kg/m³, μ = {rs[0].case.mu:g} Pa·s)"
                       for f, rs in _by_fluid(runs).items())
    sets = " ".join(f"--set {s}" for s in extra)
    body.append(
        f"<p>The still tank <code>{e(str(case.name))}</code>: a tank {W:g} m wide filled to H = {H:g} m at "
        f"l0 = {l0:g} m, {e(fluids)}, run to {t_end:g} s with snapshots every {snapshot_every:g} s and series rows "
        f"every {interval:g} s, under <code>numerics.boundary: thesis</code> and <code>extrapolated</code> with the "
        "weakly-compressible pressure, and <code>thesis</code> with the semi-implicit pressure. "
        f"<code>extrapolated</code> with <code>numerics.pressure: semi_implicit</code> is refused: wcmps exits "
        f"{ref['rc']} ({'a folder was written' if ref['written'] else 'nothing written'}): "
        f"<i>{e(ref['message'])}</i></p>"
        f"<p>Runs in <code>{e(str(runs_dir))}</code> (each made only when its folder is missing): "
        f"<code>wcmps run {e(str(case))} --out {e(str(runs_dir))}/NAME -q --set numerics.boundary=… "
        f"--set numerics.pressure=… --set run.t_end={t_end:g} --set output.snapshot_every={snapshot_every:g} "
        f"--set output.interval={interval:g}{(' ' + e(sets)) if sets else ''}</code>, syrup with "
        f"<code>--set fluid.density=1420 --set fluid.viscosity=350</code>. Page: "
        f"<code>python -m wcmps_post rest {e(str(runs_dir))} --out REPORT --wcmps {e(str(wbin))}</code> "
        "(<code>make rest</code>).</p>")
    if notes:
        body.append('<p class="note">' + "<br>".join(e(n) for n in notes) + "</p>")
    # The table.
    th = "".join(f"<th>worst row {t:g} s</th>" for t in times)
    body.append("<h2>Measured</h2><table><tr><th class=l>run</th><th class=l>fluid</th><th class=l>boundary</th>"
                f"<th class=l>pressure</th><th>fluid particles</th><th>t reached s</th><th>steps</th>"
                f"<th>wall s</th>{th}<th>drift at {t_end:g} s, l0</th><th>largest drift, l0</th>"
                f"<th>max KE/PE after {KE_SKIP:g} s</th></tr>")
    for r in runs:
        c = r.case
        tds = "".join(f"<td>{_pct(r.rows[t][2]) if t in r.rows else '—'}</td>" for t in times)
        body.append(
            f"<tr><td class=l>{e(r.name)}</td><td class=l>{r.fluid}</td><td class=l>{r.boundary}</td>"
            f"<td class=l>{SCHEME_WORDS[r.pressure]}</td><td>{_g(c.fluid_particles, '{:.0f}')}</td>"
            f"<td>{r.t_reached:g}</td><td>{_g(c.steps, '{:.0f}')}</td><td>{_g(c.wall_s, '{:.1f}')}</td>{tds}"
            f"<td>{_g(r.drift_end)}</td><td>{_g(r.drift_max)}</td><td>{_g(r.ke_pe_max, '{:.2g}')}</td></tr>")
    body.append("</table><p>Worst row: the largest |mean(p / (ρ g (H − y0))) − 1| over the rows of the start's "
                f"lattice deeper than {SKIP_DEPTH:g} l0 (y0: each particle's height at t = 0, followed by id). "
                "Drift: the largest displacement |r(t) − r0| / l0, over the columns, of each column's top particle at "
                f"t = 0, at the last snapshot and the largest over the snapshots. KE/PE: series.csv's kinetic_energy over "
                "the fluid's potential energy above the bed at t = 0 (Σ ρ l0² g y0). wall s: series.csv's wall_s "
                "at the end. The issue's criteria (issue 32 item 3): rows within 3 % below 2 l0, drift within "
                "0.1 l0 over 10 s, KE/PE below 10⁻⁶ after 0.1 s.</p>")
    # Figure captions with the numbers.
    def worst_list(r):
        return ", ".join(f"{_pct(r.rows[t][2])} at {t:g} s" for t in times if t in r.rows)

    cap = ("<b>The fluid pressure against depth</b>, p / (ρ g H) against depth / H = (H − y0) / H, the mean of each "
           "row of the start's lattice (particles followed by id), at " + ", ".join(f"{t:g}" for t in times)
           + " s; the black line is the exact p = ρ g (H − y). Red: <code>thesis</code>, blue: "
           "<code>extrapolated</code>; solid: weakly compressible, dashed: semi-implicit. The snapshot at t = 0 is "
           "the start as assigned, before the first step. Worst row error deeper than "
           f"{SKIP_DEPTH:g} l0: " + "; ".join(f"{e(r.fluid)} {e(r.label)}: {worst_list(r)}" for r in runs) + ".")
    body.append("<h2>Pressure against depth</h2>" + _fig(figs[0], "pressure against depth", cap))
    cap = ("<b>The same rows' error</b>, mean(p / (ρ g (H − y0))) − 1 in %, of the rows deeper than "
           f"{SKIP_DEPTH:g} l0 (those the worst row error counts), against depth / H; dotted: ±3 % (the issue's "
           "bound). Red: <code>thesis</code>, blue: <code>extrapolated</code>; solid: weakly compressible, dashed: "
           "semi-implicit.")
    body.append(_fig(figs[3], "row error against depth", cap))
    cap = ("<b>The surface's drift over time</b>: each column's top fluid particle at t = 0 (columns "
           "floor(x0 / l0)), followed by id through the snapshots; the largest displacement |r(t) − r0| of any of "
           f"them at each snapshot, in l0 (drawn at {DRIFT_FLOOR:g} l0 where smaller; the dotted line is 0.1 l0). At the "
           "last snapshot: " + "; ".join(
               f"{e(r.fluid)} {e(r.label)}: {_g(r.drift_end)} l0 at {r.drift_t[-1]:g} s (largest {_g(r.drift_max)} l0)"
               for r in runs) + ".")
    body.append("<h2>Surface drift</h2>" + _fig(figs[1], "surface drift over time", cap))
    cap = ("<b>Kinetic over potential energy</b>, series.csv's kinetic_energy over Σ ρ l0² g y0 of the fluid at "
           f"t = 0, every {interval:g} s (the dotted line is 10⁻⁶). Largest after {KE_SKIP:g} s: " + "; ".join(
               f"{e(r.fluid)} {e(r.label)}: {_g(r.ke_pe_max, '{:.2g}')}" for r in runs) + ".")
    body.append("<h2>Energy</h2>" + _fig(figs[2], "KE/PE over time", cap))
    body.append(f"<p style='color:#777;font-size:.85em'>Built by wcmps_post.rest in {secs:.1f} s from {len(runs)} "
                f"run(s) with <code>{e(str(wbin))}</code>.</p>")
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>wcmps report: the rest state</title>"
            f"<style>{CSS}</style></head><body>" + "\n".join(body) + "</body></html>\n")

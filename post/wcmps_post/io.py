"""Reading wcmps outputs: one case folder, or a campaign folder of them.

Every problem with an input raises :class:`InputError` with a message that names the file and says
what is wrong, so the command line can print it as it is.
"""

from __future__ import annotations

import json
import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: Columns of series.csv this package needs (the solver writes more; see src/run.rs SERIES_COLUMNS).
REQUIRED_SERIES = ("t", "front_x", "fluid_volume")
#: Particle kinds in snapshots and particle dumps.
KIND_FLUID, KIND_WALL, KIND_GHOST, KIND_GATE_WALL, KIND_GATE_GHOST = 0, 1, 2, 3, 4


class InputError(Exception):
    """A missing or broken input, with a message fit to show as it is."""


@dataclass
class Snapshot:
    t: float
    path: Path


@dataclass
class Case:
    """One case folder, read."""

    name: str
    dir: Path
    series: dict
    resolved: dict
    profiles: dict = field(default_factory=dict)  # t -> (x, h)
    snapshots: list = field(default_factory=list)  # [Snapshot], by time
    entry: dict = field(default_factory=dict)  # the campaign.json entry, if any
    case_text: str = ""
    notes: list = field(default_factory=list)  # things the report should say about this case

    # --- parameters, from the resolved config -------------------------------------------------
    def _get(self, *keys, default=None):
        d = self.resolved
        for k in keys:
            if not isinstance(d, dict) or k not in d:
                return default
            d = d[k]
        return d

    @property
    def slope_deg(self) -> float:
        return float(self._get("scene", "slope_deg", default=0.0) or 0.0)

    @property
    def gate(self) -> str:
        return str(self._get("scene", "gate", "method", default="instant"))

    @property
    def viscosity_scheme(self) -> str:
        """`explicit` or `implicit` (numerics.viscosity)."""
        return str(self._get("numerics", "viscosity", default="explicit"))

    @property
    def scheme(self) -> str:
        """The time-stepping scheme: `semi-implicit` (numerics.pressure: semi_implicit, whose
        viscosity is implicit), else the weakly-compressible scheme's viscosity, `explicit` or
        `implicit`."""
        if self._get("numerics", "pressure", default="weakly_compressible") == "semi_implicit":
            return "semi-implicit"
        return self.viscosity_scheme

    @property
    def ppe_per_step(self) -> float:
        """Mean pressure-Poisson (conjugate-gradient) iterations per step (NaN without the
        ppe_iterations column)."""
        pp, st = self.series.get("ppe_iterations"), self.series.get("steps")
        if pp is None or st is None or not len(pp) or not st[-1]:
            return float("nan")
        return float(pp[-1]) / float(st[-1])

    @property
    def cg_per_step(self) -> float:
        """Mean conjugate-gradient iterations per step over the run (0 for explicit viscosity;
        NaN when series.csv predates the cg_iterations column)."""
        cg, st = self.series.get("cg_iterations"), self.series.get("steps")
        if cg is None or st is None or not len(cg) or not st[-1]:
            return float("nan")
        return float(cg[-1]) / float(st[-1])

    @property
    def rho(self) -> float:
        return float(self._get("fluid", "density"))

    @property
    def mu(self) -> float:
        return float(self._get("fluid", "viscosity"))

    @property
    def nu(self) -> float:
        return self.mu / self.rho

    @property
    def spacing(self) -> float:
        return float(self._get("numerics", "spacing"))

    @property
    def re_pnd(self) -> float:
        """PND radius in metres (resolved.json gives it in units of l0)."""
        return float(self._get("numerics", "re_pnd", default=3.1)) * self.spacing

    @property
    def reservoir_length(self) -> float:
        return float(self._get("scene", "reservoir_length"))

    @property
    def fill_depth(self) -> float:
        return float(self._get("scene", "fill_depth"))

    @property
    def canal_length(self) -> float:
        return float(self._get("scene", "canal_length", default=3.0))

    @property
    def wall_height(self) -> float:
        return float(self._get("scene", "wall_height", default=0.5))

    @property
    def t_end(self) -> float:
        return float(self._get("run", "t_end", default=float(self.series["t"][-1])))

    @property
    def reconstructed(self) -> bool:
        return bool(self._get("scene", "reconstructed_geometry", default=False))

    @property
    def measured_fronts(self):
        return self._get("scene", "measured_fronts")

    @property
    def q_resolved(self) -> float:
        """Fluid area per unit width of the resolved geometry, m²: L (H − (L/2) tan α)."""
        a = math.radians(self.slope_deg)
        return self.reservoir_length * (self.fill_depth - 0.5 * self.reservoir_length * math.tan(a))

    @property
    def canal_width(self):
        """scene.canal_width W, m (side-wall friction), or None when not set."""
        w = self._get("scene", "canal_width")
        return None if w is None else float(w)

    @property
    def q(self) -> float:
        """Fluid area per unit width, m²: fluid_volume at t = 0 (else L (H − (L/2) tan α))."""
        v = self.series.get("fluid_volume")
        if v is not None and len(v) and math.isfinite(v[0]) and v[0] > 0:
            return float(v[0])
        return self.q_resolved

    @property
    def wall_s(self) -> float:
        w = self.entry.get("wall_s")
        if w is not None:
            return float(w)
        col = self.series.get("wall_s")
        return float(col[-1]) if col is not None and len(col) else float("nan")

    @property
    def steps(self) -> float:
        s = self.entry.get("steps")
        if s is not None:
            return float(s)
        col = self.series.get("steps")
        return float(col[-1]) if col is not None and len(col) else float("nan")

    @property
    def fluid_particles(self) -> float:
        f = self.entry.get("fluid_particles")
        if f:
            return float(f)
        col = self.series.get("fluid_particles")
        return float(col[0]) if col is not None and len(col) else float("nan")

    @property
    def particle_steps_per_s(self) -> float:
        p = self.entry.get("particle_steps_per_s")
        if p is not None:
            return float(p)
        w = self.wall_s
        return self.fluid_particles * self.steps / w if w and w > 0 else float("nan")

    @property
    def label(self) -> str:
        return f"{self.slope_deg:g}°, {self.gate}"


def _read_csv_numeric(path: Path, what: str) -> dict:
    """A CSV with a header line (after optional '#' comments) into {column: float array}.
    Non-numeric cells (e.g. dt_limit) become NaN."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise InputError(f"{path}: {what} not found") from None
    except OSError as e:
        raise InputError(f"{path}: cannot read {what}: {e}") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise InputError(f"{path}: {what} is empty (no header line)")
    header = [h.strip() for h in lines[0].split(",")]
    rows = []
    for k, ln in enumerate(lines[1:], start=2):
        cells = ln.split(",")
        if len(cells) != len(header):
            raise InputError(
                f"{path}: {what} is broken: data line {k - 1} has {len(cells)} fields, the header has {len(header)}"
            )
        row = []
        for c in cells:
            try:
                row.append(float(c))
            except ValueError:
                row.append(float("nan"))
        rows.append(row)
    arr = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {h: arr[:, j] for j, h in enumerate(header)}


def read_series(path: Path) -> dict:
    s = _read_csv_numeric(path, "series.csv")
    missing = [c for c in REQUIRED_SERIES if c not in s]
    if missing:
        raise InputError(f"{path}: series.csv is broken: missing column(s) {', '.join(missing)}")
    if len(s["t"]) == 0:
        raise InputError(f"{path}: series.csv has a header but no rows (did the run start?)")
    if not np.all(np.isfinite(s["t"])):
        raise InputError(f"{path}: series.csv is broken: non-numeric values in column t")
    return s


_PROFILE_RE = re.compile(r"h_t([0-9.]+)\.csv$")


def read_profiles(dir: Path) -> dict:
    out = {}
    pdir = dir / "profiles"
    if not pdir.is_dir():
        return out
    for p in sorted(pdir.glob("h_t*.csv")):
        m = _PROFILE_RE.search(p.name)
        if not m:
            continue
        try:
            t = float(m.group(1))
        except ValueError:
            continue
        d = _read_csv_numeric(p, "depth profile")
        if "x" not in d or "h" not in d:
            raise InputError(f"{p}: depth profile is broken: expected columns x,h")
        out[t] = (d["x"], d["h"])
    return out


def read_snapshots(dir: Path) -> list:
    """Snapshots from snapshots.pvd (times and files); [] when there are none."""
    pvd = dir / "snapshots.pvd"
    snaps = []
    if pvd.is_file():
        try:
            root = ET.parse(pvd).getroot()
        except ET.ParseError as e:
            raise InputError(f"{pvd}: snapshots.pvd is broken: {e}") from None
        for ds in root.iter("DataSet"):
            f = ds.get("file")
            t = ds.get("timestep")
            if f is None or t is None:
                continue
            path = (pvd.parent / f).resolve()
            if path.is_file():
                snaps.append(Snapshot(float(t), path))
    snaps.sort(key=lambda s: s.t)
    return snaps


def read_snapshot(path: Path) -> dict:
    """A .vtu snapshot as numpy arrays: x, y, kind, pressure, speed, ... (bed-aligned frame)."""
    import meshio

    try:
        m = meshio.read(str(path))
    except Exception as e:  # meshio raises many kinds
        raise InputError(f"{path}: cannot read the VTK snapshot: {e}") from None
    pts = np.asarray(m.points)
    d = {"x": pts[:, 0], "y": pts[:, 1]}
    for k, v in m.point_data.items():
        v = np.asarray(v)
        d[k] = v.ravel() if v.ndim == 2 and v.shape[1] == 1 else v
    if "velocity" in d:
        v = d["velocity"].reshape(len(pts), -1)
        d["speed"] = np.hypot(v[:, 0], v[:, 1])
    if "kind" not in d:
        raise InputError(f"{path}: the snapshot has no `kind` point array")
    d["kind"] = d["kind"].astype(int).ravel()
    return d


def read_particles_csv(path: Path) -> dict:
    """The solver's WCMPS_DUMP particle dump (id,kind,x,y,u,v,p,n,surface)."""
    d = _read_csv_numeric(path, "particle dump")
    for c in ("kind", "x", "y"):
        if c not in d:
            raise InputError(f"{path}: particle dump is broken: missing column {c}")
    d["kind"] = d["kind"].astype(int)
    return d


def read_case(dir, name: str | None = None, entry: dict | None = None) -> Case:
    dir = Path(dir)
    if not dir.is_dir():
        raise InputError(f"{dir}: case folder not found")
    series = read_series(dir / "series.csv")
    rpath = dir / "resolved.json"
    try:
        resolved = json.loads(rpath.read_text())
    except FileNotFoundError:
        raise InputError(f"{rpath}: resolved.json not found (the case's resolved configuration)") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{rpath}: resolved.json is broken: {e}") from None
    for keys in (("fluid", "density"), ("fluid", "viscosity"), ("numerics", "spacing")):
        d = resolved
        for k in keys:
            if not isinstance(d, dict) or k not in d:
                raise InputError(f"{rpath}: resolved.json lacks {'.'.join(keys)}")
            d = d[k]
    case_text = (dir / "case.yaml").read_text() if (dir / "case.yaml").is_file() else ""
    c = Case(
        name=name or resolved.get("name") or dir.name,
        dir=dir,
        series=series,
        resolved=resolved,
        profiles=read_profiles(dir),
        snapshots=read_snapshots(dir),
        entry=entry or {},
        case_text=case_text,
    )
    if c.resolved.get("scene", {}).get("kind", "dam_break") == "dam_break":
        for k in ("reservoir_length", "fill_depth"):
            if k not in c.resolved.get("scene", {}):
                raise InputError(f"{rpath}: resolved.json lacks scene.{k}")
    return c


@dataclass
class Campaign:
    name: str
    dir: Path
    cases: list
    manifest: dict
    skipped: list  # (name, why) for cases that could not be read or did not finish


def read_campaign(dir) -> Campaign:
    """A campaign folder (DIR/campaign.json and DIR/<case>/), or a folder of case folders, or one case folder."""
    dir = Path(dir)
    if not dir.exists():
        raise InputError(f"{dir}: campaign folder not found (run `make campaign` first, or give CAMPAIGN=...)")
    if not dir.is_dir():
        raise InputError(f"{dir}: not a folder")
    mpath = dir / "campaign.json"
    cases, skipped = [], []
    manifest = {}
    if mpath.is_file():
        try:
            manifest = json.loads(mpath.read_text())
        except json.JSONDecodeError as e:
            raise InputError(f"{mpath}: campaign.json is broken: {e}") from None
        entries = manifest.get("cases")
        if not isinstance(entries, list):
            raise InputError(f"{mpath}: campaign.json is broken: no `cases` list")
        for e in entries:
            name = e.get("name", "?")
            cdir = dir / e.get("dir", name)
            status = e.get("status", "done")
            if not (cdir / "series.csv").is_file():
                skipped.append((name, f"status {status}; no series.csv"))
                continue
            try:
                c = read_case(cdir, name=name, entry=e)
            except InputError as err:
                skipped.append((name, str(err)))
                continue
            if status != "done":
                c.notes.append(f"status `{status}` in campaign.json: partial results")
            cases.append(c)
        name = manifest.get("campaign", dir.name)
    elif (dir / "series.csv").is_file():
        cases.append(read_case(dir))
        name = cases[0].name
    else:
        subs = sorted(p for p in dir.iterdir() if (p / "series.csv").is_file())
        if not subs:
            raise InputError(
                f"{dir}: no campaign here: neither campaign.json nor case folders with series.csv"
            )
        for p in subs:
            try:
                cases.append(read_case(p, name=p.name))
            except InputError as err:
                skipped.append((p.name, str(err)))
        name = dir.name
    if not cases:
        why = "; ".join(f"{n}: {w}" for n, w in skipped) or "no cases"
        raise InputError(f"{dir}: no case could be read ({why})")
    cases.sort(key=lambda c: (c.slope_deg, c.gate, c.spacing, c.name))
    return Campaign(name=name, dir=dir, cases=cases, manifest=manifest, skipped=skipped)


def find_measured_fronts(case: Case, campaign_dir: Path | None = None):
    """(path or None, why) of the case's measured fronts CSV (columns t, x_f)."""
    ref = case.measured_fronts
    if not ref:
        return None, "scene.measured_fronts names none"
    p = Path(ref)
    cands = [p] if p.is_absolute() else [case.dir / p, Path.cwd() / p]
    if campaign_dir is not None and not p.is_absolute():
        cands.append(Path(campaign_dir) / p)
        cf = (case.entry or {}).get("campaign_file")
        if cf:
            cands.append(Path(cf).parent / p)
    for c in cands:
        if c.is_file():
            return c, ""
    return None, f"scene.measured_fronts names {ref}, which was not found"


def read_measured_fronts(path: Path):
    d = _read_csv_numeric(path, "measured fronts")
    t = d.get("t")
    x = d.get("x_f", d.get("x"))
    if t is None or x is None:
        raise InputError(f"{path}: measured fronts must have columns t,x_f")
    return t, x

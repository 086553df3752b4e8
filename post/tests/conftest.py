"""A tiny smoke campaign made once per session by running the solver: slopes 0 and 12 deg x gate
instant|lift, l0 = 0.04 m, 0.6 s (under a second each), laid out as a campaign folder."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT / "target" / "release" / "wcmps"
BASE = ROOT / "cases" / "thesis-dam-break.yaml"
CASES = [(0, "instant", 0.200), (0, "lift", 0.200), (12, "instant", 0.253), (12, "lift", 0.253)]
SNAPSHOT_EVERY = 0.1


def _binary() -> Path:
    if os.environ.get("WCMPS_BIN"):
        return Path(os.environ["WCMPS_BIN"])
    if not BIN.is_file():
        subprocess.run(["cargo", "build", "--release"], cwd=ROOT, check=True)
    return BIN


@pytest.fixture(scope="session")
def wcmps() -> Path:
    return _binary()


@pytest.fixture(scope="session")
def measured_csv(tmp_path_factory) -> Path:
    p = tmp_path_factory.mktemp("measured") / "fronts.csv"
    p.write_text("t,x_f\n0.1,0.52\n0.3,0.56\n0.6,0.60\n")
    return p


def _run(wcmps: Path, out: Path, slope, gate, h, extra=()):
    sets = [
        "numerics.spacing=0.04", "run.t_end=0.6", "output.interval=0.05", "output.profile_times=[0,0.5]",
        f"scene.slope_deg={slope}", f"scene.fill_depth={h}", f"scene.gate.method={gate}",
        f"output.snapshot_every={SNAPSHOT_EVERY}", *extra,
    ]
    cmd = [str(wcmps), "run", str(BASE), "--out", str(out), "-q", "--threads", "1"]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, WCMPS_DUMP="1")
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


@pytest.fixture(scope="session")
def smoke(tmp_path_factory, wcmps, measured_csv) -> Path:
    """The campaign folder: DIR/campaign.json and DIR/<case>/ (format of src/campaign/manifest.rs)."""
    d = tmp_path_factory.mktemp("smoke")
    entries = []
    for slope, gate, h in CASES:
        name = f"slope{slope}-{gate}"
        extra = [f"scene.measured_fronts={measured_csv}"] if (slope, gate) == (0, "instant") else []
        r = _run(wcmps, d / name, slope, gate, h, extra)
        assert r.returncode == 0, r.stderr
        entries.append({"name": name, "config_hash": "test", "status": "done", "dir": name,
                        "assignment": {"scene.slope_deg": slope, "scene.gate.method": gate},
                        "fluid_particles": 0, "boundary_particles": 0, "t_end": 0.6, "estimated_particle_steps": 0})
    (d / "campaign.json").write_text(json.dumps({"campaign": "smoke-test", "campaign_file": "", "cases": entries}))
    return d


@pytest.fixture(scope="session")
def report(smoke, wcmps, tmp_path_factory):
    from wcmps_post import report as rep

    out = tmp_path_factory.mktemp("report")
    return rep.build(smoke, out, wcmps=str(wcmps), log=lambda m: None)


def has_snapshots(case_dir: Path) -> bool:
    return (case_dir / "snapshots.pvd").is_file()

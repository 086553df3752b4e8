"""The rest-state page (wcmps_post.rest) on tiny still tanks: l0 = 0.02 m, 0.2 s, snapshots every 0.1 s
(six runs, about a second in all). The page and its figures are written, and its numbers are those
of the runs: recomputed here from the snapshots and series.csv, and changed when a run's files change."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import meshio
import numpy as np
import pytest
from PIL import Image

from wcmps_post import rest

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "hydrostatic.yaml"
TIMES = (0.0, 0.1, 0.2)
KW = dict(t_end=0.2, times=TIMES, snapshot_every=0.1, extra=["numerics.spacing=0.02"])
NAMES = [rest.run_name(f, b, p) for f in rest.FLUIDS for b, p in rest.VARIANTS]


@pytest.fixture(scope="module")
def built(tmp_path_factory, wcmps):
    runs = tmp_path_factory.mktemp("rest-runs")
    out = tmp_path_factory.mktemp("rest-report")
    res = rest.build(runs, out, wcmps=str(wcmps), case=CASE, log=lambda m: None, **KW)
    return runs, out, res


def _fluid(path):
    m = meshio.read(str(path))
    kind = np.asarray(m.point_data["kind"]).ravel().astype(int)
    f = kind == 0
    ids = np.asarray(m.point_data["id"]).ravel().astype(int)[f]
    p = np.asarray(m.point_data["pressure"]).ravel()[f]
    return {int(i): (x, y, q) for i, x, y, q in zip(ids, m.points[f, 0], m.points[f, 1], p)}


def _snapshots(d: Path):
    pvd = (d / "snapshots.pvd").read_text()
    return sorted((float(t), d / f) for f, t in ((m.group(2), m.group(1)) for m in
                                                 re.finditer(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd)))


def _expected(d: Path, rho: float, l0=0.02, H=0.2, g=9.81):
    """(worst row error at each of TIMES, drift at the last snapshot in l0, max KE/PE after 0.1 s), by
    a second reading of the run's files."""
    snaps = _snapshots(d)
    s0 = _fluid(snaps[0][1])
    worst = []
    for t in TIMES:
        st = _fluid(next(p for ts, p in snaps if abs(ts - t) < 1e-6))
        rows = {}
        for i, (x, y, _) in s0.items():
            depth = H - y
            if depth > 2 * l0 + 1e-12:
                rows.setdefault(int(np.floor(depth / l0 + 1e-9)), []).append(st[i][2] / (rho * g * depth) - 1)
        worst.append(max(abs(np.mean(v)) for v in rows.values()))
    tops = {}
    for i, (x, y, _) in s0.items():
        c = int(np.floor(x / l0 + 1e-9))
        if c not in tops or y > s0[tops[c]][1]:
            tops[c] = i
    last = _fluid(snaps[-1][1])
    drift = max(np.hypot(last[i][0] - s0[i][0], last[i][1] - s0[i][1]) / l0 for i in tops.values())
    lines = [ln for ln in (d / "series.csv").read_text().splitlines() if ln and not ln.startswith("#")]
    head = lines[0].split(",")
    rows = [ln.split(",") for ln in lines[1:]]
    pe = sum(rho * l0 * l0 * g * y for _, y, _ in s0.values())
    ke = max(float(r[head.index("kinetic_energy")]) / pe for r in rows if float(r[0]) > 0.1 + 1e-9)
    return worst, drift, ke


def _grey_std(path: Path) -> float:
    with Image.open(path) as im:
        return float(np.asarray(im.convert("L"), dtype=float).std())


def test_page_and_figures_are_written(built):
    runs, out, res = built
    page = (out / "rest.html").read_text()
    assert res["page"] == out / "rest.html"
    for f in ("rest_pressure.png", "rest_row_error.png", "rest_drift.png", "rest_energy.png"):
        assert (out / f).is_file(), f
        assert f'src="{f}"' in page
        assert _grey_std(out / f) > 4.0, f"{f} is blank"
    for n in NAMES:
        assert (runs / n / "snapshots.pvd").is_file(), n
        assert n in page
    assert not res["notes"], res["notes"]
    # extrapolated with the semi-implicit pressure: refused (exit 2), nothing written, and the page says so.
    assert "wcmps exits 2 (nothing written)" in page
    assert not (runs / ".refused-extrapolated-si").exists()


def test_the_numbers_are_the_runs(built):
    runs, out, res = built
    page = (out / "rest.html").read_text()
    for n in NAMES:
        r = res["runs"][n]
        worst, drift, ke = _expected(runs / n, r.case.rho)
        assert [r.rows[t][2] for t in TIMES] == pytest.approx(worst, rel=1e-9, abs=1e-12), n
        assert r.drift_end == pytest.approx(drift, rel=1e-9, abs=1e-12), n
        assert r.ke_pe_max == pytest.approx(ke, rel=1e-9, abs=1e-30), n
        row = re.search(rf"<tr><td class=l>{n}</td>.*?</tr>", page).group(0)
        cells = re.findall(r"<td>([^<]*)</td>", row)
        for t, w in zip(TIMES, worst):
            assert rest._pct(w) in cells, (n, t, rest._pct(w), cells)
        assert f"{drift:.3g}" in cells and f"{ke:.2g}" in cells, (n, cells)
    # The treatments differ as measured (the start is exact; thesis leaves it within 0.1 s).
    assert res["runs"]["water-thesis-wc"].rows[0.1][2] > 0.03
    assert res["runs"]["water-extrapolated-wc"].rows[0.1][2] < 1e-3


def test_a_changed_run_changes_the_page_and_nothing_is_rerun(built, wcmps, tmp_path):
    runs, out, res = built
    copy = tmp_path / "runs"
    shutil.copytree(runs, copy)
    name = "water-thesis-wc"
    series = copy / name / "series.csv"
    lines = series.read_text().splitlines()
    k = lines[0].split(",").index("kinetic_energy")
    body = []
    for ln in lines[1:]:
        c = ln.split(",")
        c[k] = repr(10.0 * float(c[k]))
        body.append(",".join(c))
    series.write_text("\n".join([lines[0], *body]) + "\n")
    before = {n: (copy / n / "series.csv").stat().st_mtime_ns for n in NAMES}
    res2 = rest.build(copy, tmp_path / "rep", wcmps=str(wcmps), case=CASE, log=lambda m: None, **KW)
    assert {n: (copy / n / "series.csv").stat().st_mtime_ns for n in NAMES} == before  # nothing rerun
    assert res2["runs"][name].ke_pe_max == pytest.approx(10.0 * res["runs"][name].ke_pe_max, rel=1e-12)
    page = res2["page"].read_text()
    assert f"{res2['runs'][name].ke_pe_max:.2g}" in page
    other = "water-extrapolated-wc"
    assert res2["runs"][other].ke_pe_max == res["runs"][other].ke_pe_max


def test_cli(built, wcmps, tmp_path):
    runs, _, _ = built
    env = dict(os.environ, MPLBACKEND="Agg")
    base = [sys.executable, "-m", "wcmps_post", "rest", str(runs), "--case", str(CASE), "--t-end", "0.2",
            "--times", "0,0.1,0.2", "--snapshot-every", "0.1", "--set", "numerics.spacing=0.02"]
    r = subprocess.run(base + ["--out", str(tmp_path / "a"), "--wcmps", str(wcmps)], capture_output=True, text=True,
                       env=env)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "a" / "rest.html").is_file()
    r = subprocess.run(base + ["--out", str(tmp_path / "b"), "--wcmps", str(tmp_path / "no-such-wcmps")],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 2 and "no-such-wcmps: the wcmps binary was not found" in r.stderr, r.stderr
    assert not (tmp_path / "b").exists()

"""The 3D-against-2D flume page (wcmps_post.flume3d) on three tiny runs of campaigns/flume-3d.yaml's
cases (l0 = 0.04 m, 1 s; a few seconds in all): the page, its figures (fronts and profiles; the 3D
flow's section) and its table, whose fronts are those of the runs' series.csv, and a folder without
such cases is refused."""

from __future__ import annotations

import csv
import subprocess
from pathlib import Path

import pytest

from wcmps_post import flume3d
from wcmps_post.io import InputError

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "thesis-dam-break.yaml"
COMMON = ["numerics.spacing=0.04", "numerics.pressure=semi_implicit", "run.t_end=1.0",
          "output.interval=0.1", "output.profile_times=[1.0]", "output.snapshot_every=0.5"]
MODELS = {
    "s0-instant-3d": ["scene.dimensions=3", "scene.canal_width=0.30", "scene.symmetry=true"],
    "s0-instant-2d-drag": ["scene.canal_width=0.30"],
    "s0-instant-2d": [],
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory, wcmps):
    d = tmp_path_factory.mktemp("flume3d-runs")
    for name, sets in MODELS.items():
        args = [str(wcmps), "run", str(CASE), "--out", str(d / name), "--fresh"]
        for s in COMMON + sets:
            args += ["--set", s]
        subprocess.run(args, check=True, capture_output=True)
    return d


def _front(case_dir: Path, col: str, t: float) -> float:
    with open(case_dir / "series.csv") as f:
        for r in csv.DictReader(f):
            if abs(float(r["t"]) - t) < 1e-9:
                return float(r[col])
    raise AssertionError(f"no row at t = {t}")


def test_page_table_and_figure_come_from_the_runs(runs, tmp_path):
    res = flume3d.build(runs, tmp_path)
    assert res["index"].exists() and res["figures"][0].stat().st_size > 10_000
    # The 3D run's last snapshot: the section between the walls (and the renders where pyvista can draw).
    names = {p.name for p in res["figures"]}
    assert "s0_instant_l0.04_3d_section.png" in names, names
    row = next(r for r in res["table"] if r["t"] == 1.0)
    for m in ("3d", "2d-drag", "2d"):
        assert row[m] == pytest.approx(_front(runs / f"s0-instant-{m}", "front_x", 1.0), abs=1e-12)
    assert row["3d_centreline"] == pytest.approx(_front(runs / "s0-instant-3d", "front_x_centreline", 1.0), abs=1e-12)
    late = next(r for r in res["table"] if r["t"] == 20.0)
    assert late["3d"] is None, "a time the runs never reached has no front"
    page = res["index"].read_text()
    assert f"{row['3d']:.3f}" in page and f"{row['2d-drag']:.3f}" in page


def test_3d_profile_has_the_centreline_depth(runs):
    """The 3D run's profile carries h_centreline (one layer: the half width's last), which the page reads."""
    t, xs, hs, hc = flume3d.last_profile(runs / "s0-instant-3d")
    assert hc is not None and len(hc) == len(xs) and max(hc) > 0.0
    assert flume3d.last_profile(runs / "s0-instant-2d")[3] is None


def test_spacings_are_grouped_apart(runs, tmp_path):
    """A second spacing's cases (names with a suffix) get their own figure and table rows."""
    import shutil

    both = tmp_path / "both"
    shutil.copytree(runs, both)
    fine = both / "s0-instant-2d-fine"
    shutil.copytree(runs / "s0-instant-2d", fine)
    cfg = (fine / "resolved.json").read_text().replace('"spacing": 0.04', '"spacing": 0.02')
    (fine / "resolved.json").write_text(cfg)
    res = flume3d.build(both, tmp_path / "out")
    spacings = {r["l0"] for r in res["table"]}
    assert spacings == {0.04, 0.02}, spacings
    names = {p.name for p in res["figures"]}
    assert {"flume3d_s0_instant_l0.04.png", "flume3d_s0_instant_l0.02.png"} <= names, names


def test_a_folder_without_the_cases_is_refused(tmp_path):
    with pytest.raises(InputError):
        flume3d.build(tmp_path, tmp_path / "out")

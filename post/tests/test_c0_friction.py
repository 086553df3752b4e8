"""Sound-speed and side-wall friction section (issue 9): a tiny real campaign (l0 = 0.04 m, 0.5 s)
with three c0 and a case with scene.canal_width; the section's grouping and its figures, not blank."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import ROOT
from wcmps_post import c0_friction as cf
from wcmps_post import report as rep
from wcmps_post.io import read_campaign

VARIANCE_FLOOR = 4.0


def _grey_std(path: Path) -> float:
    with Image.open(path) as im:
        return float(np.asarray(im.convert("L"), dtype=float).std())


@pytest.fixture(scope="module")
def tiny(wcmps, tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("c0f")
    f = tmp / "tiny.yaml"
    f.write_text(f"""
name: tiny-c0-friction
base: {ROOT / 'cases' / 'thesis-dam-break.yaml'}
set: {{ numerics.spacing: 0.04, run.t_end: 0.5, output.interval: 0.05, output.profile_times: [0.5] }}
cases:
  c0-7: {{ set: {{ numerics.c0: 7.0 }} }}
  c0-default: {{ set: {{}} }}
  c0-28: {{ set: {{ numerics.c0: 28.0 }} }}
  wall: {{ set: {{ scene.canal_width: 0.35 }} }}
""")
    out = tmp / "tiny"
    r = subprocess.run([str(wcmps), "campaign", str(f), "--out", str(out), "-q"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


def test_groups_and_pairs(tiny):
    cases = read_campaign(tiny).cases
    groups = cf.c0_groups(cases)
    assert len(groups) == 1 and [c.name for c in groups[0]] == ["c0-7", "c0-default", "c0-28"]
    # The default c0 is 10 sqrt(g H) with the base case's fill depth H (the flume's 0.258 m).
    text = (ROOT / "cases" / "thesis-dam-break.yaml").read_text()
    h = float(re.search(r"^\s*fill_depth:\s*([0-9.eE+-]+)", text, re.M).group(1))
    assert cf.c0_of(groups[0][1]) == pytest.approx(10 * np.sqrt(9.81 * h), rel=1e-3)
    pairs = cf.wall_pairs(cases)
    assert [(a.name, b.name) for a, b in pairs] == [("c0-default", "wall")]
    r = cf.numbers(groups[0][1])
    assert 0 <= r["vol_err_max"] < 0.05 and r["dt_median"] > 0
    # The column's mean compression scales as 1/c0^2 (hydrostatic g H/(2 c0^2) plus the flow's):
    # 7 against 28 m/s is 16x; the default keeps it under 1 %.
    m = [cf.numbers(c)["rho_mean_max"] for c in groups[0]]
    assert m[0] > m[1] > m[2] and 8 < m[0] / m[2] < 32, m
    assert m[1] < cf.BOUND, m


def test_section_figures_are_produced_and_not_blank(tiny, wcmps, tmp_path):
    res = rep.build(tiny, tmp_path / "rep", wcmps=wcmps, render=False, log=lambda *a: None)
    names = {p.name for p in res["figures"]}
    mine = [n for n in names if n.startswith("c0_") or n == "side_wall_friction_fronts.png"]
    assert "side_wall_friction_fronts.png" in mine and any(n.startswith("c0_slope0") for n in mine), names
    for n in mine:
        assert _grey_std(tmp_path / "rep" / n) > VARIANCE_FLOOR, n
    text = (tmp_path / "rep" / "index.html").read_text()
    assert "Sound speed c<sub>0</sub>" in text and "Side-wall friction" in text and "reconstructed" in text
    assert not any("c0 figure" in n or "side-wall friction" in n for n in res["notes"]), res["notes"]

"""Convergence section (issue 6): Richardson/GCI on manufactured sequences, Pareto marking, and the
figures from a tiny real 3-spacing campaign (l0 = 0.04/0.03/0.02 m, 0.5 s) and a tiny water one."""

from __future__ import annotations

import html
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import ROOT
from wcmps_post import convergence as cv
from wcmps_post import report as rep
from wcmps_post.io import read_campaign

VARIANCE_FLOOR = 4.0


def _grey_std(path: Path) -> float:
    with Image.open(path) as im:
        return float(np.asarray(im.convert("L"), dtype=float).std())


# --- Richardson / GCI -----------------------------------------------------------------------------


@pytest.mark.parametrize("p_true", [1.0, 2.0, 1.5])
def test_richardson_recovers_a_known_order_with_a_constant_ratio(p_true):
    h = [0.02, 0.01, 0.005]
    f = [1.0 + 0.3 * x**p_true for x in h]
    r = cv.richardson(h, f)
    assert r["status"] == "monotone"
    assert r["p"] == pytest.approx(p_true, rel=1e-9)
    assert r["f_ext"] == pytest.approx(1.0, abs=1e-12)
    # GCI_fine = Fs |e21 / f1| / (r^p - 1), and the asymptotic-range ratio is f1/f2 ~ 1 for an exact power law.
    e21 = f[1] - f[2]
    assert r["gci"] == pytest.approx(1.25 * abs(e21 / f[2]) / (2**p_true - 1), rel=1e-9)
    assert r["asymptotic"] == pytest.approx(f[2] / f[1], rel=1e-9)


def test_richardson_with_a_non_constant_ratio_and_any_order_of_inputs():
    h = [0.005, 0.02, 0.00707]  # ratios 1.414 and 2.83 (a fixed-point iteration diverges here)
    f = [2.0 - 0.7 * x**1.7 for x in h]
    r = cv.richardson(h, f)
    assert r["status"] == "monotone"
    assert r["p"] == pytest.approx(1.7, rel=1e-6)
    assert r["f_ext"] == pytest.approx(2.0, abs=1e-9)


def test_richardson_says_oscillatory_divergent_and_converged_rather_than_printing_nonsense():
    osc = cv.richardson([0.01, 0.02, 0.04], [1.00, 1.02, 0.99])
    assert osc["status"] == "oscillatory" and math.isnan(osc["p"]) and math.isnan(osc["f_ext"])
    assert osc["band"] == pytest.approx(0.015) and osc["gci"] > 0
    assert "no order is claimed" in cv.describe(osc)
    div = cv.richardson([0.01, 0.02, 0.04], [1.00, 1.05, 1.06])  # differences grow with refinement
    assert div["status"] == "divergent" and math.isnan(div["p"])
    assert "not converging" in cv.describe(div)
    conv = cv.richardson([0.01, 0.02, 0.04], [1.0, 1.0, 1.1])
    assert conv["status"] == "converged" and conv["f_ext"] == 1.0
    bad = cv.richardson([0.01, 0.02, 0.04], [1.0, float("nan"), 1.1])
    assert bad["status"] == "invalid"
    assert cv.richardson([0.01, 0.02], [1.0, 1.1])["status"] == "invalid"


# --- Pareto front ---------------------------------------------------------------------------------


def test_pareto_front_marks_the_undominated_points():
    cost = [1, 2, 3, 4, 2.5, np.nan, 5]
    err = [0.5, 0.3, 0.3, 0.1, 0.4, 0.01, 0.1]
    m = cv.pareto_mask(cost, err)
    # 1: cheapest; 2: better than 1; 3 ties 2 on error but costs more; 4: best error; 2.5 beaten by 2;
    # NaN never; 5 ties 4 on error and costs more.
    assert m.tolist() == [True, True, False, True, False, False, False]
    assert cv.pareto_mask([], []).tolist() == []


# --- tiny real campaigns --------------------------------------------------------------------------


def _campaign(wcmps: Path, tmp: Path, name: str, text: str) -> Path:
    f = tmp / f"{name}.yaml"
    f.write_text(text)
    out = tmp / name
    r = subprocess.run([str(wcmps), "campaign", str(f), "--out", str(out), "-q"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="module")
def tiny(wcmps, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("conv")
    dam = _campaign(wcmps, tmp, "tiny", f"""
name: tiny-convergence
base: {ROOT / 'cases' / 'thesis-dam-break.yaml'}
set: {{ run.t_end: 0.5, output.interval: 0.05, output.profile_times: [0.5] }}
matrix:
  scene.gate.method: [instant, lift]
  numerics.spacing: [0.04, 0.03, 0.02]
  numerics.viscosity: [explicit, implicit]
  numerics.pressure: [weakly_compressible, semi_implicit]
exclude:
  - {{ numerics.viscosity: explicit, numerics.pressure: semi_implicit }}
""")
    water = _campaign(wcmps, tmp, "tinyw", f"""
name: tiny-water
base: {ROOT / 'cases' / 'water-dam-break.yaml'}
set: {{ run.t_end: 0.3, output.interval: 0.005, output.profile_times: [0.1] }}
matrix:
  numerics.spacing: [0.0292, 0.0219, 0.0146]
""")
    out = tmp / "report"
    res = rep.build(dam, out, wcmps=str(wcmps), render=False, log=lambda m: None, water=water)
    return dam, water, out, res


def test_convergence_figures_are_produced_and_not_blank(tiny):
    dam, water, out, res = tiny
    page = res["index"].read_text()
    want = [f"conv_{k}_slope0p0_{g}{v}.png" for k in ("fronts", "profiles", "error") for g in ("instant", "lift")
            for v in ("", "_implicit", "_semi-implicit")]
    want += ["speed_error_slope0p0.png", "implicit_vs_explicit.png", "semi_implicit_profiles.png", "water_convergence.png", "water_speed_error.png"]
    for f in want:
        assert (out / f).is_file(), f"missing {f}; notes: {res['notes']}"
        assert f in page, f"{f} not in index.html"
        assert _grey_std(out / f) > VARIANCE_FLOOR, f"{f} looks blank"
    assert not [n for n in res["notes"] if "convergence" in n or "failed" in n], res["notes"]
    assert "Convergence in the particle spacing" in page
    assert "Martin &amp; Moyce" in page and "Pareto" in page
    # Every Richardson row says what it found in words.
    assert any(w in page for w in ("monotone, p =", "oscillatory", "not converging", "converged"))
    # How the depths are counted is said, in the section's intro and the schemes' profiles.
    from wcmps_post.profiles import COUNTED

    assert page.count(html.escape(COUNTED, quote=False)) == 2


def test_groups_and_costs_from_the_tiny_campaign(tiny, wcmps):
    dam, water, _, _ = tiny
    cases = read_campaign(dam).cases
    gs = cv.groups(cases)
    assert set(gs) == {(0.0, g, v) for g in ("instant", "lift") for v in ("explicit", "implicit", "semi-implicit")}
    cs = gs[(0.0, "instant", "explicit")]
    assert [c.spacing for c in cs] == [0.04, 0.03, 0.02]
    st = cv.study(cs, wcmps)
    assert st["times"] == [0.5]
    wall, ps = cv.cost_at(cs[-1], 0.5)
    assert wall > 0 and ps > 0
    # Costs grow as l0 falls (particle-steps exactly, wall time nearly).
    assert [r["ps"] for r in st["rows"]] == sorted(r["ps"] for r in st["rows"])
    # Implicit against explicit: one pair per gate and spacing; implicit never takes more steps,
    # and fewer where the viscous limit binds (l0 = 0.02 m: dt_viscous = 0.125 l0^2/nu = 2.03e-4 s
    # against the acoustic 0.2 l0/c0 = 2.51e-4 s with H = 0.258 m, c0 = 15.9 m/s, so about 0.81 of
    # the explicit steps; at 0.04 m both are acoustic); it records its CG iterations; the fronts
    # agree within 2 %.
    rows = [cv.scheme_row(ex, im) for ex, im in cv.scheme_pairs(cases)]
    assert len(rows) == 12 and {r["scheme"] for r in rows} == {"implicit", "semi-implicit"}
    for r in rows:
        assert r["steps_im"] <= r["steps_ex"] and r["cg"] > 0 and r["diff_max"] < 0.02, r
        if r["scheme"] == "implicit":
            assert r["l0"] > 0.02 or r["steps_im"] < 0.9 * r["steps_ex"], r
        else:
            # No sound speed: the flow sets dt, over 10x the explicit one (0.2 l0/|u| with
            # |u| < 1 m/s, or the body-force limit 0.1 sqrt(l0/g), against 0.2 l0/c0, c0 = 15.9 m/s),
            # and the PPE iterations are recorded.
            assert r["steps_im"] < 0.1 * r["steps_ex"] and r["ppe"] > 0, r
    wcases = read_campaign(water).cases
    assert cv.has_water(wcases) and not cv.has_study(wcases)


def test_a_water_campaign_alone_gives_its_martin_moyce_page(tiny, wcmps, tmp_path):
    _, water, _, _ = tiny
    res = rep.build(water, tmp_path, wcmps=str(wcmps), render=False, log=lambda m: None)
    page = res["index"].read_text()
    for f in ("water_convergence.png", "water_speed_error.png"):
        assert (tmp_path / f).is_file() and f in page
        assert _grey_std(tmp_path / f) > VARIANCE_FLOOR
    assert "RMS error" in page and "Observed order of Z" in page


def test_shifted_difference_ignores_a_jump_one_sample_apart():
    t = np.arange(10.0)
    xe = np.where(t < 5, 1.0, 2.0)
    xi = np.where(t < 6, 1.0, 2.0)  # the same jump, one sample later
    raw = np.abs(xi - xe) / xe
    assert raw.max() == pytest.approx(0.5)
    assert cv.shifted_difference(xe, xi).max() == 0.0
    # A real offset stays: 1 % everywhere.
    assert cv.shifted_difference(xe, 1.01 * xe).max() == pytest.approx(0.01)

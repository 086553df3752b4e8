"""The report on a smoke campaign: every figure made, none blank, fronts as the solver's, clear errors."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import CASES, has_snapshots
from wcmps_post import analysis
from wcmps_post.io import InputError, read_campaign, read_case, read_particles_csv, read_snapshot

NAMES = [f"slope{s}-{g}" for s, g, _ in CASES]
#: Standard deviation of grey levels (0-255) below which an image counts as blank.
VARIANCE_FLOOR = 4.0


def _expected(smoke: Path):
    figs = [f"setup_{n}.png" for n in NAMES]
    figs += ["profiles_slope0p0.png", "profiles_slope12p0.png", "front_slope0p0.png", "front_slope12p0.png",
             "fronts_all_slopes.png"]
    return figs


def _render_expected():
    return [f"flow_{n}_{f}.png" for n in NAMES for f in ("pressure", "speed")] + [f"anim_{n}.gif" for n in NAMES]


def _grey_std(path: Path) -> float:
    with Image.open(path) as im:
        frames = []
        for k in range(getattr(im, "n_frames", 1)):
            im.seek(k)
            frames.append(float(np.asarray(im.convert("L"), dtype=float).std()))
    return min(frames)


def test_every_figure_is_produced_and_in_the_page(report, smoke):
    out = report["index"].parent
    page = report["index"].read_text()
    for f in _expected(smoke):
        assert (out / f).is_file(), f"missing figure {f}"
        assert f in page, f"{f} not in index.html"
    assert "reconstructed" in page
    assert "No measured fronts" in page  # three of the four cases name none
    assert "Measured fronts overlaid for: slope0-instant" in page
    assert "rms relative error" in page and "over 3 measured point(s)" in page
    assert "Regimes observed" in page


def test_renders_and_animations_from_snapshots(report, smoke):
    # Every run of the smoke campaign asks for snapshots: none is a failure, not a skip.
    assert has_snapshots(smoke / NAMES[0]), "the solver wrote no VTK snapshots (snapshots.pvd)"
    out = report["index"].parent
    page = report["index"].read_text()
    for f in _render_expected():
        assert (out / f).is_file(), f"missing render {f}"
        assert f in page
    with Image.open(out / f"anim_{NAMES[0]}.gif") as im:
        assert im.n_frames >= 5


def test_images_are_not_blank(report):
    assert report["figures"], "no figures"
    for p in report["figures"]:
        s = _grey_std(p)
        assert s > VARIANCE_FLOOR, f"{p.name} looks blank (grey std {s:.2f})"


def test_particle_front_extraction_agrees_with_the_solver(smoke):
    compared = 0
    for n in NAMES:
        c = read_case(smoke / n)
        gap = c.re_pnd
        # The end state, from the solver's particle dump (WCMPS_DUMP=1), where it writes one.
        if (smoke / n / "particles.csv").is_file():
            d = read_particles_csv(smoke / n / "particles.csv")
            xf = analysis.front_from_particles(d["x"], d["y"], d["kind"], c.spacing, gap)
            assert abs(xf - c.series["front_x_particle"][-1]) < 1e-6, (n, xf, c.series["front_x_particle"][-1])
            compared += 1
        # Every snapshot that falls on a series row.
        for s in c.snapshots:
            k = int(np.argmin(abs(c.series["t"] - s.t)))
            if abs(c.series["t"][k] - s.t) > 1e-9:
                continue
            d = read_snapshot(s.path)
            xf = analysis.front_from_particles(d["x"], d["y"], d["kind"], c.spacing, gap)
            assert abs(xf - c.series["front_x_particle"][k]) < 1e-5, (n, s.t, xf, c.series["front_x_particle"][k])
            compared += 1
    assert compared >= len(NAMES), "neither snapshots nor particle dumps to extract fronts from"


def test_analytic_fronts_come_from_the_crate_and_match_physics_md(smoke, wcmps):
    c = read_case(smoke / "slope12-instant")
    t = np.array([1.0, 5.0, 20.0])
    got = analysis.analytic_fronts(c, t, wcmps)
    g, a = 9.81, math.radians(12)
    q, nu, H, L, mu, rho = c.q, c.nu, c.fill_depth, c.reservoir_length, c.mu, c.rho
    hupp = 1.41124 * (g * q**3 * t / (3 * nu)) ** 0.2
    hinc = (9 * q * q * g * math.sin(a) * t / (4 * nu)) ** (1 / 3)
    th = rho * g * H**3 * math.cos(a) * t / (12 * mu * L * L)
    lh = L * math.tan(a) / H
    deb = L * ((27 / 4 * lh * (2 - lh) ** 2 * th) ** (1 / 3) + ((2 - lh) / (16 * lh * th)) ** (1 / 3) / (2 * lh) * (math.log(4) - 1))
    np.testing.assert_allclose(got["huppert"], hupp, rtol=1e-8)
    np.testing.assert_allclose(got["huppert_inclined"], hinc, rtol=1e-8)
    np.testing.assert_allclose(got["debiane_inclined"], deb, rtol=1e-8)


def test_table_rows(report):
    rows = {r["case"]: r for r in report["rows"]}
    assert set(rows) == set(NAMES)
    for r in rows.values():
        assert math.isnan(r["x5"])  # the runs end at 0.6 s
        assert r["wall_s"] >= 0 and r["psps"] > 0


def test_missing_campaign_gives_a_clear_message(tmp_path):
    with pytest.raises(InputError, match="campaign folder not found"):
        read_campaign(tmp_path / "nope")
    with pytest.raises(InputError, match="no campaign here"):
        read_campaign(tmp_path)


def test_broken_inputs_give_clear_messages(smoke, tmp_path):
    src = smoke / NAMES[0]
    bad = tmp_path / "bad"
    shutil.copytree(src, bad)
    lines = (bad / "series.csv").read_text().splitlines()
    (bad / "series.csv").write_text("\n".join(lines[:3] + [lines[3][:20]]) + "\n")
    with pytest.raises(InputError, match=r"series.csv is broken: data line 3 has"):
        read_case(bad)
    (bad / "series.csv").write_text("t,dt\n0,0\n")
    with pytest.raises(InputError, match=r"missing column\(s\) front_x, fluid_volume"):
        read_case(bad)
    shutil.copy(src / "series.csv", bad / "series.csv")
    (bad / "resolved.json").write_text("{ not json")
    with pytest.raises(InputError, match="resolved.json is broken"):
        read_case(bad)
    (bad / "resolved.json").unlink()
    with pytest.raises(InputError, match="resolved.json not found"):
        read_case(bad)


def test_command_line_reports_errors_with_exit_code_2(tmp_path):
    r = subprocess.run([sys.executable, "-m", "wcmps_post", "report", str(tmp_path / "missing"), "--out",
                        str(tmp_path / "r")], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.startswith("error: ") and "campaign folder not found" in r.stderr
    assert "Traceback" not in r.stderr


# --- what the report states comes from the cases, and holds ---------------------------------------


def _case(slope, H, L=0.51, name=None, **scene):
    """A case from its resolved parameters only (no run): series empty, so q is L (H − (L/2) tan α)."""
    from wcmps_post.io import Case

    return Case(name=name or f"s{slope}", dir=Path("."), series={},
                resolved={"scene": {"slope_deg": slope, "reservoir_length": L, "fill_depth": H,
                                    "reconstructed_geometry": True, **scene},
                          "fluid": {"density": 1420.0, "viscosity": 350.0}, "numerics": {"spacing": 0.01}})


def test_the_banner_takes_L_and_q_from_the_cases(report, smoke):
    from wcmps_post.convergence.group_figures import scheme_words
    from wcmps_post.report import geometry_banner

    page = report["index"].read_text()
    cases = read_campaign(smoke).cases
    q = sum(c.q_resolved for c in cases) / len(cases)
    assert "L = 0.51 m" in page and f"{q:.4f} m²" in page
    assert "L = 0.5 m" not in page and "q = 0.1 m²" not in page  # the superseded reconstruction
    # The scheme and the fluid, from the cases too (the report said "WC-MPS dam-breaks of glucose syrup").
    assert f"2D dam-breaks ({scheme_words(cases[0].scheme)}) of a fluid of ρ = 1420 kg/m³ and μ = 350 Pa·s" in page
    # The study's reconstruction: L = 0.51 m and q = 0.1316 m² for every slope.
    study = [_case(s, H) for s, H in ((0, 0.258), (6, 0.285), (12, 0.312), (18, 0.341), (24, 0.372))]
    b = geometry_banner(study)
    assert "L = 0.51 m" in b and "the same fluid area" in b and "= 0.1316 m² for every slope" in b
    assert "24°: 0.372 m" in b
    # Other cases, other figures; areas that differ are not called the same.
    b = geometry_banner([_case(0, 0.3, L=0.6), _case(12, 0.25, L=0.6, canal_width=0.35)])
    assert "L = 0.6 m" in b and "the same" not in b and "0°: 0.1800 m²" in b and "W = 0.35 m" in b
    assert geometry_banner([_case(0, 0.3, reconstructed_geometry=False)]) == ""


def test_the_inclined_front_starts_where_it_applies(wcmps):
    # physics.md §3.4: at 6° the formula's front falls from 1.7 m at 0.1 s to 1.2 m at 1 s.
    c6 = _case(6, 0.285)
    full = analysis.analytic_fronts(c6, [0.1, 1.0], wcmps, ["debiane_inclined"])["debiane_inclined"]
    assert full[0] > 1.6 and full[1] < 1.25
    for slope, H, want in ((6, 0.285, 2.051), (24, 0.372, 0.237)):
        c = _case(slope, H)
        ts, why = analysis.debiane_inclined_start(c)
        assert abs(ts - want) < 2e-3 and why == analysis.SHOCK_AT_DEPTH, (slope, ts, why)
        tt = np.geomspace(0.05, 30, 300)
        (t, x), = [v for k, v in analysis.applicable_fronts(c, tt, wcmps)[0].items() if k == "debiane_inclined"]
        assert t[0] == ts and (t >= ts).all(), "drawn before its start"
        assert (np.diff(x) > 0).all(), "the drawn front runs backwards"
        np.testing.assert_allclose(analysis.debiane_inclined_shock_height(c, ts), 1.0, rtol=1e-12)
        # The crate's own curve agrees that the shock's height is H there: its head correction,
        # x_f − x_Fk (x_Fk is Huppert 1982b with q = L (H − (L/2) tan α), derived by the binary),
        # is L (ĥ_Fk/(2L̂))(ln 4 − 1) with ĥ_Fk = 1.
        r = subprocess.run([str(wcmps), "analytic", "front", "--law", "huppert-inclined,debiane-inclined",
                            "--slope-deg", str(slope), "--H", str(H), "--L", "0.51", "--mu", "350", "--rho", "1420",
                            "--t", repr(ts)], capture_output=True, text=True, check=True)
        xk, xf = (float(v) for v in r.stdout.splitlines()[1].split(",")[1:])
        lh = 0.51 * math.tan(math.radians(slope)) / H
        np.testing.assert_allclose(xf - xk, 0.51 * analysis.HEAD / lh, rtol=1e-6)
    # Gentle slopes: the formula's front still falls after ĥ_Fk = 1; it starts at its minimum.
    c2 = _case(2, 0.267)
    ts, why = analysis.debiane_inclined_start(c2)
    assert why != analysis.SHOCK_AT_DEPTH and analysis.debiane_inclined_shock_height(c2, ts) < 1
    x = analysis.analytic_fronts(c2, [0.99 * ts, ts, 1.01 * ts], wcmps, ["debiane_inclined"])["debiane_inclined"]
    assert x[1] <= x[0] and x[1] <= x[2]
    assert math.isnan(analysis.debiane_inclined_start(_case(0, 0.258))[0])
    assert math.isnan(analysis.debiane_inclined_start(_case(40, 0.3))[0])  # L̂ > 1: the back wall is dry


def test_the_front_caption_says_where_the_inclined_front_starts(report):
    page = report["index"].read_text()
    # The smoke runs end at 0.6 s, before the 12° front applies (about 1.1 s).
    assert "Debiane (2000) / Hunt (1994) applies only from t = 1.1" in page
    assert "after these runs end: it is not drawn" in page and "is drawn only from" not in page


def test_the_missing_measured_fronts_are_said_once(report):
    from wcmps_post.report import measured_fronts_note

    page = report["index"].read_text()
    assert page.count("scene.measured_fronts names none") == 1  # three of the four cases name none
    assert "No measured fronts</b> for 3 of 4 case(s)" in page
    cases = [_case(0, 0.258, name=n) for n in ("a", "b", "c")] + [_case(6, 0.285, name="d", measured_fronts="nope.csv")]
    note = measured_fronts_note(cases, None)
    assert note.count("names none") == 1 and "a, b, c: scene.measured_fronts names none" in note
    assert "d: scene.measured_fronts names nope.csv, which was not found" in note
    assert measured_fronts_note(cases[:3], None).count("all of them") == 1


def test_the_depth_profiles_say_how_they_count(report):
    page = report["index"].read_text()
    assert "The depth counts the fluid that rests on the bed" in page
    assert "of the fluid resting on the bed." in page


def test_the_gate_methods_named_are_the_cases(report):
    from wcmps_post.report import _gates

    page = report["index"].read_text()
    assert "both gate methods" not in page and page.count("gate methods instant and lift") == 2
    assert _gates([_case(0, 0.258, gate={"method": "lift"})]) == " lift"

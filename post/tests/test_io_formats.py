"""The run's files open in the usual tools: h5py reads case.h5, pyvista loads a snapshot .vtu with
its named arrays and the .pvd collection (issue 3)."""

import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "water-dam-break.yaml"
SETS = [
    "numerics.spacing=0.0146",
    "run.t_end=0.05",
    "output.interval=0.01",
    "output.profile_times=[0.0,0.04]",
    "output.snapshot_every=0.025",
    "output.checkpoint_every=0.02",
]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory, wcmps):
    # The binary from conftest's `wcmps` fixture ($WCMPS_BIN, else built when missing): never
    # skipped for want of it.
    out = tmp_path_factory.mktemp("run")
    cmd = [str(wcmps), "run", str(CASE), "--out", str(out), "-q"]
    for s in SETS:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, cwd=ROOT, timeout=300)
    return out


def test_h5py_reads_case_h5(run_dir):
    import h5py

    with h5py.File(run_dir / "case.h5", "r") as f:
        assert f.attrs["wcmps_version"]
        assert "water_column" in str(f.attrs["case_text"])
        assert len(str(f.attrs["config_hash"])) == 16
        assert f.attrs["l0"] == pytest.approx(0.0146)
        assert f.attrs["c0_units"] == "m/s"
        for name in ("c0", "n0_pnd", "lambda", "re_pnd", "dt_viscous", "dt_acoustic_rest"):
            assert name in f.attrs and f"{name}_units" in f.attrs
        header = (run_dir / "series.csv").read_text().splitlines()[0].split(",")
        assert list(f["series"].keys()) == sorted(header)
        rows = np.genfromtxt(run_dir / "series.csv", delimiter=",", names=True, dtype=None, encoding="ascii")
        for col in header:
            ds = f["series"][col]
            assert "units" in ds.attrs, col
            assert ds.shape == (len(rows),), col
        np.testing.assert_allclose(f["series/t"][:], rows["t"], rtol=1e-8)
        np.testing.assert_array_equal(f["series/steps"][:], rows["steps"])
        assert f["series/dt_limit"][0].decode() in ("acoustic", "viscous", "force", "cap")
        assert f["series/t"].attrs["units"] == "s"
        prof = f["profiles"]
        np.testing.assert_allclose(prof["t"][:], [0.0, 0.04])
        assert prof["h"].shape == (2, prof["x"].shape[0])
        assert prof["h"].attrs["units"] == "m"
        assert prof["h"][0].max() == pytest.approx(0.292, rel=0.1)


def test_pyvista_loads_snapshots(run_dir):
    import pyvista as pv

    vtus = sorted((run_dir / "snapshots").glob("step_*.vtu"))
    assert len(vtus) == 3  # t = 0, 0.025, 0.05
    mesh = pv.read(vtus[-1])
    for name in ("pressure", "velocity", "number_density_ratio", "kind", "id", "free_surface"):
        assert name in mesh.point_data, name
    assert mesh.point_data["velocity"].shape == (mesh.n_points, 3)
    assert np.all(mesh.points[:, 2] == 0.0)
    assert mesh.n_cells == mesh.n_points
    kinds = set(np.unique(mesh.point_data["kind"]))
    assert 0 in kinds and 1 in kinds  # fluid and wall
    assert len(np.unique(mesh.point_data["id"])) == mesh.n_points
    series = pv.get_reader(str(run_dir / "snapshots.pvd"))
    np.testing.assert_allclose(series.time_values, [0.0, 0.025, 0.05])

//! Fluid that goes over the top of a wall leaves the simulation and is counted (issue 17). (That
//! fluid crossing a wall below its top still stops the run is the unit test in
//! src/mps/pressure/mod.rs.)
//!
//! The scene: water released on a 24° bed towards an end wall 0.12 m high, with more water than
//! the wedge behind that wall can hold at rest (0.0112 m² against about 0.0032 m² below the
//! wall's top), so part of it must go over.

mod common;
use common::OVERTOP;
use std::path::{Path, PathBuf};
use std::process::Command;

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/thesis-dam-break.yaml");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wcmps-outflow-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(out: &Path, sets: &[&str]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wcmps"));
    c.env("WCMPS_DUMP", "1")
        .args(["run", CASE, "-q", "--out"])
        .arg(out);
    for s in sets {
        c.args(["--set", s]);
    }
    c.output().expect("runs")
}

/// Column `name` of `series.csv` as numbers.
fn column(dir: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    let mut lines = text.lines();
    let k = lines
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn water_over_the_end_wall_leaves_counted_and_the_run_finishes() {
    check_overtop("2D", &OVERTOP, 1e-4, 0.1);
}

/// The same scene in 3D across 3 spacings (0.03 m) between free-slip side walls: a particle's
/// volume per unit width is l0³/W. The flow is not the 2D one (the water splashes across the
/// three layers), and by 1 s less of it has gone over: 16 of 336 particles (4.8 %) against 16 of
/// 112 (14 %) in 2D; the bookkeeping is what this checks, so it asks only that some went over.
#[test]
fn water_over_the_end_wall_leaves_counted_in_3d() {
    let mut sets = OVERTOP.to_vec();
    sets.extend([
        "scene.dimensions=3",
        "scene.canal_width=0.03",
        "scene.side_walls=free_slip",
        "numerics.wall=free_slip",
    ]);
    check_overtop("3D", &sets, 1e-6 / 0.03, 0.01);
}

/// Runs the overtopping scene with `sets` and checks the bookkeeping of the fluid that leaves:
/// every particle in the flow or counted out, `outflow_volume` = `per` (m² per unit width) per
/// particle out, at least the fraction `least` of the fluid out, and those particles in the dump
/// as kind 6.
fn check_overtop(name: &str, sets: &[&str], per: f64, least: f64) {
    let d = tmp(&format!("overtop-{name}"));
    let o = run(&d, sets);
    assert!(
        o.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let fluid = column(&d, "fluid_particles");
    let out = column(&d, "particles_out");
    let vol = column(&d, "outflow_volume");
    let n0 = fluid[0];
    assert_eq!(out[0], 0.0);
    let last = *out.last().unwrap();
    // Exact bookkeeping: every particle is either in the flow or counted out.
    for (f, o) in fluid.iter().zip(&out) {
        assert_eq!(f + o, n0, "{name}: fluid {f} + out {o} != {n0}");
    }
    for (o, v) in out.iter().zip(&vol) {
        assert!(
            // series.csv prints 13 decimals.
            (v - o * per).abs() < 1e-9 * per.max(o * per),
            "{name}: outflow volume {v} for {o} particles"
        );
    }
    // More than the wedge behind the wall can hold at rest must go over: in 2D at least a tenth
    // by 1 s.
    assert!(
        last >= least * n0,
        "{name}: only {last} of {n0} particles went over the wall"
    );
    assert!(
        out.windows(2).all(|w| w[1] >= w[0]),
        "{name}: outflow count decreased"
    );
    // The particles that left are in the dump as kind 6, beyond the end wall and above its top.
    let dump = std::fs::read_to_string(d.join("particles.csv")).unwrap();
    let header: Vec<&str> = dump.lines().next().unwrap().split(',').collect();
    let kind = header.iter().position(|&c| c == "kind").unwrap_or(1);
    let gone = dump
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(kind).and_then(|v| v.parse::<f64>().ok()) == Some(6.0))
        .count();
    assert_eq!(gone as f64, last, "{name}");
    let _ = std::fs::remove_dir_all(&d);
}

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
    let d = tmp("overtop");
    let o = run(&d, &OVERTOP);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fluid = column(&d, "fluid_particles");
    let out = column(&d, "particles_out");
    let vol = column(&d, "outflow_volume");
    let n0 = fluid[0];
    assert_eq!(out[0], 0.0);
    let last = *out.last().unwrap();
    // Exact bookkeeping: every particle is either in the flow or counted out.
    for (f, o) in fluid.iter().zip(&out) {
        assert_eq!(f + o, n0, "fluid {f} + out {o} != {n0}");
    }
    for (o, v) in out.iter().zip(&vol) {
        assert!(
            (v - o * 1e-4).abs() < 1e-15,
            "outflow volume {v} for {o} particles"
        );
    }
    // More than the wedge behind the wall can hold at rest must go over: at least a tenth here.
    assert!(
        last >= 0.1 * n0,
        "only {last} of {n0} particles went over the wall"
    );
    assert!(
        out.windows(2).all(|w| w[1] >= w[0]),
        "outflow count decreased"
    );
    // The particles that left are in the dump as kind 6, beyond the end wall and above its top.
    let dump = std::fs::read_to_string(d.join("particles.csv")).unwrap();
    let gone: Vec<Vec<f64>> = dump
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .filter(|r: &Vec<f64>| r[1] == 6.0)
        .collect();
    assert_eq!(gone.len() as f64, last);
    let _ = std::fs::remove_dir_all(&d);
}

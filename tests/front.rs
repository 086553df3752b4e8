//! The continuous front and the smoothed depth (src/analysis/front.rs) on states with known
//! answers: lattice columns sampled from Huppert's similarity profile and from a step.
//!
//! Sampling: columns [j l0, (j+1) l0) hold particles at x = (j + ½) l0, y = (k + ½) l0; the count
//! of column j is round(A(j l0)/l0²) − round(A((j+1) l0)/l0²), with A(x) the exact area ahead of
//! x, so the sampled area ahead of every column boundary is exact to half a particle.

mod common;

use wcmps::analysis::front::{front, smoothed_depth, smoothed_profile};
use wcmps::analysis::front_x;
use wcmps::state::{Kind, ParticleSet, State};

/// A state of fluid particles at (x, y), m.
fn state(pts: &[(f64, f64)]) -> State {
    let mut set = ParticleSet::default();
    for &(x, y) in pts {
        set.fluid(x, y);
    }
    let n = pts.len();
    set.into_state(vec![0.0; n], 1.0)
}

/// Area ahead of x, m², of Huppert's h = H (1 − (x/x_f)²)^(1/3); with 1 − x/x_f = t³ the
/// integrand 3 x_f H t³ (2 − t³)^(1/3) is smooth (Simpson's rule, 2000 intervals).
fn huppert_area_ahead(x: f64, xf: f64, h: f64) -> f64 {
    if x >= xf {
        return 0.0;
    }
    let t1 = (1.0 - x.max(0.0) / xf).cbrt();
    let n = 2000;
    let f = |t: f64| 3.0 * xf * h * t.powi(3) * (2.0 - t.powi(3)).cbrt();
    let dt = t1 / n as f64;
    let mut sum = f(0.0) + f(t1);
    for k in 1..n {
        sum += f(k as f64 * dt) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * dt / 3.0
}

/// Area ahead of x of a step of depth H ending at x_f.
fn step_area_ahead(x: f64, xf: f64, h: f64) -> f64 {
    h * (xf - x.max(0.0)).max(0.0)
}

/// Lattice columns of spacing l0 from x = 0 whose counts follow the area ahead (module doc).
fn sample(l0: f64, xf: f64, area_ahead: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let count = |x: f64| (area_ahead(x) / (l0 * l0)).round() as i64;
    let mut pts = Vec::new();
    for j in 0..=((xf / l0) as usize + 1) {
        let x0 = j as f64 * l0;
        for k in 0..(count(x0) - count(x0 + l0)).max(0) {
            pts.push((x0 + 0.5 * l0, (k as f64 + 0.5) * l0));
        }
    }
    pts
}

fn huppert(l0: f64, xf: f64, h: f64) -> Vec<(f64, f64)> {
    sample(l0, xf, |x| huppert_area_ahead(x, xf, h))
}

fn step(l0: f64, xf: f64, h: f64) -> Vec<(f64, f64)> {
    sample(l0, xf, |x| step_area_ahead(x, xf, h))
}

/// Largest |front − x_f| / l0 over seven sub-spacing offsets of x_f = 1 m.
fn worst_error(l0: f64, make: impl Fn(f64, f64) -> Vec<(f64, f64)>) -> f64 {
    (0..7)
        .map(|k| {
            let xf = 1.0 + k as f64 / 7.0 * l0;
            ((front(&state(&make(l0, xf)), l0) - xf) / l0).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn uniform_layer_has_an_exact_flat_depth() {
    let l0 = 0.01;
    let pts: Vec<(f64, f64)> = (0..100)
        .flat_map(|j| (0..3).map(move |k| ((j as f64 + 0.5) * l0, (k as f64 + 0.5) * l0)))
        .collect();
    let s = state(&pts);
    for k in 0..200 {
        let x = 0.2 + k as f64 * 0.003;
        assert!(
            (smoothed_depth(&s, l0, x) - 3.0 * l0).abs() < 1e-14,
            "x = {x}"
        );
    }
    let (xc, h) = smoothed_profile(&s, l0, 0.05, 1.0);
    assert_eq!(xc.len(), 20);
    for (x, h) in xc.iter().zip(&h).filter(|(x, _)| **x > 0.03 && **x < 0.97) {
        assert!((h - 0.03).abs() < 1e-14, "x = {x}, h = {h}");
    }
    // The front of a three-row step ending at 1 m (the columns' smoothed end differs from a
    // smoothed step by a little: 0.02 l0).
    assert!((front(&s, l0) - 1.0).abs() < 0.05 * l0);
}

/// `worst_error` below 0.2 l0 at l0 = 0.01 and 0.02 m.
fn within_a_fifth_at_two_spacings(make: impl Fn(f64, f64) -> Vec<(f64, f64)>) {
    for l0 in [0.01, 0.02] {
        let e = worst_error(l0, &make);
        assert!(e < 0.2, "l0 = {l0}: worst error {e} l0");
    }
}

#[test]
fn huppert_profile_at_two_spacings() {
    within_a_fifth_at_two_spacings(|l0, xf| huppert(l0, xf, 0.2));
}

#[test]
fn shallower_huppert_profile() {
    // H = 0.1 m: 10 rows at the back wall at l0 = 0.01 m, 5 at 0.02 m.
    within_a_fifth_at_two_spacings(|l0, xf| huppert(l0, xf, 0.1));
}

#[test]
fn step_nose_at_two_spacings() {
    within_a_fifth_at_two_spacings(|l0, xf| step(l0, xf, 0.1));
}

#[test]
fn thin_step_three_rows() {
    let e = worst_error(0.01, |l0, xf| step(l0, xf, 0.03));
    assert!(e < 0.2, "worst error {e} l0");
}

#[test]
fn shifting_the_state_shifts_the_front() {
    let l0 = 0.01;
    for pts in [huppert(l0, 1.0, 0.2), step(l0, 1.0, 0.05)] {
        let f0 = front(&state(&pts), l0);
        for frac in [0.1, 0.37, 0.73, 2.5] {
            let d = frac * l0;
            let moved: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x + d, y)).collect();
            let f1 = front(&state(&moved), l0);
            assert!(
                (f1 - f0 - d).abs() < 1e-9,
                "shift {frac} l0: {}",
                f1 - f0 - d
            );
        }
    }
}

#[test]
fn lone_particle_ahead_changes_nothing() {
    let l0 = 0.01;
    let pts = huppert(l0, 1.0, 0.2);
    let f0 = front(&state(&pts), l0);
    let x_last = pts.iter().map(|p| p.0).fold(f64::MIN, f64::max);
    for (dx, y) in [(2.5, 0.5), (5.0, 0.5), (40.0, 3.5)] {
        let mut more = pts.clone();
        more.push((x_last + dx * l0, y * l0));
        assert_eq!(front(&state(&more), l0), f0, "particle {dx} l0 ahead");
    }
}

#[test]
fn gap_in_the_near_bed_layer_changes_nothing() {
    let l0 = 0.01;
    let pts = huppert(l0, 1.0, 0.2);
    let s0 = state(&pts);
    let f0 = front(&s0, l0);
    // No particle within three rows of the bed over 4 l0, 30 l0 behind the nose: the old front
    // stops there, the new one does not see it.
    let gap = |x: f64, y: f64| (x - (0.7 - 2.0 * l0)).abs() < 2.0 * l0 && y < 3.0 * l0;
    let holed: Vec<(f64, f64)> = pts.iter().copied().filter(|p| !gap(p.0, p.1)).collect();
    assert!(holed.len() < pts.len());
    let s1 = state(&holed);
    assert_eq!(front(&s1, l0), f0);
    assert!(front_x(&s1, l0, 3.1 * l0) < 0.7);
    assert!(front_x(&s0, l0, 3.1 * l0) > 0.99);
    // One bed particle missing 6 l0 behind the nose moves it by little.
    let near: Vec<(f64, f64)> = pts
        .iter()
        .copied()
        .filter(|p| !((p.0 - (0.94 + 0.5 * l0)).abs() < 0.1 * l0 && p.1 < l0))
        .collect();
    assert_eq!(near.len(), pts.len() - 1);
    let d = (front(&state(&near), l0) - f0).abs() / l0;
    assert!(d < 0.1, "moved by {d} l0");
}

#[test]
fn no_fluid_gives_nan() {
    assert!(front(&state(&[]), 0.01).is_nan());
    let mut set = ParticleSet::default();
    set.push(0.5, -0.005, (0.0, 0.0), Kind::Wall, (0.0, 1.0), 0.005, 0);
    let s = set.into_state(vec![0.0], 1.0);
    assert!(front(&s, 0.01).is_nan());
    assert_eq!(smoothed_depth(&s, 0.01, 0.5), 0.0);
}

#[test]
fn front_moves_continuously_with_the_nose() {
    // Push the last column forward in steps of l0/20: the front never jumps.
    let l0 = 0.01;
    let pts = huppert(l0, 1.0, 0.2);
    let x_last = pts.iter().map(|p| p.0).fold(f64::MIN, f64::max);
    let mut prev = front(&state(&pts), l0);
    for k in 1..=20 {
        let d = k as f64 * 0.05 * l0;
        let moved: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(x, y)| (if x == x_last { x + d } else { x }, y))
            .collect();
        let f = front(&state(&moved), l0);
        assert!(
            (f - prev).abs() < 0.05 * l0,
            "step {k}: {} l0",
            (f - prev) / l0
        );
        prev = f;
    }
}

/// Prints the worst errors over seven offsets (quoted in the module doc), and the cost.
#[test]
#[ignore = "a measurement, not a check: prints the error table quoted in src/analysis/front.rs (cargo test --test front print_errors -- --ignored --nocapture)"]
fn print_errors() {
    // The measured errors quoted in the module doc.
    for l0 in [0.01, 0.02] {
        for (name, h, hup) in [
            ("hup", 0.2, true),
            ("hup", 0.1, true),
            ("hup", 0.05, true),
            ("step", 0.1, false),
            ("step", 0.05, false),
            ("step", 0.03, false),
            ("step", 0.02, false),
        ] {
            let errs: Vec<f64> = (0..7)
                .map(|k| {
                    let xf = 1.0 + k as f64 / 7.0 * l0;
                    let pts = if hup {
                        huppert(l0, xf, h)
                    } else {
                        step(l0, xf, h)
                    };
                    (front(&state(&pts), l0) - xf) / l0
                })
                .collect();
            let mn = errs.iter().cloned().fold(f64::MAX, f64::min);
            let mx = errs.iter().cloned().fold(f64::MIN, f64::max);
            println!("l0={l0} {name} H={h}: {mn:+.3} .. {mx:+.3}");
        }
    }
    let l0 = 0.01;
    let pts: Vec<(f64, f64)> = (0..100)
        .flat_map(|j| (0..3).map(move |k| ((j as f64 + 0.5) * l0, (k as f64 + 0.5) * l0)))
        .collect();
    println!("uniform {}", (front(&state(&pts), l0) - 1.0) / l0);
    let s = state(&huppert(0.005, 1.0, 0.2));
    let t = std::time::Instant::now();
    let f = front(&s, 0.005);
    println!("N={} time {:?} {f}", s.len(), t.elapsed());
}

/// The old and new fronts of the shipped dam-break to 5 s (spacing `FRONT_L0`, default
/// 0.02 m, every `FRONT_DT`, default 0.25 s). Run with `--ignored --nocapture`.
#[test]
#[ignore = "a measurement, not a check: old and new fronts of a real run over time (FRONT_L0=0.01 FRONT_DT=0.02 cargo test --test front real_run_fronts -- --ignored --nocapture)"]
fn real_run_fronts() {
    let env = |k: &str, d: f64| std::env::var(k).map_or(d, |v| v.parse().unwrap());
    let (l0, every) = (env("FRONT_L0", 0.02), env("FRONT_DT", 0.25));
    let set = format!("numerics.spacing={l0}");
    let mut sim = common::sim("thesis-dam-break.yaml", &[&set]);
    println!("l0 = {l0}: t, front_x_particle, front_x (m)");
    common::run_sampling(&mut sim, 5.0, every, |s| {
        let p = &s.params;
        let old = front_x(&s.state, p.l0, p.re_pnd);
        let new = front(&s.state, p.l0);
        println!("{:5.2} {old:.4} {new:.4}", s.state.t);
    });
}

/// The 3D profile's centreline depth (`h_centreline` of profiles/h_t*.csv): the still water tank
/// of cases/hydrostatic-3d.yaml (20 rows of l0 = 0.01 m, 10 layers across) under `extrapolated`
/// (which holds it at rest) after one output interval: away from the end walls both the width's
/// average and the centreline's depth are the fill, 0.2 m, to 10⁻⁶ (the B-spline's partition of
/// unity over a whole lattice).
#[test]
fn centreline_depth_of_a_still_3d_tank_is_its_fill() {
    let d = std::env::temp_dir().join(format!("wcmps-front-centreline-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/hydrostatic-3d.yaml");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wcmps"))
        .args(["run", case, "-q", "--out"])
        .arg(&d)
        .args(["--set", "numerics.boundary=extrapolated"])
        .args(["--set", "numerics.collision=false"])
        .args(["--set", "run.t_end=0.01"])
        .args(["--set", "output.profile_times=[0.01]"])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(d.join("profiles").join("h_t0000.0100.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some("x,h,h_binned,h_centreline"));
    let mut inside = 0;
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
        if v[0] > 0.03 && v[0] < 0.17 {
            inside += 1;
            for (name, h) in [("h", v[1]), ("h_centreline", v[3])] {
                assert!(
                    (h / 0.2 - 1.0).abs() < 1e-6,
                    "{name} = {h} m at x = {} m",
                    v[0]
                );
            }
        }
    }
    assert!(inside >= 5, "{inside} bins inside");
    let _ = std::fs::remove_dir_all(&d);
}

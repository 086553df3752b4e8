//! Campaigns: expansion (names, hashes, excludes, with-values), bad matrices refused, the smoke
//! campaign end to end, a re-run that does no work, and a killed campaign re-run to completion.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use wcmps::campaign::{load_campaign, parse_campaign, CaseStatus, Manifest};
use wcmps::config::{config_hash, parse_case};

const BIN: &str = env!("CARGO_BIN_EXE_wcmps");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wcmps-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A campaign text on the thesis dam-break base (absolute path), with `rest` appended.
fn on_base(rest: &str) -> String {
    format!(
        "base: {}\n{rest}",
        root().join("cases/thesis-dam-break.yaml").display()
    )
}

fn parse(text: &str) -> Result<wcmps::campaign::Campaign, wcmps::config::ConfigError> {
    parse_campaign(text, "test.yaml", Path::new("."), "test")
}

#[test]
fn thesis_campaign_expands_to_ten_named_cases() {
    let c = load_campaign(&root().join("campaigns/thesis.yaml")).unwrap();
    assert_eq!(c.name, "thesis");
    assert_eq!(c.cases.len(), 10);
    assert!(c.reconstructed_geometry);
    let names: Vec<&str> = c.cases.iter().map(|k| k.name.as_str()).collect();
    assert_eq!(names[0], "slope-0_gate-instant_dx-0.010");
    assert_eq!(names[1], "slope-0_gate-lift_dx-0.010");
    assert!(names.contains(&"slope-12_gate-lift_dx-0.010"));
    assert_eq!(names[9], "slope-24_gate-lift_dx-0.010");
    let depths = [0.258, 0.285, 0.312, 0.341, 0.372];
    for (i, k) in c.cases.iter().enumerate() {
        let cfg = &k.case.config;
        assert_eq!(cfg.name.as_deref(), Some(k.name.as_str()));
        assert_eq!(cfg.scene.fill_depth, Some(depths[i / 2]), "{}", k.name);
        assert_eq!(cfg.numerics.spacing, 0.01);
        assert_eq!(cfg.run.t_end, 20.0);
        assert!(cfg.scene.reconstructed_geometry);
        assert_eq!(k.hash, config_hash(cfg));
        // The resolved text written to case.yaml reads back to the same configuration.
        let back = parse_case(&k.case.text, "case.yaml", &[]).unwrap();
        assert_eq!(config_hash(&back), k.hash);
    }
    // Hashes differ between cases and are stable between expansions.
    let again = load_campaign(&root().join("campaigns/thesis.yaml")).unwrap();
    for (a, b) in c.cases.iter().zip(&again.cases) {
        assert_eq!(a.hash, b.hash);
    }
    let mut hashes: Vec<&str> = c.cases.iter().map(|k| k.hash.as_str()).collect();
    hashes.sort();
    hashes.dedup();
    assert_eq!(hashes.len(), 10);
}

#[test]
fn values_go_through_the_set_path() {
    // The same overrides given to `--set` give the same configuration and hash.
    let c = load_campaign(&root().join("campaigns/smoke.yaml")).unwrap();
    let base = std::fs::read_to_string(root().join("cases/thesis-dam-break.yaml")).unwrap();
    for k in &c.cases {
        let mut cfg = parse_case(&base, "base", &k.sets).unwrap();
        cfg.name = Some(k.name.clone());
        assert_eq!(config_hash(&cfg), k.hash, "{}", k.name);
    }
}

#[test]
fn excludes_and_with_values() {
    let c = parse(&on_base(
        "matrix:\n  scene.slope_deg: [0, 6, 12]\n  scene.gate.method: [instant, lift]\n\
         with:\n  scene.slope_deg:\n    6: { scene.fill_depth: 0.226, run.t_end: 1.0 }\n\
         exclude:\n  - { scene.slope_deg: 12, scene.gate.method: lift }\n  - { scene.slope_deg: 0 }\n\
         set:\n  output.profile_times: [0.5]\n",
    ))
    .unwrap();
    let names: Vec<&str> = c.cases.iter().map(|k| k.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "slope-6_gate-instant",
            "slope-6_gate-lift",
            "slope-12_gate-instant"
        ]
    );
    assert_eq!(c.cases[0].case.config.scene.fill_depth, Some(0.226));
    assert_eq!(c.cases[0].case.config.run.t_end, 1.0);
    assert_eq!(c.cases[2].case.config.scene.fill_depth, Some(0.258));
    assert_eq!(c.cases[2].case.config.run.t_end, 20.0);
}

#[test]
fn labels_and_number_formats() {
    let c = parse(&on_base(
        "matrix:\n  numerics.spacing: [0.01, 0.005, 0.0025]\n  scene.gate.speed: [0.375]\n\
         labels:\n  scene.gate.speed: lift-speed\n",
    ))
    .unwrap();
    let names: Vec<&str> = c.cases.iter().map(|k| k.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "dx-0.010_lift-speed-0.375",
            "dx-0.005_lift-speed-0.375",
            "dx-0.0025_lift-speed-0.375"
        ]
    );
}

fn refused(text: &str, key: &str, words: &str) {
    let e = parse(text).expect_err("must be refused");
    let shown = e.to_string();
    assert!(shown.starts_with("test.yaml"), "names the file: {shown}");
    assert_eq!(e.key, key, "{shown}");
    assert!(shown.contains(words), "`{words}` not in: {shown}");
}

#[test]
fn bad_matrices_are_refused_with_clear_errors() {
    refused(
        &on_base("matrix:\n  scene.slop_deg: [0, 6]\n"),
        "scene.slop_deg",
        "unknown field `slop_deg`",
    );
    refused(
        &on_base("matrix:\n  scene.slope_deg: []\n"),
        "scene.slope_deg",
        "no values",
    );
    refused(
        &on_base("matrix:\n  scene.slope_deg: [0, 6]\nexclude:\n  - { scene.gate.method: lift }\n"),
        "scene.gate.method",
        "names no matrix axis",
    );
    refused(
        &on_base("matrix:\n  scene.slope_deg: [0, 6]\nexclude:\n  - { scene.slope_deg: 7 }\n"),
        "scene.slope_deg",
        "not a value of the matrix axis",
    );
    refused(
        &on_base("matrix:\n  scene.note: [\"a b\", \"a-b\"]\n"),
        "matrix",
        "same name `note-a-b`",
    );
    refused(
        &on_base("matrix:\n  scene.slope_deg: [0, 0.0]\n"),
        "scene.slope_deg",
        "listed twice",
    );
    refused(
        &on_base("matrix:\n  scene.slope_deg: [0, 75]\n"),
        "scene.slope_deg",
        "case `slope-75`: value 75 is out of range",
    );
    refused(
        &on_base("matrix:\n  scene.slope_deg: [0]\nwith:\n  scene.gate.method:\n    lift: { scene.fill_depth: 0.3 }\n"),
        "scene.gate.method",
        "with: names no matrix axis",
    );
    refused(
        &on_base("matrix:\n  scene.slope_deg: [0]\nset:\n  scene.slope_deg: 6\n"),
        "scene.slope_deg",
        "also a matrix axis",
    );
    refused(&on_base("matrix: {}\n"), "matrix", "no axes");
    refused(
        &on_base("matrix:\n  scene.slope_deg: [0]\nexclude:\n  - { scene.slope_deg: 0 }\n"),
        "exclude",
        "leave no cases",
    );
    let e = parse(&on_base("matrx:\n  scene.slope_deg: [0]\n")).unwrap_err();
    assert!(e.to_string().contains("unknown field `matrx`"), "{e}");
}

fn wcmps(args: &[&str]) -> std::process::Output {
    Command::new(BIN)
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

#[test]
fn the_binary_refuses_a_bad_campaign_and_writes_nothing() {
    let d = tmp("bad");
    let f = d.join("bad.yaml");
    std::fs::write(&f, on_base("matrix:\n  scene.slop_deg: [0, 6]\n")).unwrap();
    let out = d.join("out");
    let o = wcmps(&[
        "campaign",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.yaml:3:3: key `scene.slop_deg`"), "{err}");
    assert!(!out.exists());
}

#[test]
fn dry_run_lists_cases_counts_and_cost() {
    let o = wcmps(&["campaign", "campaigns/thesis.yaml", "--dry-run"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("10 cases"), "{s}");
    assert!(s.contains("slope-18_gate-lift_dx-0.010"), "{s}");
    assert!(s.contains("RECONSTRUCTED GEOMETRY"), "{s}");
    assert!(s.contains("particle-steps"), "{s}");
    assert!(s.contains("estimated wall time"), "{s}");
    assert!(s.contains("assumed throughput"), "{s}");
}

fn fronts(m: &Manifest) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = m
        .cases
        .iter()
        .map(|e| (e.name.clone(), e.final_front_x.expect("front")))
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

fn manifest(dir: &Path) -> Manifest {
    Manifest::load(&dir.join("campaign.json")).unwrap().unwrap()
}

#[test]
fn smoke_campaign_end_to_end_and_rerun_does_no_work() {
    let d = tmp("smoke");
    let out = d.join("runs");
    let t = Instant::now();
    let o = wcmps(&[
        "campaign",
        "campaigns/smoke.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(t.elapsed() < Duration::from_secs(30));
    let m = manifest(&out);
    assert_eq!(m.cases.len(), 4);
    assert_eq!(m.machine.cores, wcmps::campaign::machine_cores());
    assert_eq!(m.wcmps_version, env!("CARGO_PKG_VERSION"));
    for e in &m.cases {
        assert_eq!(e.status, CaseStatus::Done, "{}", e.name);
        assert!(e.steps.unwrap() > 100);
        assert!(e.fluid_particles > 0);
        assert!(e.particle_steps_per_s.unwrap() > 0.0);
        // The mean step is t_end / steps; the weakly-compressible smoke cases solve no PPE.
        let mean = e.mean_dt.unwrap();
        assert!((mean * e.steps.unwrap() as f64 / e.t_end - 1.0).abs() < 1e-12);
        assert_eq!(e.ppe_iterations_per_step, Some(0.0));
        assert!(e.cg_iterations_per_step.unwrap() >= 0.0);
        assert!(e.final_front_x.unwrap() > 0.5, "front beyond the gate");
        assert!(out.join(&e.name).join("series.csv").exists());
        assert!(out.join(&e.name).join("case.yaml").exists());
    }
    let before: Vec<_> = m
        .cases
        .iter()
        .map(|e| {
            std::fs::metadata(out.join(&e.name).join("series.csv"))
                .unwrap()
                .modified()
                .unwrap()
        })
        .collect();

    let o = wcmps(&[
        "campaign",
        "campaigns/smoke.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("0 run, 4 already done"), "{s}");
    let m2 = manifest(&out);
    assert_eq!(fronts(&m), fronts(&m2));
    for (e, t0) in m2.cases.iter().zip(&before) {
        let t1 = std::fs::metadata(out.join(&e.name).join("series.csv"))
            .unwrap()
            .modified()
            .unwrap();
        assert_eq!(*t0, t1, "{} was run again", e.name);
        assert_eq!(e.attempts, 1);
    }
}

/// A campaign long enough to be killed mid-way: four cases of about a second each, one at a time.
fn slow_campaign(d: &Path, extra: &str) -> PathBuf {
    let f = d.join("slow.yaml");
    std::fs::write(
        &f,
        on_base(&format!(
            "name: slow\nset:\n  run.t_end: 3.0\n  output.interval: 0.05\n  output.profile_times: [3.0]\n{extra}\
             matrix:\n  scene.slope_deg: [0, 12]\n  scene.gate.method: [instant, lift]\n  numerics.spacing: [0.04]\n"
        )),
    )
    .unwrap();
    f
}

/// Run the slow campaign uninterrupted, then again in another folder killed with `signal` once
/// a case is done and another under way, then re-run that folder to completion: the fronts and
/// step counts must be those of the uninterrupted run. Returns the killed run's exit code.
fn kill_and_rerun(tag: &str, signal: &str, extra: &str) -> Option<i32> {
    let d = tmp(tag);
    let f = slow_campaign(&d, extra);
    let f = f.to_str().unwrap();
    let args = |out: &Path| {
        vec![
            "campaign".to_string(),
            f.to_string(),
            "--out".into(),
            out.to_str().unwrap().into(),
            "--jobs".into(),
            "1".into(),
            "--threads-per-case".into(),
            "1".into(),
        ]
    };
    let reference = d.join("reference");
    let o = wcmps(
        &args(&reference)
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let out = d.join("killed");
    let mut child = Command::new(BIN)
        .args(args(&out))
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t = Instant::now();
    loop {
        std::thread::sleep(Duration::from_millis(20));
        let m = Manifest::load(&out.join("campaign.json")).ok().flatten();
        let done = m.as_ref().map_or(0, |m| {
            m.cases
                .iter()
                .filter(|e| e.status == CaseStatus::Done)
                .count()
        });
        let running_with_rows = m.as_ref().is_some_and(|m| {
            m.cases.iter().any(|e| {
                e.status == CaseStatus::Running
                    && std::fs::read_to_string(out.join(&e.dir).join("series.csv"))
                        .is_ok_and(|s| s.lines().count() > 12)
            })
        });
        if done >= 1 && running_with_rows {
            break;
        }
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "campaign never got mid-way"
        );
        if let Ok(Some(_)) = child.try_wait() {
            panic!("the campaign finished before it could be killed");
        }
    }
    let st = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let code = child.wait().unwrap().code();
    let m = manifest(&out);
    assert!(m.cases.iter().any(|e| e.status != CaseStatus::Done));
    assert!(m.cases.iter().any(|e| e.status == CaseStatus::Done));

    let o = wcmps(&args(&out).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        !s.contains(" 0 run,"),
        "the re-run must finish the rest: {s}"
    );
    assert!(
        !s.contains(" 0 already done"),
        "the re-run must skip the done: {s}"
    );
    let a = manifest(&reference);
    let b = manifest(&out);
    assert!(b.cases.iter().all(|e| e.status == CaseStatus::Done));
    assert_eq!(fronts(&a), fronts(&b));
    for ea in &a.cases {
        let eb = b.get(&ea.name).unwrap();
        assert_eq!(ea.steps, eb.steps, "{}", ea.name);
    }
    code
}

#[test]
fn campaign_killed_outright_reruns_to_the_same_fronts() {
    // SIGKILL before any checkpoint: the interrupted case starts over.
    let code = kill_and_rerun("kill", "-KILL", "");
    assert_eq!(code, None, "killed by the signal");
}

#[test]
fn campaign_stopped_by_sigterm_resumes_from_checkpoints() {
    // SIGTERM: the running case writes its checkpoint, the campaign exits 75, and the re-run
    // resumes the case from it.
    let code = kill_and_rerun("term", "-TERM", "  output.checkpoint_every: 0.5\n");
    assert_eq!(code, Some(75));
}

/// Every shipped campaign file loads (expands into valid cases with distinct hashes), so that a
/// campaign the README names cannot rot unnoticed.
#[test]
fn every_shipped_campaign_loads() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("campaigns"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 9, "{files:?}");
    for f in &files {
        let c = load_campaign(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let mut hashes: Vec<&str> = c.cases.iter().map(|k| k.hash.as_str()).collect();
        hashes.sort();
        hashes.dedup();
        assert_eq!(
            hashes.len(),
            c.cases.len(),
            "{}: two cases are the same",
            f.display()
        );
    }
}

/// The friction study runs each thesis case twice, without and with the flume's side walls: ten
/// pairs that differ only in scene.canal_width (the report's side-wall friction section pairs
/// them).
#[test]
fn friction_campaign_pairs_each_case_with_its_walled_twin() {
    let c = load_campaign(&root().join("campaigns/thesis-friction.yaml")).unwrap();
    assert_eq!(c.cases.len(), 20);
    for k in c.cases.iter().filter(|k| !k.name.ends_with("-wall-0.30")) {
        let twin = c
            .cases
            .iter()
            .find(|t| t.name == format!("{}-wall-0.30", k.name))
            .unwrap_or_else(|| panic!("{} has no twin", k.name));
        let (a, b) = (&k.case.config, &twin.case.config);
        assert_eq!(a.scene.canal_width, None);
        assert_eq!(b.scene.canal_width, Some(0.30));
        let mut b2 = b.clone();
        b2.scene.canal_width = None;
        b2.name = a.name.clone();
        assert_eq!(
            config_hash(a),
            config_hash(&b2),
            "{}: more than W differs",
            k.name
        );
    }
}

/// A 3D case is a case (issue 33): a campaign whose matrix runs the same tiny dam-break in 2D and
/// in 3D (half of the 0.30 m flume) runs both, records both in the manifest, and the 3D one's
/// series has the centreline front; run again, nothing is redone.
#[test]
fn a_matrix_over_dimensions_runs_2d_and_3d_cases() {
    let d = tmp("dims");
    let file = d.join("dims.yaml");
    let text = on_base(
        "name: dims\nset:\n  run.t_end: 0.3\n  output.interval: 0.05\n  numerics.spacing: 0.04\n  \
         scene.canal_width: 0.30\nmatrix:\n  scene.dimensions: [2, 3]\nwith:\n  scene.dimensions:\n    \
         3: { scene.symmetry: true }\n",
    );
    std::fs::write(&file, text).unwrap();
    let out = d.join("runs");
    let args = [
        "campaign",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let o = wcmps(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = manifest(&out);
    assert_eq!(m.cases.len(), 2);
    for e in &m.cases {
        assert_eq!(e.status, CaseStatus::Done, "{}", e.name);
        let header = std::fs::read_to_string(out.join(&e.name).join("series.csv")).unwrap();
        let header = header.lines().next().unwrap();
        let three = e.name.contains("dimensions-3");
        assert_eq!(
            header.ends_with(",front_x_centreline"),
            three,
            "{}: {header}",
            e.name
        );
    }
    let o = wcmps(&args);
    assert!(String::from_utf8_lossy(&o.stdout).contains("0 run, 2 already done"));
}

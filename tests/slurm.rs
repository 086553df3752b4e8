//! The smoke campaign as a Slurm job array on a real (local) Slurm: submitted with
//! `--backend slurm --submit`, one running task requeued with `scontrol requeue` mid-run; every
//! case must finish with the same series as the local backend, and the requeued case must have
//! resumed from its checkpoint; and a campaign of a 2D and a 3D case as an array must give the
//! local backend's series. Runs only where `sbatch` is on PATH (CI starts the local cluster,
//! ../shared/tools/slurm/start-local-slurm.sh); elsewhere it prints `SKIPPED: ...` and passes, unless
//! WCMPS_REQUIRE_SLURM=1 (set by .ci/run once the cluster is up), where it fails.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use wcmps::campaign::{CaseStatus, Manifest};

const BIN: &str = env!("CARGO_BIN_EXE_wcmps");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn on_path(cmd: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(cmd).is_file()))
}

fn sh(cmd: &str, args: &[&str]) -> (bool, String) {
    match Command::new(cmd).args(args).output() {
        Ok(o) => (
            o.status.success(),
            format!(
                "{}{}",
                String::from_utf8_lossy(&o.stdout),
                String::from_utf8_lossy(&o.stderr)
            ),
        ),
        Err(e) => (false, e.to_string()),
    }
}

/// `squeue` lines `ID STATE` for the jobs, one line per array task.
fn queue(ids: &str) -> Vec<(String, String)> {
    let (_, out) = sh("squeue", &["-h", "-r", "-o", "%i %T", "-j", ids]);
    out.lines()
        .filter_map(|l| {
            let mut p = l.split_whitespace();
            Some((p.next()?.to_string(), p.next()?.to_string()))
        })
        .filter(|(i, _)| i.chars().next().is_some_and(|c| c.is_ascii_digit()))
        .collect()
}

fn last_t(case_dir: &Path) -> f64 {
    std::fs::read_to_string(case_dir.join("series.csv"))
        .ok()
        .and_then(|t| {
            t.lines()
                .last()
                .and_then(|l| l.split(',').next())
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0.0)
}

/// series.csv rows without the wall_s column.
fn series_without_wall(case_dir: &Path) -> Vec<String> {
    let t = std::fs::read_to_string(case_dir.join("series.csv"))
        .unwrap_or_else(|e| panic!("{}: {e}", case_dir.display()));
    let mut lines = t.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let w = header.iter().position(|h| *h == "wall_s").unwrap();
    lines
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(i, _)| *i != w)
                .map(|(_, v)| v)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect()
}

/// The smoke campaign with cases of ~5-10 s each (longer, with the time step capped, so that
/// a task can be requeued mid-run), base by absolute path.
fn campaign_file(dir: &Path) -> PathBuf {
    let smoke = std::fs::read_to_string(root().join("campaigns/smoke.yaml")).unwrap();
    let base = root().join("cases/thesis-dam-break.yaml");
    let mut out = String::new();
    for l in smoke.lines() {
        if l.starts_with("base:") {
            out.push_str(&format!("base: {}\n", base.display()));
        } else if l.trim_start().starts_with("run.t_end:") {
            out.push_str(
                "  run.t_end: 3.0\n  numerics.dt_max: 2.0e-5\n  output.checkpoint_every: 1.0\n",
            );
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    let p = dir.join("smoke.yaml");
    std::fs::write(&p, out).unwrap();
    p
}

/// Skip with a `SKIPPED:` line on stderr itself, past the test harness's capture, so that it
/// shows in `make test`; or fail when the environment says Slurm must be there (.ci/run sets
/// WCMPS_REQUIRE_SLURM=1 once it has started the local cluster).
fn skipped(why: &str) {
    use std::io::Write;
    assert!(
        std::env::var("WCMPS_REQUIRE_SLURM").as_deref() != Ok("1"),
        "WCMPS_REQUIRE_SLURM=1 but {why}"
    );
    let _ = writeln!(std::io::stderr(), "SKIPPED: tests/slurm.rs: {why}");
}

struct KillOnDrop(Option<Child>);
impl Drop for KillOnDrop {
    fn drop(&mut self) {
        if let Some(c) = &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// The tests take the one-node cluster in turn (the requeue test times its tasks).
static CLUSTER: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Whether a Slurm cluster answers; if not, the test is skipped ([`skipped`]).
fn cluster_up() -> bool {
    if !on_path("sbatch") {
        skipped("no sbatch on PATH (start the local cluster: ../shared/tools/slurm/start-local-slurm.sh)");
        return false;
    }
    let (up, info) = sh("sinfo", &["-h"]);
    if !up {
        skipped(&format!(
            "sbatch is on PATH but no Slurm cluster answers (sinfo: {})",
            info.trim()
        ));
    }
    up
}

/// A 3D case is a case on Slurm too (issue 33): a matrix over `scene.dimensions` (the tiny
/// dam-break in 2D and over the half width in 3D) as a job array gives the local backend's series
/// (except wall_s), the 3D one with its centreline front.
#[test]
fn a_3d_case_on_slurm_matches_the_local_backend() {
    let _turn = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    if !cluster_up() {
        return;
    }
    let work = std::env::temp_dir().join(format!("wcmps-slurm-3d-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).unwrap();
    let file = work.join("dims.yaml");
    let base = root().join("cases/thesis-dam-break.yaml");
    std::fs::write(
        &file,
        format!(
            "name: dims\nbase: {}\nset:\n  run.t_end: 0.5\n  output.interval: 0.05\n  \
             numerics.spacing: 0.04\n  numerics.pressure: semi_implicit\n  \
             scene.canal_width: 0.30\nmatrix:\n  scene.dimensions: [2, 3]\nwith:\n  \
             scene.dimensions:\n    3: {{ scene.symmetry: true }}\n",
            base.display()
        ),
    )
    .unwrap();
    let (local, on_slurm) = (work.join("local"), work.join("on-slurm"));
    let f = file.to_str().unwrap();
    let (ok, out) = sh(
        BIN,
        &["campaign", f, "--out", local.to_str().unwrap(), "-q"],
    );
    assert!(ok, "local backend: {out}");
    let args = ["campaign", f, "--out", on_slurm.to_str().unwrap()];
    let (ok, out) = sh(
        BIN,
        &[&args[..], &["--backend", "slurm", "--submit"]].concat(),
    );
    assert!(ok, "submit: {out}");
    let deadline = Instant::now() + Duration::from_secs(120);
    while !on_slurm.join("slurm/state/aggregate").exists() {
        assert!(
            Instant::now() < deadline,
            "the jobs did not finish in time: {out}"
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    for case in ["dimensions-2", "dimensions-3"] {
        let a = series_without_wall(&on_slurm.join(case));
        assert!(a.len() > 5, "{case}: {} rows", a.len());
        assert_eq!(
            a,
            series_without_wall(&local.join(case)),
            "{case}: differs from local"
        );
    }
    let header = std::fs::read_to_string(on_slurm.join("dimensions-3/series.csv")).unwrap();
    assert!(header
        .lines()
        .next()
        .unwrap()
        .ends_with(",front_x_centreline"));
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn smoke_campaign_on_slurm_with_a_requeue_matches_the_local_backend() {
    let _turn = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    if !cluster_up() {
        return;
    }
    let work = std::env::temp_dir().join(format!("wcmps-slurm-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).unwrap();
    let file = campaign_file(&work);
    let local_dir = work.join("local");
    let slurm_out = work.join("on-slurm");

    // The local backend, alongside.
    let mut local = KillOnDrop(Some(
        Command::new(BIN)
            .arg("campaign")
            .arg(&file)
            .arg("--out")
            .arg(&local_dir)
            .args(["-q", "--jobs", "1", "--threads-per-case", "1"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    ));

    let t0 = Instant::now();
    let o = Command::new(BIN)
        .arg("campaign")
        .arg(&file)
        .arg("--out")
        .arg(&slurm_out)
        .args([
            "--backend",
            "slurm",
            "--submit",
            "--cpus-per-case",
            "1",
            "--time",
            "10",
            "--signal-secs",
            "60",
            "--sbatch-extra",
            "--comment=wcmps-test",
        ])
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    println!("{said}");
    let script = std::fs::read_to_string(slurm_out.join("slurm/campaign.sbatch")).unwrap();
    for l in [
        "#SBATCH --requeue",
        "#SBATCH --signal=B:USR1@60",
        "#SBATCH --comment=wcmps-test",
    ] {
        assert!(script.contains(l), "{l} not in the script");
    }
    let m = Manifest::load(&slurm_out.join("campaign.json"))
        .unwrap()
        .unwrap();
    let sl = m.slurm.clone().expect("slurm record");
    let arr = sl.array_job_id.clone().expect("array job id");
    let agg = sl.aggregate_job_id.clone().expect("aggregation job id");
    assert_eq!(sl.tasks.len(), 4);
    let ids = format!("{arr},{agg}");
    let jobcomp = std::env::var("SLURM_LOCAL_DIR").unwrap_or_else(|_| "/tmp/wcmps-slurm".into())
        + "/log/jobcomp.txt";
    let diag = |what: &str| -> String {
        let (_, st) = sh(BIN, &["campaign", slurm_out.to_str().unwrap(), "--status"]);
        let jc = std::fs::read_to_string(&jobcomp).unwrap_or_default();
        let jc: Vec<&str> = jc
            .lines()
            .filter(|l| l.contains(&format!("JobId={arr}")) || l.contains(&format!("JobId={agg} ")))
            .collect();
        format!("{what}\nstatus:\n{st}\njobcomp:\n{}", jc.join("\n"))
    };

    // Requeue one task mid-run: running, and its case between 15 % and 60 % of t_end.
    let t_end = 3.0;
    let mut requeued: Option<(String, String)> = None;
    let deadline = Instant::now() + Duration::from_secs(90);
    while requeued.is_none() {
        assert!(
            Instant::now() < deadline,
            "{}",
            diag("no task ran mid-way to requeue")
        );
        for (id, st) in queue(&arr) {
            if st != "RUNNING" {
                continue;
            }
            let Some(i) = id.rsplit('_').next().and_then(|i| i.parse::<usize>().ok()) else {
                continue;
            };
            let case = sl.tasks[i].clone();
            let t = last_t(&slurm_out.join(&case));
            if t > 0.15 * t_end && t < 0.6 * t_end {
                let (ok, out) = sh("scontrol", &["requeue", &id]);
                assert!(ok, "scontrol requeue {id}: {out}");
                println!("requeued task {id} ({case}) at t = {t} s");
                requeued = Some((id, case));
                break;
            }
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    let (task, case) = requeued.unwrap();

    // Wait for the array and the aggregation job.
    let deadline = Instant::now() + Duration::from_secs(150);
    while !queue(&ids).is_empty() || !slurm_out.join("slurm/state/aggregate").exists() {
        assert!(
            Instant::now() < deadline,
            "{}",
            diag("the jobs did not finish in time")
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    let to_report = t0.elapsed().as_secs_f64();
    let (_, status) = sh(BIN, &["campaign", slurm_out.to_str().unwrap(), "--status"]);
    println!("{status}");
    println!("submission to the end of the aggregation job (manifest + report): {to_report:.1} s");

    let lo = local.0.take().unwrap().wait_with_output().unwrap();
    assert!(
        lo.status.success(),
        "local backend: {}",
        String::from_utf8_lossy(&lo.stderr)
    );

    // Every case done, with the same series as the local backend (except wall_s).
    let m = Manifest::load(&slurm_out.join("campaign.json"))
        .unwrap()
        .unwrap();
    assert_eq!(m.cases.len(), 4);
    for e in &m.cases {
        assert_eq!(
            e.status,
            CaseStatus::Done,
            "{}",
            diag(&format!("case {} not done", e.name))
        );
        assert!(e.final_front_x.is_some() && e.steps.is_some(), "{e:?}");
        let a = series_without_wall(&slurm_out.join(&e.name));
        let b = series_without_wall(&local_dir.join(&e.name));
        assert_eq!(a.len(), b.len(), "{}: rows", e.name);
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_eq!(
                x,
                y,
                "{}: row {} differs from the local backend",
                e.name,
                i + 1
            );
        }
    }
    assert!(status.contains("4 done"), "{status}");

    // The requeued case resumed from its checkpoint rather than starting over.
    let log =
        std::fs::read_to_string(slurm_out.join("slurm/logs").join(format!("{case}.log"))).unwrap();
    assert!(log.contains("restart 1"), "{task} did not restart:\n{log}");
    assert!(log.contains("SIGTERM"), "{log}");
    let resumed = log
        .lines()
        .find(|l| l.starts_with("resuming from"))
        .unwrap_or_else(|| panic!("{case} did not resume from a checkpoint:\n{log}"));
    println!("{case}: {resumed}");
    let t_resume: f64 = resumed
        .split("(t = ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!(t_resume > 0.1 * t_end, "resumed from t = {t_resume}");
    assert!(
        !slurm_out.join(&case).join("previous-1").exists(),
        "{case} started over"
    );
    let _ = std::fs::remove_dir_all(&work);
}

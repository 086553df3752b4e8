//! The same answer on every machine (issue 17) and after every refactor (issue 13): two short runs
//! of `wcmps run` whose outputs are hashed and compared with hashes committed in
//! `tests/golden/hashes.txt`.
//!
//! What is hashed: `series.csv` without its `wall_s` column (the only column that depends on the
//! machine's speed) and the final particles (`WCMPS_DUMP=1`: id, kind, x, y, u, v, p, n,
//! surface, every float written in Rust's shortest round-trip form, so equal text means equal
//! bits). FNV-1a, 64 bits.
//!
//! The hashes change only in a commit that says why the physics (or the floating-point order)
//! changed. To print the new ones: `WCMPS_GOLDEN_PRINT=1 cargo test --test golden -- --nocapture`.

use std::path::Path;
use std::process::Command;

/// The runs: (name, case file, overrides). The thesis's boundary treatment is named (it is the
/// default too); `extrapolated` has hashes of its own.
const RUNS: [(&str, &str, &[&str]); 4] = [
    // The water column (Koshizuka & Oka) to 0.3 s: the surge hits the right wall.
    (
        "water",
        "cases/water-dam-break.yaml",
        &["run.t_end=0.3", "numerics.boundary=thesis"],
    ),
    // The syrup on the steepest bed with the lifting gate (slope: sin/cos in the scene).
    (
        "syrup",
        "cases/thesis-dam-break.yaml",
        &[
            "numerics.spacing=0.02",
            "run.t_end=2",
            "scene.gate.method=lift",
            "scene.slope_deg=24",
            "numerics.boundary=thesis",
        ],
    ),
    (
        "water-extrapolated",
        "cases/water-dam-break.yaml",
        &["run.t_end=0.3", "numerics.boundary=extrapolated"],
    ),
    (
        "syrup-extrapolated",
        "cases/thesis-dam-break.yaml",
        &[
            "numerics.spacing=0.02",
            "run.t_end=2",
            "scene.gate.method=lift",
            "scene.slope_deg=24",
            "numerics.boundary=extrapolated",
        ],
    ),
];

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// `series.csv` with the `wall_s` column left out.
fn series_without_wall(text: &str) -> String {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let wall = header.iter().position(|c| *c == "wall_s");
    let keep = |line: &str| -> String {
        line.split(',')
            .enumerate()
            .filter(|(k, _)| Some(*k) != wall)
            .map(|(_, v)| v)
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut out = keep(&header.join(","));
    for l in lines {
        out.push('\n');
        out.push_str(&keep(l));
    }
    out
}

/// Run one case on `threads` threads; (series hash, particles hash).
fn hashes(case: &str, sets: &[&str], threads: usize) -> (u64, u64) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!(
        "wcmps-golden-{}-{}-{threads}",
        std::process::id(),
        case.replace('/', "_")
    ));
    let _ = std::fs::remove_dir_all(&dir);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_wcmps"));
    cmd.current_dir(root)
        .env("WCMPS_DUMP", "1")
        .args(["run", case, "--quiet", "--threads", &threads.to_string()])
        .arg("--out")
        .arg(&dir);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let out = cmd.output().expect("run wcmps");
    assert!(
        out.status.success(),
        "{case}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let series = std::fs::read_to_string(dir.join("series.csv")).expect("series.csv");
    let particles = std::fs::read(dir.join("particles.csv")).expect("particles.csv");
    let _ = std::fs::remove_dir_all(&dir);
    (
        fnv1a(series_without_wall(&series).as_bytes()),
        fnv1a(&particles),
    )
}

/// The committed hashes: lines `name series_hash particles_hash` (hex), `#` comments.
fn committed() -> Vec<(String, u64, u64)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/hashes.txt");
    let text = std::fs::read_to_string(&path).expect("tests/golden/hashes.txt");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            let hex = |s: &str| u64::from_str_radix(s, 16).expect("a hex hash");
            (f[0].to_string(), hex(f[1]), hex(f[2]))
        })
        .collect()
}

#[test]
fn short_water_and_syrup_runs_give_the_committed_bits_on_one_and_two_threads() {
    let want = committed();
    let print = std::env::var_os("WCMPS_GOLDEN_PRINT").is_some();
    let mut wrong = Vec::new();
    for (name, case, sets) in RUNS {
        let one = hashes(case, sets, 1);
        let two = hashes(case, sets, 2);
        assert_eq!(one, two, "{name}: 1 and 2 threads differ");
        if print {
            println!("{name} {:016x} {:016x}", one.0, one.1);
        }
        let w = want
            .iter()
            .find(|w| w.0 == name)
            .unwrap_or_else(|| panic!("no committed hash for {name}"));
        if (w.1, w.2) != one {
            wrong.push(format!(
                "{name}: series {:016x} particles {:016x}, committed {:016x} {:016x}",
                one.0, one.1, w.1, w.2
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "the bits moved (a physics or floating-point-order change must say so and update \
         tests/golden/hashes.txt):\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_series_hash_ignores_only_the_wall_clock_column() {
    let a = "t,wall_s,x\n0,1.5,2\n1,2.5,3";
    let b = "t,wall_s,x\n0,9.0,2\n1,7.0,3";
    assert_eq!(series_without_wall(a), series_without_wall(b));
    assert_ne!(
        series_without_wall(a),
        series_without_wall("t,wall_s,x\n0,1.5,2\n1,2.5,4")
    );
}

//! The hard-case suite (campaigns/hard.yaml) at reduced size: every case of the file, coarser and
//! shorter (the overrides below, on top of each case's own), run as a campaign through the binary
//! and judged by `wcmps campaign DIR --check`: each case ends as it is expected to (every one of
//! hard.yaml: finish), finite, inside the walls and none lost, fluid volume plus outflow within
//! 2 %, outflow within its allowance, kinetic energy at most what the fluid can release.
//! The checker itself is tested on a finished case whose series is then spoiled, and on a campaign
//! of cases that fail on purpose: a guard's stop of a case expected to finish, a case expected to
//! be stopped that finishes, an outflow over its allowance.

mod common;

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const BIN: &str = env!("CARGO_BIN_EXE_wcmps");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wcmps-hard-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The reduction of each case: (case, overrides on top of its own `set:`). Spacings of 0.02 m (the
/// coarsest the checks hold at: at 0.04 m the 6 deg current's volume drifts 2.2 % by 20 s) stay;
/// the others go to 0.02-0.04 m; times shrink except the water impact's (T = 8 is the point of it).
const REDUCED: &[(&str, &[(&str, f64)])] = &[
    ("water-impact-T8", &[("numerics.spacing", 0.0146)]),
    (
        "syrup-24deg-lift",
        &[("numerics.spacing", 0.02), ("run.t_end", 2.0)],
    ),
    ("mu-3500", &[("numerics.spacing", 0.04), ("run.t_end", 1.0)]),
    ("coarse-dx-0.02", &[("run.t_end", 2.0)]),
    ("thin-3-layers", &[("run.t_end", 2.0)]),
    (
        "long-100s-6deg",
        &[("run.t_end", 10.0), ("output.checkpoint_every", 5.0)],
    ),
    (
        "fast-gate-3.75",
        &[("numerics.spacing", 0.02), ("run.t_end", 1.0)],
    ),
    (
        "still-water-tank-10s",
        &[("run.t_end", 1.0), ("output.checkpoint_every", 0.5)],
    ),
    (
        "still-syrup-tank-100s",
        &[
            ("numerics.spacing", 0.02),
            ("run.t_end", 2.0),
            ("output.checkpoint_every", 1.0),
        ],
    ),
];

/// campaigns/hard.yaml with the reductions applied and its base paths made absolute, as JSON
/// (which the campaign reader takes: JSON is YAML).
fn reduced_campaign() -> (String, Vec<String>) {
    let file = root().join("campaigns/hard.yaml");
    let text = std::fs::read_to_string(&file).unwrap();
    let mut c: Value = serde_saphyr::from_str(&text).unwrap();
    let abs = |v: &mut Value| {
        if let Value::String(p) = v {
            *p = root().join("campaigns").join(&*p).display().to_string();
        }
    };
    abs(&mut c["base"]);
    c["name"] = json!("hard-reduced");
    let cases = c["cases"]
        .as_object_mut()
        .expect("hard.yaml has a `cases:` list");
    let names: Vec<String> = cases.keys().cloned().collect();
    for (name, case) in cases.iter_mut() {
        let (_, red) = REDUCED.iter().find(|(n, _)| n == name).unwrap_or_else(|| {
            panic!("case `{name}` of hard.yaml has no reduction in tests/hard.rs")
        });
        if case.get("base").is_some() {
            abs(&mut case["base"]);
        }
        let set = case
            .as_object_mut()
            .unwrap()
            .entry("set")
            .or_insert_with(|| json!({}));
        for (k, v) in red.iter() {
            set[*k] = json!(v);
        }
    }
    (serde_json::to_string_pretty(&c).unwrap(), names)
}

fn check_json(dir: &Path) -> (Option<i32>, Vec<Value>, String) {
    let out = Command::new(BIN)
        .args(["campaign"])
        .arg(dir)
        .args(["--check", "--json"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let v: Vec<Value> = serde_json::from_str(&text).unwrap_or_else(|e| {
        panic!(
            "--check --json: {e}: {text}\n{}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (out.status.code(), v, text)
}

/// Write campaign `text` as `d/name` and run it into `d/runs`, quietly.
fn run_campaign(d: &Path, name: &str, text: &str) -> (PathBuf, std::process::Output) {
    let file = d.join(name);
    std::fs::write(&file, text).unwrap();
    let out = d.join("runs");
    let run = Command::new(BIN)
        .args(["campaign"])
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .arg("-q")
        .output()
        .unwrap();
    (out, run)
}

#[test]
fn reduced_hard_suite_passes_every_check() {
    let d = tmp("suite");
    let (text, names) = reduced_campaign();
    let t0 = Instant::now();
    let (out, run) = run_campaign(&d, "hard-reduced.yaml", &text);
    let wall = t0.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&run.stderr);
    // 0: all done (every case of hard.yaml is expected to finish).
    assert!(
        run.status.code() == Some(0),
        "campaign: {:?}\n{}\n{stderr}",
        run.status.code(),
        String::from_utf8_lossy(&run.stdout)
    );
    let table = Command::new(BIN)
        .args(["campaign"])
        .arg(&out)
        .arg("--check")
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&table.stdout).into_owned();
    eprintln!("reduced hard suite in {wall:.1} s:\n{table}");
    let (code, checks, _) = check_json(&out);
    let got: Vec<&str> = checks.iter().map(|c| c["name"].as_str().unwrap()).collect();
    let mut want: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    let mut got_sorted = got.clone();
    want.sort();
    got_sorted.sort();
    assert_eq!(got_sorted, want, "every case of hard.yaml is checked");
    assert!(table.contains("outflow m^2"), "{table}");
    for c in &checks {
        let name = c["name"].as_str().unwrap();
        assert!(
            c["pass"].as_bool().unwrap(),
            "case `{name}` fails: {c}\n{table}"
        );
        // Every case of hard.yaml is expected to finish: a guard's stop would have failed it.
        assert_eq!(c["expect"]["end"], json!("finish"), "{name}");
        assert_eq!(c["outcome"], json!("done"), "{name}: {c}");
        assert!(c["finite"].as_bool().unwrap(), "{name}");
        assert_eq!(c["outside"], json!(0), "{name}");
        assert_eq!(c["lost"], json!(0), "{name}");
        assert!(c["volume_dev"].as_f64().unwrap() <= 0.02, "{name}");
        assert!(
            c["outflow_fraction"].as_f64().unwrap() <= c["expect"]["max_outflow"].as_f64().unwrap(),
            "{name}"
        );
        assert!(c["ke_ratio"].as_f64().unwrap() <= 1.0, "{name}");
    }
    // The energy bound, exactly: the water column (10 x 20 particles at l0 = 0.0146 m, rows l0
    // apart from y = l0/2) can at most drop to its lowest state, 5 full rows of 40 across the
    // 0.584 m tank: E_p(0) - E_p,min = rho g l0^3 (10 * sum_{j<20} j - 40 * sum_{j<5} j) =
    // 1500 rho g l0^3.
    let water = checks
        .iter()
        .find(|c| c["name"] == "water-impact-T8")
        .unwrap();
    let want = 1500.0 * 1000.0 * 9.81 * 0.0146f64.powi(3);
    let got = water["ke_bound"].as_f64().unwrap();
    assert!(
        (got / want - 1.0).abs() < 1e-9,
        "bound {got} J/m, want {want}"
    );
    assert_eq!(code, Some(0), "{table}");
}

#[test]
fn checker_catches_nan_lost_volume_and_energy() {
    let d = tmp("checker");
    let case = d.join("case");
    let run = Command::new(BIN)
        .args(["run"])
        .arg(root().join("cases/thesis-dam-break.yaml"))
        .arg("--out")
        .arg(&case)
        .args([
            "-q",
            "--set",
            "numerics.spacing=0.04",
            "--set",
            "run.t_end=0.3",
            "--set",
            "output.interval=0.05",
            "--set",
            "output.profile_times=[0.1]",
        ])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (code, checks, text) = check_json(&case);
    assert_eq!(code, Some(0), "{text}");
    assert_eq!(checks[0]["outcome"], json!("done"));
    let bound = checks[0]["ke_bound"].as_f64().unwrap();
    assert!(bound > 0.0 && checks[0]["ke_max"].as_f64().unwrap() < bound);

    let series = std::fs::read_to_string(case.join("series.csv")).unwrap();
    let header: Vec<&str> = series.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    // Spoil the last row's column `c` with `f(value)`; the check must fail with `what`.
    let spoil = |c: usize, f: &dyn Fn(f64) -> String, what: &str| {
        let mut lines: Vec<String> = series.lines().map(String::from).collect();
        let last = lines.len() - 1;
        let mut vals: Vec<String> = lines[last].split(',').map(String::from).collect();
        vals[c] = f(vals[c].parse().unwrap());
        lines[last] = vals.join(",");
        std::fs::write(case.join("series.csv"), lines.join("\n") + "\n").unwrap();
        let (code, checks, text) = check_json(&case);
        assert_eq!(code, Some(6), "{what}: {text}");
        let fails = checks[0]["failures"].to_string();
        assert!(fails.contains(what), "{what}: {fails}");
    };
    spoil(col("max_pressure"), &|_| "NaN".into(), "non-finite");
    spoil(
        col("fluid_volume"),
        &|v| (v * 1.03).to_string(),
        "fluid volume (with the outflow) off by",
    );
    spoil(col("fluid_particles"), &|v| (v - 1.0).to_string(), "1 lost");
    spoil(
        col("kinetic_energy"),
        &|_| (1.001 * bound).to_string(),
        "kinetic energy up to 100.1 %",
    );
    // A particle counted out but not in the allowance; and counted out with no outflow volume
    // (then the fluid volume plus outflow is short by one particle's share: not a volume failure
    // at this size, but the count must still balance).
    spoil(col("particles_out"), &|_| "1".into(), "1 lost");
    spoil(
        col("outflow_volume"),
        &|_| "1e-3".into(),
        "outflow 1.000e-3 m^2",
    );
    std::fs::write(case.join("series.csv"), &series).unwrap();
    assert_eq!(check_json(&case).0, Some(0));
}

/// `key=value` overrides as a `set:` mapping.
fn set_of(sets: &[&str]) -> Value {
    let mut m = serde_json::Map::new();
    for kv in sets {
        let (k, v) = kv.split_once('=').unwrap();
        m.insert(k.into(), serde_saphyr::from_str::<Value>(v).unwrap());
    }
    Value::Object(m)
}

#[test]
fn checker_holds_each_case_to_its_expectation() {
    let d = tmp("expect");
    let water = root()
        .join("cases/water-dam-break.yaml")
        .display()
        .to_string();
    let syrup = root()
        .join("cases/thesis-dam-break.yaml")
        .display()
        .to_string();
    // A step 200 times the acoustic limit: the first step throws fluid through the bed.
    let blow = json!({ "numerics.dt_fixed": 0.01, "run.t_end": 0.3 });
    let overtop = set_of(&common::OVERTOP);
    let c = json!({
        "name": "expect-test",
        "base": water,
        "set": { "numerics.spacing": 0.0292, "output.interval": 0.01,
                 "output.profile_times": [0.05] },
        "cases": {
            "blows-up": { "set": blow },
            "blows-up-expected": { "expect": "guard_stop", "set": blow },
            "finishes-expected-stop": { "expect": "guard_stop", "set": { "run.t_end": 0.05 } },
            "overtop": { "base": syrup, "set": overtop },
            "overtop-allowed": { "base": syrup, "max_outflow": 0.2, "set": overtop },
            "moves": { "max_drift": 0.001, "set": { "run.t_end": 0.05 } },
            "moves-allowed": { "max_drift": 100.0, "set": { "run.t_end": 0.05 } },
        }
    });
    let (out, run) = run_campaign(
        &d,
        "expect.yaml",
        &serde_json::to_string_pretty(&c).unwrap(),
    );
    assert_eq!(
        run.status.code(),
        Some(5),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (code, checks, text) = check_json(&out);
    assert_eq!(code, Some(6), "{text}");
    let get = |n: &str| checks.iter().find(|c| c["name"] == n).unwrap().clone();
    let fails = |c: &Value| c["failures"].to_string();

    // A guard's stop of a case expected to finish fails it ...
    let b = get("blows-up");
    assert!(
        b["outcome"]["stopped"]
            .as_str()
            .unwrap()
            .contains("blow-up"),
        "{b}"
    );
    assert_eq!(b["pass"], json!(false), "{b}");
    assert!(
        fails(&b).contains("expected to finish, but a guard stopped it"),
        "{b}"
    );
    // ... passes one expected to be stopped, and one expected to be stopped that finishes fails.
    assert_eq!(get("blows-up-expected")["pass"], json!(true), "{text}");
    let f = get("finishes-expected-stop");
    assert_eq!(f["outcome"], json!("done"));
    assert_eq!(f["pass"], json!(false), "{f}");
    assert!(fails(&f).contains("expected a guard to stop it"), "{f}");

    // A collapsing column held to a drift of 0.001 l0 fails; allowed 100 l0 it passes.
    let m = get("moves");
    assert_eq!(m["pass"], json!(false), "{m}");
    assert!(
        fails(&m).contains("moved") && m["drift"].as_f64().unwrap() > 0.001,
        "{m}"
    );
    assert_eq!(get("moves-allowed")["pass"], json!(true), "{text}");

    // An outflow over the allowance fails; the same run with it allowed passes. Both count the
    // particles that left as counted, not lost, and add their volume back for the volume check,
    // without which it would fail (the fluid left in the domain is short by about 12 %).
    let o = get("overtop");
    let a = get("overtop-allowed");
    let frac = o["outflow_fraction"].as_f64().unwrap();
    assert!(
        o["particles_out"].as_i64().unwrap() > 0 && frac > 0.05,
        "{o}"
    );
    assert_eq!(o["pass"], json!(false), "{o}");
    assert!(
        fails(&o).contains("outflow") && fails(&o).contains("allowed 0.000 %"),
        "{o}"
    );
    assert_eq!(a["pass"], json!(true), "{a}");
    for c in [&o, &a] {
        assert_eq!(c["lost"], json!(0), "{c}");
        assert!(c["volume_dev"].as_f64().unwrap() <= 0.02, "{c}");
        assert!(c["ke_ratio"].as_f64().unwrap() <= 1.0, "{c}");
    }
    let series = std::fs::read_to_string(out.join("overtop/series.csv")).unwrap();
    let h: Vec<&str> = series.lines().next().unwrap().split(',').collect();
    let k = h.iter().position(|c| *c == "fluid_volume").unwrap();
    let v: Vec<f64> = series
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect();
    assert!(v.last().unwrap() / v[0] - 1.0 < -0.05, "{v:?}");
}

#[test]
fn cases_list_expands_and_refuses_misuse() {
    let c = wcmps::campaign::load_campaign(&root().join("campaigns/hard.yaml")).unwrap();
    let names: Vec<&str> = c.cases.iter().map(|k| k.name.as_str()).collect();
    assert_eq!(names.len(), 9);
    assert_eq!(names[0], "water-impact-T8");
    assert!(c.axes.is_empty());
    let water = &c.cases[0].case.config;
    assert_eq!(water.fluid.density, 1000.0);
    assert_eq!(water.run.t_end, 0.69);
    // The case's own set: wins over the campaign's.
    assert_eq!(water.output.interval, 0.005);
    let mu = c.cases.iter().find(|k| k.name == "mu-3500").unwrap();
    assert_eq!(mu.case.config.fluid.viscosity, 3500.0);
    assert_eq!(mu.case.config.output.interval, 0.1);

    let base = root().join("cases/thesis-dam-break.yaml");
    let parse = |rest: &str| {
        wcmps::campaign::parse_campaign(
            &format!("base: {}\n{rest}", base.display()),
            "t.yaml",
            Path::new("."),
            "t",
        )
    };
    for (rest, want) in [
        (
            "matrix:\n  scene.slope_deg: [0]\ncases:\n  a: {}\n",
            "not both",
        ),
        ("cases: {}\n", "list is empty"),
        ("cases:\n  \"a b\": {}\n", "may hold only"),
        ("cases:\n  a:\n    set: { scene.slop_deg: 3 }\n", "case `a`"),
        (
            "cases:\n  a:\n    set:\n      scene.slope_deg: 95\n",
            "slope_deg",
        ),
        (
            "cases:\n  a: {}\nwith:\n  scene.slope_deg: { 0: { scene.fill_depth: 0.2 } }\n",
            "goes with a `matrix:`",
        ),
        ("cases:\n  a:\n    bogus: 1\n", "bogus"),
        (
            "cases:\n  a:\n    expect: done\n",
            "`finish` or `guard_stop`",
        ),
        ("cases:\n  a:\n    max_outflow: 1.5\n", "in [0, 1]"),
        ("cases:\n  a:\n    max_outflow: \"some\"\n", "max_outflow"),
        ("cases:\n  a:\n    max_drift: -1\n", "max_drift"),
    ] {
        let e = parse(rest)
            .err()
            .unwrap_or_else(|| panic!("accepted: {rest}"));
        let s = e.to_string();
        assert!(s.contains(want), "{rest}: {s}");
    }
    // Line and column of a bad key inside a case.
    let e = parse("cases:\n  a: {}\n  b:\n    set:\n      scene.slope_deg: 95\n").unwrap_err();
    assert_eq!(e.line_col, Some((6, 7)), "{e}");
    let e = parse("cases:\n  a: {}\n  b:\n    max_outflow: -0.1\n").unwrap_err();
    assert_eq!(
        (e.key.as_str(), e.line_col),
        ("max_outflow", Some((5, 5))),
        "{e}"
    );
    assert!(e.to_string().contains("case `b`"), "{e}");
    // Given and defaulted expectations.
    let e =
        parse("cases:\n  a: {}\n  b:\n    expect: guard_stop\n    max_outflow: 0.25\n").unwrap();
    assert_eq!(e.cases[0].expect, wcmps::campaign::Expectation::default());
    assert_eq!(
        e.cases[1].expect.end,
        wcmps::campaign::ExpectedEnd::GuardStop
    );
    assert_eq!(e.cases[1].expect.max_outflow, 0.25);
}

//! No input may panic: random mutations of the shipped case files (lines deleted, duplicated,
//! swapped, re-indented, keys renamed, values replaced by random scalars, text cut or spliced)
//! and random `--set` overrides go through `config::parse_case`; those that validate are built
//! (`run::build_simulation`, at a coarse spacing), described and stepped once. Nothing may
//! panic. A fixed seed: the same inputs every run.
//!
//! `WCMPS_FUZZ_CASES` sets the number of inputs (default 2000, well under a second; `make fuzz`
//! runs 100 000); `WCMPS_FUZZ_SEED` another seed.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use wcmps::config::{estimated_particles, parse_case, LoadedCase};
use wcmps::run::{build_simulation, describe};

/// SplitMix64: small, fast, reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        ((self.next() >> 11) as f64 / (1u64 << 53) as f64) < p
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
}

/// Every key of a case, as dotted paths (sections too).
const KEYS: &[&str] = &[
    "name",
    "fluid",
    "fluid.density",
    "fluid.viscosity",
    "scene",
    "scene.kind",
    "scene.slope_deg",
    "scene.gate",
    "scene.gate.method",
    "scene.gate.speed",
    "scene.gate.thickness",
    "scene.canal_length",
    "scene.wall_height",
    "scene.reservoir_length",
    "scene.fill_depth",
    "scene.column_width",
    "scene.column_height",
    "scene.tank_width",
    "scene.flow",
    "scene.channel_height",
    "scene.body_force",
    "scene.wall_speed",
    "scene.canal_width",
    "scene.reconstructed_geometry",
    "scene.note",
    "scene.measured_fronts",
    "numerics",
    "numerics.spacing",
    "numerics.re_pnd",
    "numerics.re_grad",
    "numerics.re_lap",
    "numerics.skin",
    "numerics.c0",
    "numerics.cfl",
    "numerics.viscous_coef",
    "numerics.force_coef",
    "numerics.dt_max",
    "numerics.dt_fixed",
    "numerics.beta",
    "numerics.pressure_gradient",
    "numerics.wall",
    "numerics.viscosity",
    "numerics.implicit_tolerance",
    "numerics.implicit_max_iterations",
    "numerics.wall_extrapolation_max",
    "numerics.gamma",
    "numerics.clip_negative_pressure",
    "numerics.collision",
    "numerics.collision_distance",
    "numerics.collision_restitution",
    "numerics.min_distance",
    "run",
    "run.t_end",
    "run.threads",
    "output",
    "output.interval",
    "output.profile_times",
    "output.profile_bin",
    "output.checkpoint_every",
    "output.checkpoint_every_wall_min",
    "output.snapshot_every",
    "output.snapshot_walls",
];

/// Values of the enumerations and other words the files use.
const WORDS: &[&str] = &[
    "dam_break",
    "water_column",
    "hydrostatic_tank",
    "channel",
    "instant",
    "lift",
    "poiseuille",
    "couette",
    "symmetric",
    "repulsive",
    "thesis",
    "no_slip",
    "free_slip",
    "explicit",
    "implicit",
];

/// Odd scalars and flow values.
const ODD: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "1e308",
    "-1e308",
    "5e-324",
    "1e-300",
    ".nan",
    ".inf",
    "-.inf",
    "~",
    "null",
    "true",
    "false",
    "yes",
    "no",
    "\"\"",
    "''",
    "abc",
    "\"0.5\"",
    "'12'",
    "[]",
    "{}",
    "[1, 2]",
    "[0.5, abc]",
    "{a: 1}",
    "{spacing: 0.02}",
    "0x1f",
    "0o17",
    "1_000",
    "1e",
    "--1",
    "+5",
    "1.5.2",
    "2024-01-01",
    "12:30",
    "&a 1",
    "*a",
    "*nope",
    "!!str 3",
    "!!float x",
    "!!binary aGk=",
    "|\n  text",
    ">\n  folded",
    "\"\\u0000\"",
    "é",
    "∞",
    "'",
    "\"",
    "[",
    "{",
    "]",
    "}",
    ":",
    "- 1",
    "? x",
    "#",
    "%YAML 1.2",
    "---",
    "...",
    "18446744073709551616",
    "-9223372036854775809",
    "4294967296",
    "1e400",
    "0.0000000000000000000001",
];

fn random_number(r: &mut Rng) -> String {
    let mag = 10f64.powi(r.below(25) as i32 - 12);
    let v = (r.next() >> 11) as f64 / (1u64 << 53) as f64 * mag;
    let v = if r.chance(0.2) { -v } else { v };
    match r.below(4) {
        0 => format!("{}", v.round() as i64),
        1 => format!("{v:e}"),
        _ => format!("{v}"),
    }
}

fn random_ident(r: &mut Rng) -> String {
    let alphabet = b"abcdefghijklmnopqrstuvwxyz_.0123456789 -";
    let n = 1 + r.below(12);
    (0..n).map(|_| r.pick(alphabet) as char).collect()
}

fn random_scalar(r: &mut Rng) -> String {
    match r.below(10) {
        0..=3 => random_number(r),
        4 => r.pick(WORDS).to_string(),
        5 => random_ident(r),
        6 => {
            let d = 1 + r.below(120);
            format!("{}1{}", "[".repeat(d), "]".repeat(d))
        }
        7 => "x".repeat(1 + r.below(5000)),
        _ => r.pick(ODD).to_string(),
    }
}

fn leaf(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

/// One random edit of a YAML text.
fn mutate(r: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    let n = lines.len();
    let i = r.below(n);
    match r.below(12) {
        0 => {
            lines.remove(i);
        }
        1 => {
            let l = lines[i].clone();
            lines.insert(r.below(n + 1), l);
        }
        2 => lines.swap(i, r.below(n)),
        3..=5 => {
            // Replace a value.
            if let Some((k, _)) = lines[i].split_once(':') {
                lines[i] = format!("{k}: {}", random_scalar(r));
            }
        }
        6 => {
            // Rename a key.
            let indent = lines[i].len() - lines[i].trim_start().len();
            if let Some((_, v)) = lines[i].split_once(':') {
                let k = if r.chance(0.7) {
                    leaf(r.pick(KEYS)).to_string()
                } else {
                    random_ident(r)
                };
                lines[i] = format!("{}{k}:{v}", " ".repeat(indent));
            }
        }
        7 => {
            // Insert a key with a value at some indentation.
            let indent = r.pick(&[0usize, 2, 4, 1, 3, 6]);
            let k = leaf(r.pick(KEYS)).to_string();
            let v = random_scalar(r);
            lines.insert(r.below(n + 1), format!("{}{k}: {v}", " ".repeat(indent)));
        }
        8 => {
            // Re-indent.
            let l = lines[i].trim_start().to_string();
            let indent = r.pick(&["", " ", "  ", "   ", "    ", "\t", "      "]);
            lines[i] = format!("{indent}{l}");
        }
        9 => {
            // Cut the text at a random character.
            let all = lines.join("\n");
            let cut = all
                .char_indices()
                .map(|(b, _)| b)
                .nth(r.below(all.chars().count() + 1))
                .unwrap_or(all.len());
            return all[..cut].to_string();
        }
        10 => {
            // Splice odd characters into a line.
            let l = &lines[i];
            let at = l
                .char_indices()
                .map(|(b, _)| b)
                .nth(r.below(l.chars().count() + 1))
                .unwrap_or(l.len());
            lines[i] = format!("{}{}{}", &l[..at], r.pick(ODD), &l[at..]);
        }
        _ => {
            // A section replaced by a scalar, or a scalar by a section.
            if let Some((k, _)) = lines[i].split_once(':') {
                lines[i] = if r.chance(0.5) {
                    format!("{k}: {}", random_scalar(r))
                } else {
                    let indent = k.len() - k.trim_start().len() + 2;
                    format!(
                        "{k}:\n{}{}: {}",
                        " ".repeat(indent),
                        leaf(r.pick(KEYS)),
                        random_scalar(r)
                    )
                };
            }
        }
    }
    let mut out = lines.join("\n");
    if r.chance(0.9) {
        out.push('\n');
    }
    out
}

fn random_set(r: &mut Rng) -> String {
    let mut key = if r.chance(0.85) {
        r.pick(KEYS).to_string()
    } else {
        random_ident(r)
    };
    if r.chance(0.05) {
        key.push('.');
    }
    if r.chance(0.05) {
        key = format!("{key}.{}", leaf(r.pick(KEYS)));
    }
    let value = if r.chance(0.5) {
        random_number(r)
    } else {
        random_scalar(r)
    };
    match r.below(20) {
        0 => key,
        1 => format!("={value}"),
        2 => format!("{key}=={value}"),
        3 => format!("{key}={value}={value}"),
        _ => format!("{key}={value}"),
    }
}

/// The most particles a built input may have (keeps each build to milliseconds).
const BUILD_CAP: f64 = 20_000.0;

#[derive(Default, Debug)]
struct Tally {
    tried: u64,
    with_sets: u64,
    valid: u64,
    built: u64,
    stepped: u64,
    panics: Vec<String>,
}

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into())
}

/// Parse, and for a valid input build, describe and step a reduced copy; record panics.
fn exercise(text: &str, sets: &[String], t: &mut Tally) {
    t.tried += 1;
    t.with_sets += u64::from(!sets.is_empty());
    let show = || format!("--- text:\n{text}\n--- sets: {sets:?}");
    let parsed = catch_unwind(AssertUnwindSafe(|| parse_case(text, "fuzz.yaml", sets)));
    let config = match parsed {
        Err(p) => {
            t.panics.push(format!(
                "parse_case panicked: {}\n{}",
                panic_text(p),
                show()
            ));
            return;
        }
        Ok(Err(_)) => return,
        Ok(Ok(c)) => c,
    };
    t.valid += 1;
    // A reduced copy: a coarse spacing keeps the build fast.
    let mut config = config;
    if config.numerics.spacing < 0.02 {
        let mut coarse = sets.to_vec();
        coarse.push("numerics.spacing=0.02".into());
        match catch_unwind(AssertUnwindSafe(|| parse_case(text, "fuzz.yaml", &coarse))) {
            Err(p) => {
                t.panics.push(format!(
                    "parse_case (coarse) panicked: {}\n{}",
                    panic_text(p),
                    show()
                ));
                return;
            }
            Ok(Err(_)) => return,
            Ok(Ok(c)) => config = c,
        }
    }
    if estimated_particles(&config) > BUILD_CAP {
        return;
    }
    let case = LoadedCase {
        config,
        text: text.to_string(),
        path: "fuzz.yaml".into(),
    };
    let built = catch_unwind(AssertUnwindSafe(|| {
        let mut sim = build_simulation(&case);
        let _ = describe(&sim);
        sim.step(case.config.run.t_end).is_ok()
    }));
    match built {
        Err(p) => t.panics.push(format!(
            "build/step panicked: {}\n{}",
            panic_text(p),
            show()
        )),
        Ok(stepped) => {
            t.built += 1;
            t.stepped += u64::from(stepped);
        }
    }
}

fn env_u64(name: &str, default: u64) -> u64 {
    let Ok(v) = std::env::var(name) else {
        return default;
    };
    let v = v.trim().replace('_', "");
    let parsed = match v.strip_prefix("0x") {
        Some(hex) => u64::from_str_radix(hex, 16),
        None => v.parse(),
    };
    parsed.unwrap_or_else(|_| panic!("{name}={v}: not a number"))
}

#[test]
fn random_case_files_and_sets_never_panic() {
    let n = env_u64("WCMPS_FUZZ_CASES", 2000);
    let seed = env_u64("WCMPS_FUZZ_SEED", 0x5eed_0007);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut bases: Vec<String> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    bases.sort();
    assert!(!bases.is_empty());
    // Make the shipped cases cheap to build, so that valid mutants get built too.
    let coarse: Vec<String> = bases
        .iter()
        .map(|b| {
            b.lines()
                .map(|l| {
                    if l.trim_start().starts_with("spacing:") {
                        "  spacing: 0.04".to_string()
                    } else {
                        l.to_string()
                    }
                })
                .collect::<Vec<_>>()
                .join("\n")
                + "\n"
        })
        .collect();
    bases.extend(coarse);

    let quiet = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut t = Tally::default();
    let t0 = std::time::Instant::now();
    for k in 0..n {
        let mut r = Rng(seed ^ k.wrapping_mul(0xA076_1D64_78BD_642F));
        let mut text = bases[r.below(bases.len())].clone();
        let edits = if r.chance(0.1) { 0 } else { 1 + r.below(4) };
        for _ in 0..edits {
            text = mutate(&mut r, &text);
        }
        let nsets = match r.below(10) {
            0..=4 => 0,
            5..=7 => 1,
            _ => 2 + r.below(3),
        };
        let sets: Vec<String> = (0..nsets).map(|_| random_set(&mut r)).collect();
        exercise(&text, &sets, &mut t);
        if t.panics.len() >= 5 {
            break;
        }
    }
    std::panic::set_hook(quiet);
    let summary = format!(
        "fuzz_config: {} inputs tried ({} with --set) in {:.1} s, seed {seed:#x}: {} valid, {} built, {} stepped, {} panics",
        t.tried,
        t.with_sets,
        t0.elapsed().as_secs_f64(),
        t.valid,
        t.built,
        t.stepped,
        t.panics.len()
    );
    println!("{summary}");
    let _ = std::fs::write(
        Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz_config.txt"),
        format!("{summary}\n"),
    );
    assert!(t.panics.is_empty(), "{summary}\n{}", t.panics.join("\n\n"));
    // The generator must reach the builder, or the test proves little.
    assert!(t.built > 0 || n < 100, "{summary}: no input was built");
}

/// The harness sees a panic: an unvalidated case (a required length left out) panics in the
/// builder, and `catch_unwind` reports it.
#[test]
fn harness_catches_a_panic() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/hydrostatic.yaml");
    let text = std::fs::read_to_string(path).unwrap();
    let mut config = parse_case(&text, "hydrostatic.yaml", &[]).unwrap();
    config.scene.tank_width = None;
    let case = LoadedCase {
        config,
        text,
        path: "hydrostatic.yaml".into(),
    };
    // (Its panic message is captured with the test's output.)
    let r = catch_unwind(AssertUnwindSafe(|| build_simulation(&case).state.len()));
    assert!(r.is_err());
}

//! Bad input, through the binary: malformed case files, command lines and output folders. Each
//! row must exit with code 2, print a message that names the file (or `--set`), the key, the line
//! and column of the value and the allowed range where there is one, and write nothing.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_wcmps");
const THESIS: &str = "cases/thesis-dam-break.yaml";
const WATER: &str = "cases/water-dam-break.yaml";
const HYDRO: &str = "cases/hydrostatic.yaml";
const HYDRO3: &str = "cases/hydrostatic-3d.yaml";

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("bad-input-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn shipped(file: &str) -> String {
    fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap()
}

/// Every file under `dir` with its size and modification time (the "nothing written" check).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, (u64, std::time::SystemTime)> {
    let mut out = BTreeMap::new();
    if !dir.exists() {
        return out;
    }
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        let meta = fs::metadata(&d).unwrap();
        out.insert(d.clone(), (meta.len(), meta.modified().unwrap()));
        if meta.is_dir() {
            for e in fs::read_dir(&d).unwrap() {
                todo.push(e.unwrap().path());
            }
        }
    }
    out
}

/// A row of the table: a case file (a shipped one with text replaced, or given text), the extra
/// arguments, and the pieces the message must hold. `@FILE` in `expect` stands for the case
/// file's path.
struct Row {
    name: &'static str,
    base: &'static str,
    /// (from, to) replacements in the base text; each `from` must occur.
    edits: &'static [(&'static str, &'static str)],
    /// Whole text instead of the base (when `Some`).
    text: Option<&'static str>,
    sets: &'static [&'static str],
    expect: &'static [&'static str],
}

const fn row(
    name: &'static str,
    base: &'static str,
    edits: &'static [(&'static str, &'static str)],
    expect: &'static [&'static str],
) -> Row {
    Row {
        name,
        base,
        edits,
        text: None,
        sets: &[],
        expect,
    }
}

const fn set_row(
    name: &'static str,
    sets: &'static [&'static str],
    expect: &'static [&'static str],
) -> Row {
    Row {
        name,
        base: THESIS,
        edits: &[],
        text: None,
        sets,
        expect,
    }
}

fn table() -> Vec<Row> {
    vec![
        // Unknown keys, at every level.
        row(
            "unknown-key-fluid",
            THESIS,
            &[("  viscosity: 350.0", "  viscosity: 350.0\n  colour: amber")],
            &[
                "@FILE:11:3:",
                "`fluid.colour`",
                "unknown field `colour`",
                "`density` or `viscosity`",
            ],
        ),
        row(
            "unknown-key-top",
            THESIS,
            &[("run:\n", "runs: 3\nrun:\n")],
            &["@FILE:", "`runs`", "unknown field `runs`"],
        ),
        row(
            "unknown-key-gate",
            THESIS,
            &[("    speed: 0.375", "    sped: 0.375")],
            &["@FILE:20:5:", "`scene.gate.sped`", "unknown field `sped`"],
        ),
        row(
            "unused-key-for-kind",
            HYDRO,
            &[("  tank_width: 0.2", "  tank_width: 0.2\n  slope_deg: 6")],
            &["@FILE:", "`scene.slope_deg`", "not used by scene kind"],
        ),
        // Wrong types.
        row(
            "type-viscosity-string",
            THESIS,
            &[("viscosity: 350.0", "viscosity: thick")],
            &[
                "@FILE:10:14:",
                "`fluid.viscosity`",
                "expected a number",
                "allowed (0, 10000000] Pa s",
            ],
        ),
        row(
            "type-density-quoted",
            THESIS,
            &[("density: 1420.0", "density: \"1420\"")],
            &[
                "@FILE:9:12:",
                "`fluid.density`",
                "expected a number",
                "allowed (0, 100000] kg/m^3",
            ],
        ),
        row(
            "type-threads-negative",
            THESIS,
            &[("  t_end: 20.0", "  t_end: 20.0\n  threads: -4")],
            &["@FILE:27:12:", "`run.threads`", "allowed [1, 1024]"],
        ),
        row(
            "type-profile-times-item",
            THESIS,
            &[("[0.5, 1.0, 5.0, 20.0]", "[0.5, soon, 5.0]")],
            &[
                "@FILE:29:",
                "`output.profile_times`",
                "expected a number",
                "allowed [0, 100000] s",
            ],
        ),
        row(
            "type-section-scalar",
            THESIS,
            &[(
                "numerics:\n  spacing: 0.01          # l0, m\n",
                "numerics: 0.01\n",
            )],
            &["@FILE:23:", "`numerics`", "not a single value"],
        ),
        row(
            "type-gate-list",
            THESIS,
            &[("speed: 0.375", "speed: [0.3, 0.4]")],
            &["@FILE:20:", "`scene.gate.speed`", "allowed (0, 100] m/s"],
        ),
        row(
            "unknown-scene-kind",
            THESIS,
            &[("kind: dam_break", "kind: dambreak")],
            &[
                "@FILE:12:9:",
                "`scene.kind`",
                "unknown variant `dambreak`",
                "`water_column`",
            ],
        ),
        row(
            "duplicate-key",
            THESIS,
            &[(
                "  viscosity: 350.0",
                "  viscosity: 350.0\n  viscosity: 35.0",
            )],
            &["@FILE:11:3:", "`fluid.viscosity`", "given twice"],
        ),
        row(
            "missing-section",
            THESIS,
            &[("run:\n  t_end: 20.0            # s\n", "")],
            &["@FILE:", "`run`", "required here but missing"],
        ),
        row(
            "missing-density",
            THESIS,
            &[(
                "  density: 1420.0        # kg/m^3, glucose syrup 95.8 % at 20 C\n",
                "",
            )],
            &[
                "@FILE:",
                "`fluid.density`",
                "missing",
                "allowed (0, 100000] kg/m^3",
            ],
        ),
        Row {
            name: "empty-file",
            base: THESIS,
            edits: &[],
            text: Some("# nothing here\n"),
            sets: &[],
            expect: &["@FILE:", "holds no case"],
        },
        Row {
            name: "not-yaml",
            base: THESIS,
            edits: &[],
            text: Some("fluid: {density: 1000, viscosity: [\n"),
            sets: &[],
            expect: &["@FILE:"],
        },
        // Non-positive physical values.
        row(
            "viscosity-negative",
            THESIS,
            &[("viscosity: 350.0", "viscosity: -350.0")],
            &[
                "@FILE:10:14:",
                "`fluid.viscosity`",
                "value -350 is out of range",
                "allowed (0, 10000000] Pa s",
            ],
        ),
        row(
            "viscosity-zero",
            THESIS,
            &[("viscosity: 350.0", "viscosity: 0")],
            &[
                "@FILE:10:14:",
                "`fluid.viscosity`",
                "value 0 is out of range",
                "allowed (0, 10000000] Pa s",
            ],
        ),
        row(
            "density-zero",
            THESIS,
            &[("density: 1420.0", "density: 0.0")],
            &[
                "@FILE:9:12:",
                "`fluid.density`",
                "value 0 is out of range",
                "allowed (0, 100000] kg/m^3",
            ],
        ),
        row(
            "density-negative",
            WATER,
            &[("density: 1000.0", "density: -1000.0")],
            &[
                "@FILE:6:12:",
                "`fluid.density`",
                "value -1000 is out of range",
                "allowed (0, 100000] kg/m^3",
            ],
        ),
        row(
            "spacing-zero",
            THESIS,
            &[("spacing: 0.01 ", "spacing: 0.0 ")],
            &[
                "@FILE:24:12:",
                "`numerics.spacing`",
                "value 0 is out of range",
                "allowed (0, 1] m",
            ],
        ),
        row(
            "spacing-negative",
            THESIS,
            &[("spacing: 0.01 ", "spacing: -0.01 ")],
            &[
                "@FILE:24:12:",
                "`numerics.spacing`",
                "value -0.01 is out of range",
                "allowed (0, 1] m",
            ],
        ),
        row(
            "spacing-too-fine",
            THESIS,
            &[("spacing: 0.01 ", "spacing: 0.00001 ")],
            &[
                "@FILE:24:12:",
                "`numerics.spacing`",
                "particles",
                "allowed at most 2e7",
            ],
        ),
        // Geometry.
        row(
            "spacing-larger-than-reservoir",
            THESIS,
            &[("spacing: 0.01 ", "spacing: 0.8 ")],
            &[
                "@FILE:24:12:",
                "`numerics.spacing`",
                "larger than scene.reservoir_length = 0.51 m",
                "allowed numerics.spacing (0, 0.255] m",
            ],
        ),
        row(
            "spacing-larger-than-column",
            WATER,
            &[("spacing: 0.0073", "spacing: 0.2")],
            &[
                "@FILE:",
                "`numerics.spacing`",
                "larger than scene.column_width = 0.146 m",
                "allowed numerics.spacing (0, 0.073] m",
            ],
        ),
        row(
            "reservoir-thinner-than-two-spacings",
            THESIS,
            &[("reservoir_length: 0.51 ", "reservoir_length: 0.015 ")],
            &[
                "@FILE:16:21:",
                "`scene.reservoir_length`",
                "less than 2 particle spacings",
                "at least 0.02 m",
            ],
        ),
        row(
            "reservoir-longer-than-canal",
            THESIS,
            &[("reservoir_length: 0.51 ", "reservoir_length: 4.5 ")],
            &[
                "@FILE:16:21:",
                "`scene.reservoir_length`",
                "not shorter than the canal",
                "allowed (0, 4) m",
            ],
        ),
        row(
            "slope-90",
            THESIS,
            &[("slope_deg: 0.0", "slope_deg: 90")],
            &[
                "@FILE:13:14:",
                "`scene.slope_deg`",
                "value 90 is out of range",
                "allowed [0, 60] degrees",
            ],
        ),
        row(
            "slope-120",
            THESIS,
            &[("slope_deg: 0.0", "slope_deg: 120.0")],
            &[
                "@FILE:13:14:",
                "`scene.slope_deg`",
                "allowed [0, 60] degrees",
            ],
        ),
        row(
            "slope-negative",
            THESIS,
            &[("slope_deg: 0.0", "slope_deg: -6")],
            &[
                "@FILE:13:14:",
                "`scene.slope_deg`",
                "allowed [0, 60] degrees",
            ],
        ),
        row(
            "fill-deeper-than-walls",
            THESIS,
            &[("fill_depth: 0.258 ", "fill_depth: 0.7 ")],
            &[
                "@FILE:17:15:",
                "`scene.fill_depth`",
                "deeper than the walls (scene.wall_height = 0.5 m)",
                "allowed (0, 0.5] m",
            ],
        ),
        row(
            "tank-fill-deeper-than-walls",
            HYDRO,
            &[("fill_depth: 0.2 ", "fill_depth: 0.31 ")],
            &[
                "@FILE:9:15:",
                "`scene.fill_depth`",
                "deeper than the walls",
                "allowed (0, 0.3] m",
            ],
        ),
        row(
            "column-higher-than-walls",
            WATER,
            &[("column_height: 0.292", "column_height: 0.9")],
            &[
                "@FILE:",
                "`scene.column_height`",
                "higher than the walls",
                "allowed (0, 0.6] m",
            ],
        ),
        row(
            "column-wider-than-tank",
            WATER,
            &[("column_width: 0.146", "column_width: 0.6")],
            &[
                "@FILE:",
                "`scene.column_width`",
                "wider than the tank",
                "allowed (0, 0.584] m",
            ],
        ),
        row(
            "numerics-out-of-range",
            THESIS,
            &[(
                "spacing: 0.01          # l0, m",
                "spacing: 0.01\n  cfl: 1.5",
            )],
            &[
                "@FILE:25:8:",
                "`numerics.cfl`",
                "value 1.5 is out of range",
                "allowed (0, 1]",
            ],
        ),
        row(
            "t-end-zero",
            THESIS,
            &[("t_end: 20.0", "t_end: 0")],
            &["@FILE:26:10:", "`run.t_end`", "allowed (0, 100000] s"],
        ),
        // Command-line overrides.
        set_row(
            "set-no-equals",
            &["numerics.spacing"],
            &["--set", "`numerics.spacing`", "expected KEY=VALUE"],
        ),
        set_row(
            "set-unknown-key",
            &["numerics.spacin=0.02"],
            &["--set", "`numerics.spacin`", "unknown field `spacin`"],
        ),
        set_row(
            "set-unknown-section",
            &["solver.spacing=0.02"],
            &["--set", "`solver.spacing`", "unknown field `solver`"],
        ),
        set_row(
            "set-wrong-type",
            &["numerics.spacing=fine"],
            &[
                "--set",
                "`numerics.spacing`",
                "expected f64",
                "allowed (0, 1] m",
            ],
        ),
        set_row(
            "set-empty-value",
            &["fluid.viscosity="],
            &["--set", "`fluid.viscosity`", "allowed (0, 10000000] Pa s"],
        ),
        set_row(
            "set-section-replaced-by-scalar",
            &["numerics=3"],
            &["--set", "`numerics`", "expected struct Numerics"],
        ),
        set_row(
            "set-value-as-section",
            &["fluid.density.value=3"],
            &[
                "--set",
                "`fluid.density.value`",
                "`fluid.density` is a value, not a section",
            ],
        ),
        set_row("set-empty-key", &["=3"], &["--set", "empty component"]),
        set_row(
            "set-out-of-range",
            &["run.t_end=1.0", "scene.slope_deg=90"],
            &[
                "--set: key `scene.slope_deg`",
                "`scene.slope_deg`",
                "allowed [0, 60] degrees",
            ],
        ),
        row(
            "boundary-extrapolated-with-semi-implicit-in-file",
            THESIS,
            &[(
                "  spacing: 0.01          # l0, m",
                "  spacing: 0.01\n  pressure: semi_implicit\n  boundary: extrapolated",
            )],
            &["@FILE:26:", "`numerics.boundary`", "semi_implicit"],
        ),
        set_row(
            "boundary-extrapolated-with-semi-implicit",
            &[
                "numerics.pressure=semi_implicit",
                "numerics.boundary=extrapolated",
            ],
            &["`numerics.boundary`", "semi_implicit"],
        ),
        // 3D: what is not built yet, and walls too close.
        set_row(
            "dimensions-out-of-range",
            &["scene.dimensions=4"],
            &["`scene.dimensions`", "allowed [2, 3]"],
        ),
        set_row(
            "symmetry-in-2d",
            &["scene.symmetry=true"],
            &["`scene.symmetry`", "scene.dimensions: 3"],
        ),
        row(
            "symmetry-in-a-scene-without-one",
            HYDRO3,
            &[("canal_width: 0.1 ", "symmetry: true\n  canal_width: 0.1 ")],
            &["@FILE:", "`scene.symmetry`", "has no symmetry plane"],
        ),
        set_row(
            "side-walls-in-2d",
            &["scene.side_walls=free_slip"],
            &["`scene.side_walls`", "scene.dimensions: 3"],
        ),
        set_row(
            "flume-half-width-too-narrow-in-3d",
            &[
                "scene.dimensions=3",
                "scene.canal_width=0.05",
                "scene.symmetry=true",
            ],
            &["`scene.canal_width`", "less than 3 particle spacings"],
        ),
        set_row(
            "flume-side-walls-too-close-in-3d",
            &["scene.dimensions=3", "scene.canal_width=0.02"],
            &["`scene.canal_width`", "less than 3 particle spacings"],
        ),
        row(
            "side-walls-too-close-in-3d",
            HYDRO3,
            &[("canal_width: 0.1 ", "canal_width: 0.02 ")],
            &[
                "@FILE:",
                "`scene.canal_width`",
                "less than 3 particle spacings",
            ],
        ),
        row(
            "tank-width-across-in-2d",
            HYDRO,
            &[(
                "  tank_width: 0.2",
                "  tank_width: 0.2
  canal_width: 0.1",
            )],
            &["@FILE:", "`scene.canal_width`", "not used by scene kind"],
        ),
        set_row(
            "density-diffusion-without-extrapolated",
            &["numerics.density_diffusion=0.3"],
            &["`numerics.density_diffusion`", "extrapolated only"],
        ),
        set_row(
            "density-diffusion-out-of-range",
            &[
                "numerics.boundary=extrapolated",
                "numerics.density_diffusion=2",
            ],
            &["`numerics.density_diffusion`", "allowed [0, 1]"],
        ),
        set_row(
            "ppe-coarse-below-two",
            &["numerics.pressure=semi_implicit", "numerics.ppe.coarse=1.5"],
            &[
                "`numerics.ppe.coarse`",
                "1.5 l0",
                "allowed 0 (no coarse level) or [2, 64] l0",
            ],
        ),
        set_row(
            "set-second-of-two-wrong",
            &["numerics.spacing=0.02", "numerics.cfl=fast"],
            &[
                "--set numerics.cfl=fast",
                "`numerics.cfl`",
                "expected f64",
                "allowed (0, 1]",
            ],
        ),
        set_row(
            "set-non-finite",
            &["fluid.viscosity=.inf"],
            &["--set", "`fluid.viscosity`"],
        ),
        set_row(
            "set-spacing-larger-than-reservoir",
            &["numerics.spacing=0.6"],
            &[
                "--set",
                "`numerics.spacing`",
                "larger than scene.reservoir_length = 0.51 m",
                "allowed numerics.spacing (0, 0.255] m",
            ],
        ),
    ]
}

/// Run `wcmps ARGS`; return (exit code, stderr).
fn wcmps(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The expected pieces missing from `stderr`. The file's path is matched as `@FILE`, so that a
/// word of the file's name cannot stand in for a word of the message.
fn check_message(what: &str, stderr: &str, expect: &[&str], file: &str) -> Vec<String> {
    let body = stderr.replace(file, "@FILE");
    let mut bad = Vec::new();
    for e in expect {
        if !body.contains(e) {
            bad.push(format!(
                "{what}: the message lacks `{e}`:\n  {}",
                stderr.trim()
            ));
        }
    }
    if stderr.contains("panicked") {
        bad.push(format!("{what}: panicked:\n  {}", stderr.trim()));
    }
    bad
}

#[test]
fn bad_case_files_and_sets() {
    let dir = scratch("table");
    let mut failures = Vec::new();
    let rows = table();
    for r in &rows {
        let text = match r.text {
            Some(t) => t.to_string(),
            None => {
                let mut t = shipped(r.base);
                for (from, to) in r.edits {
                    assert!(
                        t.contains(from),
                        "{}: `{from}` is not in {}",
                        r.name,
                        r.base
                    );
                    t = t.replacen(from, to, 1);
                }
                t
            }
        };
        let file = dir.join(format!("{}.yaml", r.name));
        fs::write(&file, &text).unwrap();
        let file_s = file.display().to_string();
        let out = dir.join(format!("{}-out", r.name));
        let mut sets: Vec<&str> = Vec::new();
        for s in r.sets {
            sets.push("--set");
            sets.push(s);
        }
        let mut check: Vec<&str> = vec!["check", &file_s];
        check.extend(&sets);
        let out_s = out.display().to_string();
        let mut run: Vec<&str> = vec!["run", &file_s, "--out", &out_s, "--quiet"];
        run.extend(&sets);
        for (what, args) in [("check", &check), ("run", &run)] {
            let (code, stderr) = wcmps(args);
            let what = format!("{} ({what})", r.name);
            if code != Some(2) {
                failures.push(format!(
                    "{what}: exit code {code:?}, not 2:\n  {}",
                    stderr.trim()
                ));
            }
            failures.extend(check_message(&what, &stderr, r.expect, &file_s));
        }
        if out.exists() {
            failures.push(format!("{}: wrote {}", r.name, out.display()));
        }
        // Shown with `--nocapture`: the table of inputs and messages.
        let (_, stderr) = wcmps(&check);
        println!("{:<36} {}", r.name, stderr.trim());
    }
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        rows.len(),
        failures.join("\n")
    );
}

#[test]
fn missing_case_file() {
    let dir = scratch("missing");
    let file = dir.join("no-such-case.yaml");
    let file_s = file.display().to_string();
    let out = dir.join("out");
    let out_s = out.display().to_string();
    for args in [
        vec!["check", &file_s],
        vec!["run", &file_s, "--out", &out_s],
    ] {
        let (code, stderr) = wcmps(&args);
        assert_eq!(code, Some(2), "{stderr}");
        assert!(
            stderr.contains(&file_s) && stderr.contains("cannot read the case file"),
            "{stderr}"
        );
    }
    assert!(!out.exists());
}

/// A tiny, short version of the thesis case that runs in well under a second.
fn tiny_case(dir: &Path, name: &str, t_end: f64) -> String {
    let text = shipped(THESIS)
        .replace("spacing: 0.01 ", "spacing: 0.04 ")
        .replace("t_end: 20.0", &format!("t_end: {t_end}"))
        .replace("interval: 0.1 ", "interval: 0.01 ")
        .replace("profile_times: [0.5, 1.0, 5.0, 20.0]", "profile_times: []");
    let file = dir.join(format!("{name}.yaml"));
    fs::write(&file, text).unwrap();
    file.display().to_string()
}

#[test]
fn unusable_output_folders() {
    let dir = scratch("outputs");
    let case = tiny_case(&dir, "tiny", 0.02);
    let other = tiny_case(&dir, "other", 0.03);

    // A path under a regular file (cannot be created, even as root).
    let plain = dir.join("plain-file");
    fs::write(&plain, "not a folder\n").unwrap();
    let under = plain.join("out");
    let under_s = under.display().to_string();
    // The output folder is itself a regular file.
    let plain_s = plain.display().to_string();

    // A folder with another case's results (a finished run with checkpoints).
    let done = dir.join("done");
    let done_s = done.display().to_string();
    let (code, stderr) = wcmps(&["run", &other, "--out", &done_s, "--quiet"]);
    assert_eq!(code, Some(0), "the tiny run failed: {stderr}");
    // A folder with a series.csv but no checkpoint (a run killed early).
    let killed = dir.join("killed");
    fs::create_dir_all(&killed).unwrap();
    fs::write(killed.join("series.csv"), "t,dt\n").unwrap();
    let killed_s = killed.display().to_string();
    // A campaign's folder.
    let camp = dir.join("campaign");
    fs::create_dir_all(&camp).unwrap();
    fs::write(camp.join("campaign.json"), "{}\n").unwrap();
    let camp_s = camp.display().to_string();

    let rows: [(&str, &str, &[&str]); 5] = [
        (
            "under-a-file",
            &under_s,
            &["--out", &under_s, "cannot create the output folder"],
        ),
        (
            "is-a-file",
            &plain_s,
            &["--out", &plain_s, "is a file, not a folder"],
        ),
        (
            "another-case",
            &done_s,
            &[&done_s, "holds a run of a different case", "--fresh"],
        ),
        (
            "series-without-checkpoint",
            &killed_s,
            &[
                "--out",
                &killed_s,
                "already holds results (series.csv)",
                "--fresh",
            ],
        ),
        (
            "campaign-folder",
            &camp_s,
            &["--out", &camp_s, "already holds results (campaign.json)"],
        ),
    ];
    let mut failures = Vec::new();
    for (name, out, expect) in rows {
        let before = snapshot(&dir);
        let (code, stderr) = wcmps(&["run", &case, "--out", out, "--quiet"]);
        if code != Some(2) {
            failures.push(format!(
                "{name}: exit code {code:?}, not 2: {}",
                stderr.trim()
            ));
        }
        failures.extend(check_message(name, &stderr, expect, &case));
        if snapshot(&dir) != before {
            failures.push(format!("{name}: the scratch folder changed"));
        }
        println!("{name:<36} {}", stderr.trim());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Empty and duplicated campaign matrices (the campaign code refuses them with exit code 2).
#[test]
fn bad_campaign_matrices() {
    let dir = scratch("campaigns");
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join(THESIS);
    let head = format!(
        "name: bad\nbase: {}\nset:\n  numerics.spacing: 0.04\n",
        base.display()
    );
    let rows: [(&str, String, &[&str]); 4] = [
        (
            "no-matrix-axes",
            format!("{head}matrix: {{}}\n"),
            &["`matrix`", "no axes"],
        ),
        (
            "axis-without-values",
            format!("{head}matrix:\n  scene.slope_deg: []\n"),
            &["`scene.slope_deg`", "no values"],
        ),
        (
            "value-listed-twice",
            format!("{head}matrix:\n  scene.slope_deg: [0, 6, 0]\n"),
            &["`scene.slope_deg`", "listed twice"],
        ),
        (
            "axis-given-twice",
            format!("{head}matrix:\n  scene.slope_deg: [0]\n  scene.slope_deg: [6]\n"),
            &["@FILE:7:3:", "scene.slope_deg"],
        ),
    ];
    let mut failures = Vec::new();
    for (name, text, expect) in rows {
        let file = dir.join(format!("{name}.yaml"));
        fs::write(&file, text).unwrap();
        let file_s = file.display().to_string();
        let out = dir.join(format!("{name}-out"));
        let out_s = out.display().to_string();
        for args in [
            vec!["campaign", &file_s, "--dry-run"],
            vec!["campaign", &file_s, "--out", &out_s],
        ] {
            let (code, stderr) = wcmps(&args);
            if code != Some(2) {
                failures.push(format!(
                    "{name}: exit code {code:?}, not 2: {}",
                    stderr.trim()
                ));
            }
            let mut want = vec!["@FILE"];
            want.extend(expect);
            failures.extend(check_message(name, &stderr, &want, &file_s));
        }
        if out.exists() {
            failures.push(format!("{name}: wrote {}", out.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

//! Checkpoints: the whole `State` plus the few run counters the outputs depend on, in one binary
//! file that a resumed run continues from bit for bit.
//!
//! Layout (little-endian): magic `WCMPSCK2`, the resolved case's `config_hash` (16 ASCII hex
//! digits), scalars (t, step, dt, dt_limit, v_max, a_max, gate_active, neighbour rebuilds, wall
//! seconds so far, steps per time-step limit, conjugate-gradient iterations so far), the particle count and every per-particle array of
//! `State` in declaration order; then the FNV-1a 64 hash of all the bytes before it. A file whose
//! length or hash does not match is refused.
//!
//! Files are `DIR/checkpoints/step_NNNNNNNNNN.ckpt`, written to a temporary file, fsynced and
//! renamed into place; the two newest are kept.

use crate::config::fnv1a;
use crate::state::{DtLimit, Kind, State};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"WCMPSCK2";
/// The format before the CG iteration count was added (refused with a clear message).
const MAGIC_V1: &[u8; 8] = b"WCMPSCK1";

/// A checkpoint: the state and the run counters that are not part of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// `config_hash` of the resolved case.
    pub config_hash: String,
    pub state: State,
    /// Neighbour-list rebuilds so far (a series column).
    pub rebuilds: u64,
    /// Wall-clock seconds the run had taken (the series' `wall_s` continues from it).
    pub wall_s: f64,
    /// Steps for which each time-step limit was active (acoustic, viscous, force, cap).
    pub limit_steps: [u64; DtLimit::COUNT],
    /// Conjugate-gradient iterations of the implicit viscosity so far (a series column).
    pub cg_iterations: u64,
}

/// The folder of the checkpoints of a run folder.
pub fn dir_of(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoints")
}

fn put_f64s(b: &mut Vec<u8>, a: &[f64]) {
    b.reserve(a.len() * 8);
    for v in a {
        b.extend_from_slice(&v.to_le_bytes());
    }
}

fn put_u32s(b: &mut Vec<u8>, a: &[u32]) {
    b.reserve(a.len() * 4);
    for v in a {
        b.extend_from_slice(&v.to_le_bytes());
    }
}

impl Checkpoint {
    /// Serialise, checksum included.
    pub fn encode(&self) -> Vec<u8> {
        let s = &self.state;
        let n = s.len();
        let mut b = Vec::with_capacity(128 + n * (12 * 8 + 2 * 4 + 2));
        b.extend_from_slice(MAGIC);
        let mut h = [b'0'; 16];
        for (d, c) in h.iter_mut().zip(self.config_hash.bytes()) {
            *d = c;
        }
        b.extend_from_slice(&h);
        b.extend_from_slice(&s.t.to_le_bytes());
        b.extend_from_slice(&s.step.to_le_bytes());
        b.extend_from_slice(&s.dt.to_le_bytes());
        b.push(s.dt_limit.code());
        b.extend_from_slice(&s.v_max.to_le_bytes());
        b.extend_from_slice(&s.a_max.to_le_bytes());
        b.push(s.gate_active as u8);
        b.extend_from_slice(&self.rebuilds.to_le_bytes());
        b.extend_from_slice(&self.wall_s.to_le_bytes());
        for c in self.limit_steps {
            b.extend_from_slice(&c.to_le_bytes());
        }
        b.extend_from_slice(&self.cg_iterations.to_le_bytes());
        b.extend_from_slice(&(n as u64).to_le_bytes());
        for a in [&s.x, &s.y, &s.u, &s.v, &s.p, &s.n] {
            put_f64s(&mut b, a);
        }
        b.extend(s.kind.iter().map(|k| k.code()));
        put_u32s(&mut b, &s.id);
        b.extend(s.surface.iter().map(|&f| f as u8));
        for a in [&s.nx, &s.ny, &s.depth] {
            put_f64s(&mut b, a);
        }
        put_u32s(&mut b, &s.mirror);
        for a in [&s.x_ref, &s.y_ref] {
            put_f64s(&mut b, a);
        }
        let sum = fnv1a(&b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    /// Parse and verify; the error says what is wrong.
    pub fn decode(bytes: &[u8]) -> Result<Checkpoint, String> {
        if bytes.len() >= 8 && &bytes[..8] == MAGIC_V1 {
            return Err(
                "written by an older wcmps (checkpoint format 1, before the CG iteration \
                        count): resume it with that version, or run the case afresh"
                    .into(),
            );
        }
        if bytes.len() < 8 + 16 + 8 || &bytes[..8] != MAGIC {
            return Err("not a wcmps checkpoint (bad magic or too short)".into());
        }
        let (body, tail) = bytes.split_at(bytes.len() - 8);
        let stored = u64::from_le_bytes(tail.try_into().expect("8 bytes"));
        let sum = fnv1a(body);
        if stored != sum {
            return Err(format!(
                "checksum mismatch (stored {stored:016x}, computed {sum:016x}): the file is corrupt or truncated"
            ));
        }
        let mut r = Reader { b: body, at: 8 };
        let config_hash = String::from_utf8_lossy(r.take(16)?).into_owned();
        let t = r.f64()?;
        let step = r.u64()?;
        let dt = r.f64()?;
        let dt_limit = DtLimit::from_code(r.u8()?).ok_or("bad dt_limit code")?;
        let v_max = r.f64()?;
        let a_max = r.f64()?;
        let gate_active = r.u8()? != 0;
        let rebuilds = r.u64()?;
        let wall_s = r.f64()?;
        let mut limit_steps = [0u64; DtLimit::COUNT];
        for c in limit_steps.iter_mut() {
            *c = r.u64()?;
        }
        let cg_iterations = r.u64()?;
        let n = r.u64()? as usize;
        let expect = n * (11 * 8 + 2 * 4 + 2);
        if body.len() - r.at != expect {
            return Err(format!(
                "{} array bytes for {n} particles, expected {expect}",
                body.len() - r.at
            ));
        }
        let (x, y, u, v, p, nd) = (
            r.f64s(n)?,
            r.f64s(n)?,
            r.f64s(n)?,
            r.f64s(n)?,
            r.f64s(n)?,
            r.f64s(n)?,
        );
        let kind = r
            .take(n)?
            .iter()
            .map(|&c| Kind::from_code(c).ok_or_else(|| format!("bad kind code {c}")))
            .collect::<Result<Vec<_>, _>>()?;
        let id = r.u32s(n)?;
        let surface = r.take(n)?.iter().map(|&c| c != 0).collect();
        let (nx, ny, depth) = (r.f64s(n)?, r.f64s(n)?, r.f64s(n)?);
        let mirror = r.u32s(n)?;
        let (x_ref, y_ref) = (r.f64s(n)?, r.f64s(n)?);
        Ok(Checkpoint {
            config_hash,
            state: State {
                t,
                step,
                dt,
                dt_limit,
                v_max,
                a_max,
                gate_active,
                x,
                y,
                u,
                v,
                p,
                n: nd,
                kind,
                id,
                surface,
                nx,
                ny,
                depth,
                mirror,
                x_ref,
                y_ref,
            },
            rebuilds,
            wall_s,
            limit_steps,
            cg_iterations,
        })
    }

    /// Write into `DIR/checkpoints/` (temporary file, fsync, rename, fsync of the folder) and
    /// keep the two newest. On failure the temporary file is removed and the older checkpoints
    /// are left as they were.
    pub fn write(&self, run_dir: &Path) -> Result<PathBuf, String> {
        let dir = dir_of(run_dir);
        fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let name = format!("step_{:010}.ckpt", self.state.step);
        let path = dir.join(&name);
        let tmp = dir.join(format!(".{name}.tmp"));
        let bytes = self.encode();
        let res = (|| -> std::io::Result<()> {
            let mut f = fs::File::create(&tmp)?;
            f.write_all(&bytes)?;
            f.sync_all()?;
            drop(f);
            fs::rename(&tmp, &path)?;
            if let Ok(d) = fs::File::open(&dir) {
                let _ = d.sync_all();
            }
            Ok(())
        })();
        if let Err(e) = res {
            let _ = fs::remove_file(&tmp);
            return Err(format!("cannot write checkpoint {}: {e}", path.display()));
        }
        for (_, old) in list(run_dir).into_iter().skip(2) {
            let _ = fs::remove_file(old);
        }
        Ok(path)
    }
}

/// The checkpoint files of a run folder, newest (highest step) first.
pub fn list(run_dir: &Path) -> Vec<(u64, PathBuf)> {
    let mut v: Vec<(u64, PathBuf)> = fs::read_dir(dir_of(run_dir))
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let step = name
                .strip_prefix("step_")?
                .strip_suffix(".ckpt")?
                .parse()
                .ok()?;
            Some((step, e.path()))
        })
        .collect();
    v.sort_by_key(|a| std::cmp::Reverse(a.0));
    v
}

/// The newest checkpoint that reads back and verifies; corrupt ones are skipped with a warning
/// on stderr. `None` when there is no valid one.
pub fn latest_valid(run_dir: &Path) -> Option<(PathBuf, Checkpoint)> {
    for (_, path) in list(run_dir) {
        match fs::read(&path)
            .map_err(|e| e.to_string())
            .and_then(|b| Checkpoint::decode(&b))
        {
            Ok(c) => return Some((path, c)),
            Err(e) => eprintln!("warning: skipping checkpoint {}: {e}", path.display()),
        }
    }
    None
}

/// What a run folder holds for a run of the case with `config_hash`: `Ok(None)` when there are no
/// checkpoints, the newest valid checkpoint when it is of this case, and a message a person can
/// act on when the folder belongs to another case or none of its checkpoints is valid.
pub fn find_resume(
    run_dir: &Path,
    config_hash: &str,
) -> Result<Option<(PathBuf, Checkpoint)>, String> {
    if list(run_dir).is_empty() {
        return Ok(None);
    }
    match latest_valid(run_dir) {
        None => Err(format!(
            "{} holds checkpoints but none of them is valid; pass --fresh to move the results aside and start over",
            dir_of(run_dir).display()
        )),
        Some((path, c)) if c.config_hash != config_hash => Err(format!(
            "{} holds a run of a different case (checkpoint {} has config hash {}, this case has {}); \
             use another --out folder, or pass --fresh to move those results aside",
            run_dir.display(),
            path.display(),
            c.config_hash,
            config_hash
        )),
        Some(found) => Ok(Some(found)),
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.at + n > self.b.len() {
            return Err("truncated".into());
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8")))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8")))
    }
    fn f64s(&mut self, n: usize) -> Result<Vec<f64>, String> {
        Ok(self
            .take(n * 8)?
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8")))
            .collect())
    }
    fn u32s(&mut self, n: usize) -> Result<Vec<u32>, String> {
        Ok(self
            .take(n * 4)?
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().expect("4")))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleSet;
    use std::time::Instant;

    fn synthetic(n: usize) -> Checkpoint {
        let mut ps = ParticleSet::default();
        for i in 0..n {
            ps.fluid(i as f64 * 1e-3, (i % 97) as f64 * 1e-3);
        }
        let mut s = ps.into_state(vec![1.5; n], 30.0);
        s.t = 0.123;
        s.step = 4567;
        s.surface[3.min(n - 1)] = true;
        Checkpoint {
            config_hash: "0123456789abcdef".into(),
            state: s,
            rebuilds: 9,
            wall_s: 1.25,
            limit_steps: [1, 2, 3, 4, 5],
            cg_iterations: 77,
        }
    }

    #[test]
    fn round_trip_and_corruption() {
        let c = synthetic(1000);
        let b = c.encode();
        assert_eq!(Checkpoint::decode(&b).unwrap(), c);
        let mut bad = b.clone();
        bad[b.len() / 2] ^= 0x10;
        assert!(Checkpoint::decode(&bad).unwrap_err().contains("checksum"));
        assert!(Checkpoint::decode(&b[..b.len() - 100]).is_err());
    }

    /// Prints the time to write a checkpoint of 1e4 and 1e5 particles (see the note).
    #[test]
    fn write_time() {
        let dir = std::env::temp_dir().join(format!("wcmps-ckpt-time-{}", std::process::id()));
        for n in [10_000usize, 100_000] {
            let mut c = synthetic(n);
            let t0 = Instant::now();
            let reps = 3;
            for k in 0..reps {
                c.state.step = k;
                c.write(&dir).unwrap();
            }
            let per = t0.elapsed().as_secs_f64() / reps as f64;
            let size = fs::metadata(&list(&dir)[0].1).unwrap().len();
            eprintln!(
                "checkpoint of {n} particles: {:.1} ms, {:.2} MB (encode + checksum + write + fsync + rename)",
                per * 1e3,
                size as f64 / 1e6
            );
            assert_eq!(list(&dir).len(), 2);
            let (_, back) = latest_valid(&dir).unwrap();
            assert_eq!(back, c);
        }
        let _ = fs::remove_dir_all(&dir);
    }
}

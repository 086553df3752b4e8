//! Depth profiles: `profiles/h_tNNNN.NNNN.csv` and `/profiles/` of `case.h5`.

use crate::analysis::depth_profile;
use crate::analysis::front::{
    centreline_fluid_x, centreline_layers, depth_sorted, smoothed_profile,
};
use crate::io::hdf5::CaseH5;
use crate::io::{write_atomic, IoError};
use crate::mps::Simulation;
use std::path::Path;

/// A depth profile (m): the bin centres along the bed, the smoothed bed-normal depth and the
/// whole-particle binned depth (3D: averaged across the width), and in 3D the smoothed depth on
/// the centreline (the fluid within one spacing of the centreline plane).
pub(super) struct Profile {
    pub x: Vec<f64>,
    pub h: Vec<f64>,
    pub binned: Vec<f64>,
    pub centreline: Option<Vec<f64>>,
}

/// The [`Profile`] of `sim`, bins of `bin` spacings.
pub(super) fn profile_of(sim: &Simulation, bin: f64) -> Profile {
    let p = &sim.params;
    let x_max = if p.bounds[1].is_finite() {
        p.bounds[1]
    } else {
        1.0
    };
    let (x, mut binned) = depth_profile(&sim.state, p.l0, bin * p.l0, x_max);
    let (_, mut h) = smoothed_profile(&sim.state, p.l0, bin * p.l0, x_max);
    let mut centreline = None;
    if sim.state.three_d() {
        // Every layer across the width counted its particles: the width-averaged depth.
        let layers = (p.bounds_z[1] - p.bounds_z[0]) / p.l0;
        binned
            .iter_mut()
            .chain(h.iter_mut())
            .for_each(|v| *v /= layers);
        let n = centreline_layers(p).max(1) as f64;
        centreline = centreline_fluid_x(&sim.state, p).map(|xs| {
            x.iter()
                .map(|&xc| depth_sorted(&xs, p.l0, xc) / n)
                .collect()
        });
    }
    Profile {
        x,
        h,
        binned,
        centreline,
    }
}

/// Write the profile labelled `t` (s) as CSV and append it to `h5`.
pub(super) fn write(
    sim: &Simulation,
    dir: &Path,
    t: f64,
    bin: f64,
    h5: &mut CaseH5,
) -> Result<(), IoError> {
    let pr = profile_of(sim, bin);
    let three = pr.centreline.is_some();
    let mut text = format!(
        "# depth profile at t = {t} s; x along the bed from the back wall (m), h bed-normal depth \
         (m, smoothed: B-spline over +-2 l0), h_binned (m, whole particles per bin){}\nx,h,h_binned{}\n",
        if three {
            "; 3D: h and h_binned averaged across the width, h_centreline the smoothed depth of \
             the fluid within l0 of the centreline plane"
        } else {
            ""
        },
        if three { ",h_centreline" } else { "" }
    );
    for (k, ((x, h), hb)) in pr.x.iter().zip(&pr.h).zip(&pr.binned).enumerate() {
        text.push_str(&format!("{x:.6},{h:.6e},{hb:.6e}"));
        if let Some(c) = &pr.centreline {
            text.push_str(&format!(",{:.6e}", c[k]));
        }
        text.push('\n');
    }
    let path = dir.join("profiles").join(format!("h_t{t:09.4}.csv"));
    write_atomic(&path, text.as_bytes()).map_err(IoError::file(&path))?;
    let mut depths = vec![&pr.h[..], &pr.binned[..]];
    depths.extend(pr.centreline.as_deref());
    h5.append_profile(t, sim.state.step, &depths)
}

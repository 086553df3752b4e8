//! Depth profiles: `profiles/h_tNNNN.NNNN.csv` and `/profiles/` of `case.h5`.

use crate::analysis::{depth_profile, front::smoothed_profile};
use crate::io::hdf5::CaseH5;
use crate::io::{write_atomic, IoError};
use crate::mps::Simulation;
use std::path::Path;

/// Bin centres (m), smoothed bed-normal depths and whole-particle binned depths (m) of `sim`,
/// bins of `bin` spacings (3D: averaged across the width).
pub(super) fn profile_of(sim: &Simulation, bin: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let p = &sim.params;
    let x_max = if p.bounds[1].is_finite() {
        p.bounds[1]
    } else {
        1.0
    };
    let (xc, mut binned) = depth_profile(&sim.state, p.l0, bin * p.l0, x_max);
    let (_, mut h) = smoothed_profile(&sim.state, p.l0, bin * p.l0, x_max);
    if sim.state.three_d() {
        // Every layer across the width counted its particles: the width-averaged depth.
        let layers = (p.bounds_z[1] - p.bounds_z[0]) / p.l0;
        binned
            .iter_mut()
            .chain(h.iter_mut())
            .for_each(|v| *v /= layers);
    }
    (xc, h, binned)
}

/// Write the profile labelled `t` (s) as CSV and append it to `h5`.
pub(super) fn write(
    sim: &Simulation,
    dir: &Path,
    t: f64,
    bin: f64,
    h5: &mut CaseH5,
) -> Result<(), IoError> {
    let (xc, h, hb) = profile_of(sim, bin);
    let mut text = format!(
        "# depth profile at t = {t} s; x along the bed from the back wall (m), h bed-normal depth \
         (m, smoothed: B-spline over +-2 l0), h_binned (m, whole particles per bin)\nx,h,h_binned\n"
    );
    for ((x, h), hb) in xc.iter().zip(&h).zip(&hb) {
        text.push_str(&format!("{x:.6},{h:.6e},{hb:.6e}\n"));
    }
    let path = dir.join("profiles").join(format!("h_t{t:09.4}.csv"));
    write_atomic(&path, text.as_bytes()).map_err(IoError::file(&path))?;
    h5.append_profile(t, sim.state.step, &h, &hb)
}

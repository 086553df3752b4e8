//! Depth profiles: `profiles/h_tNNNN.NNNN.csv` and `/profiles/` of `case.h5`.

use crate::analysis::depth_profile;
use crate::io::hdf5::CaseH5;
use crate::io::{write_atomic, IoError};
use crate::mps::Simulation;
use std::path::Path;

/// Bin centres (m) and bed-normal depths (m) of `sim`, bins of `bin` spacings.
pub(super) fn profile_of(sim: &Simulation, bin: f64) -> (Vec<f64>, Vec<f64>) {
    let p = &sim.params;
    let x_max = if p.bounds[1].is_finite() {
        p.bounds[1]
    } else {
        1.0
    };
    depth_profile(&sim.state, p.l0, bin * p.l0, x_max)
}

/// Write the profile labelled `t` (s) as CSV and append it to `h5`.
pub(super) fn write(
    sim: &Simulation,
    dir: &Path,
    t: f64,
    bin: f64,
    h5: &mut CaseH5,
) -> Result<(), IoError> {
    let (xc, h) = profile_of(sim, bin);
    let mut text = format!("# depth profile at t = {t} s; x along the bed from the back wall (m), h bed-normal depth (m)\nx,h\n");
    for (x, h) in xc.iter().zip(&h) {
        text.push_str(&format!("{x:.6},{h:.6e}\n"));
    }
    let path = dir.join("profiles").join(format!("h_t{t:09.4}.csv"));
    write_atomic(&path, text.as_bytes()).map_err(IoError::file(&path))?;
    h5.append_profile(t, sim.state.step, &h)
}

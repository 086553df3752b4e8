//! The viscous prediction u* = u + Δt (ν∇²u + g + f): [`explicit`] (the thesis's scheme, under a
//! viscous time-step limit) or [`implicit`] (conjugate gradients, no viscous limit). Which one a
//! case uses is `Params::implicit`, resolved from [`ViscousScheme`](super::schemes::ViscousScheme).

pub mod explicit;
pub mod implicit;
pub mod mirror;

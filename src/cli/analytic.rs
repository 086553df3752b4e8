//! `wcmps analytic front`: the analytical fronts of `analytic.rs` as CSV, so the report and
//! anything else outside the crate reads the one implementation.
//!
//! Parameters are the physics.md §3 ones: q (fluid area per unit width, m²), ν (m²/s), α (deg),
//! H (depth at the gate, m), L (reservoir length, m), μ (Pa·s), ρ (kg/m³). What is not given is
//! derived where it can be: ν = μ/ρ, q = L (H − (L/2) tan α).

use super::exit::CliError;
use clap::{Args, ValueEnum};
use std::fmt::Write;
use wcmps::analysis::analytic;

/// The front laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Law {
    /// Huppert (1982a), horizontal bed: x_f ∝ t^(1/5) (needs q, ν).
    Huppert,
    /// Huppert (1982b), inclined bed, long-time kinematic wave: x_f ∝ t^(1/3) (needs q, ν, α > 0).
    HuppertInclined,
    /// Debiane (2000), horizontal bed (needs H, L, μ, ρ; NaN before its range of validity).
    Debiane,
    /// Debiane (2000) / Hunt (1994), inclined bed, shock plus head (needs H, L, μ, ρ, α > 0).
    DebianeInclined,
}

impl Law {
    /// The CSV column name.
    pub fn name(self) -> &'static str {
        match self {
            Law::Huppert => "huppert",
            Law::HuppertInclined => "huppert_inclined",
            Law::Debiane => "debiane",
            Law::DebianeInclined => "debiane_inclined",
        }
    }

    /// The name on the command line.
    pub fn cli_name(self) -> String {
        self.name().replace('_', "-")
    }
}

/// Arguments of `wcmps analytic front`.
#[derive(Debug, Clone, Args)]
pub struct FrontArgs {
    /// Laws to print, comma-separated (one column each, in this order).
    #[arg(long, value_delimiter = ',', required = true)]
    pub law: Vec<Law>,
    /// Fluid area per unit width q, m² (default L (H − (L/2) tan α)).
    #[arg(long)]
    pub q: Option<f64>,
    /// Kinematic viscosity ν, m²/s (default μ/ρ).
    #[arg(long)]
    pub nu: Option<f64>,
    /// Bed slope α, degrees.
    #[arg(long = "slope-deg", default_value_t = 0.0)]
    pub slope_deg: f64,
    /// Depth at the gate H, m.
    #[arg(long = "H")]
    pub h: Option<f64>,
    /// Reservoir length L along the bed, m.
    #[arg(long = "L")]
    pub l: Option<f64>,
    /// Dynamic viscosity μ, Pa·s.
    #[arg(long)]
    pub mu: Option<f64>,
    /// Density ρ, kg/m³.
    #[arg(long)]
    pub rho: Option<f64>,
    /// Gravity, m/s².
    #[arg(long, default_value_t = 9.81)]
    pub g: f64,
    /// Times, comma-separated, s.
    #[arg(long, value_delimiter = ',')]
    pub t: Vec<f64>,
    /// Log-spaced times START:END:N, s (added to --t).
    #[arg(long = "t-log", value_name = "START:END:N")]
    pub t_log: Option<String>,
    /// Evenly spaced times START:END:N, s (added to --t).
    #[arg(long = "t-lin", value_name = "START:END:N")]
    pub t_lin: Option<String>,
}

/// What is wrong with the command line of `wcmps analytic front`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrontError {
    /// A time range that is not START:END:N.
    #[error("bad time range `{0}`: expected START:END:N, e.g. 0.01:20:50")]
    BadRange(String),
    /// A log-spaced range from zero or below.
    #[error("bad time range `{0}`: a log range must start above 0")]
    LogFromZero(String),
    /// No times at all.
    #[error("no times: give --t T1,T2,... or --t-log START:END:N or --t-lin START:END:N")]
    NoTimes,
    /// A negative or non-finite time.
    #[error("times must be finite and not negative (got {0})")]
    BadTime(f64),
    /// An inclined law on a level bed.
    #[error("law {0} needs --slope-deg above 0")]
    NeedsSlope(String),
    /// A law's input that is missing.
    #[error("law {law} needs --{what}")]
    Missing {
        /// The option.
        what: &'static str,
        /// The law.
        law: String,
    },
    /// A law's input that is not a positive number.
    #[error("--{what} must be a positive number (got {got}) for law {law}")]
    NotPositive {
        /// The option.
        what: &'static str,
        /// Its value.
        got: f64,
        /// The law.
        law: String,
    },
}

fn parse_range(s: &str, log: bool) -> Result<Vec<f64>, FrontError> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = || FrontError::BadRange(s.to_string());
    if parts.len() != 3 {
        return Err(bad());
    }
    let a: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let b: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    if n == 0 || !a.is_finite() || !b.is_finite() || b < a {
        return Err(bad());
    }
    if log && a <= 0.0 {
        return Err(FrontError::LogFromZero(s.to_string()));
    }
    Ok((0..n)
        .map(|k| {
            let f = if n == 1 {
                0.0
            } else {
                k as f64 / (n - 1) as f64
            };
            if log {
                (a.ln() + f * (b.ln() - a.ln())).exp()
            } else {
                a + f * (b - a)
            }
        })
        .collect())
}

fn need(v: Option<f64>, what: &'static str, law: Law) -> Result<f64, FrontError> {
    match v {
        Some(x) if x.is_finite() && x > 0.0 => Ok(x),
        Some(got) => Err(FrontError::NotPositive {
            what,
            got,
            law: law.cli_name(),
        }),
        None => Err(FrontError::Missing {
            what,
            law: law.cli_name(),
        }),
    }
}

/// The CSV text (`t,<law>...`), or a usage error saying what is missing.
pub fn front_csv(a: &FrontArgs) -> Result<String, CliError> {
    Ok(front_csv_text(a)?)
}

fn front_csv_text(a: &FrontArgs) -> Result<String, FrontError> {
    let mut times = a.t.clone();
    if let Some(r) = &a.t_log {
        times.extend(parse_range(r, true)?);
    }
    if let Some(r) = &a.t_lin {
        times.extend(parse_range(r, false)?);
    }
    if times.is_empty() {
        return Err(FrontError::NoTimes);
    }
    if let Some(t) = times.iter().find(|t| !t.is_finite() || **t < 0.0) {
        return Err(FrontError::BadTime(*t));
    }
    let alpha = a.slope_deg.to_radians();
    let nu = a.nu.or(match (a.mu, a.rho) {
        (Some(mu), Some(rho)) if rho > 0.0 => Some(mu / rho),
        _ => None,
    });
    let q = a.q.or(match (a.h, a.l) {
        (Some(h), Some(l)) => Some(l * (h - 0.5 * l * alpha.tan())),
        _ => None,
    });
    let g = a.g;
    // Check every law's inputs before printing anything.
    let mut cols: Vec<Box<dyn Fn(f64) -> f64>> = Vec::new();
    for &law in &a.law {
        if matches!(law, Law::HuppertInclined | Law::DebianeInclined) && alpha <= 0.0 {
            return Err(FrontError::NeedsSlope(law.cli_name()));
        }
        cols.push(match law {
            Law::Huppert => {
                let (q, nu) = (need(q, "q", law)?, need(nu, "nu", law)?);
                Box::new(move |t| analytic::huppert_horizontal(q, nu, t, g))
            }
            Law::HuppertInclined => {
                let (q, nu) = (need(q, "q", law)?, need(nu, "nu", law)?);
                Box::new(move |t| analytic::huppert_inclined(q, nu, t, alpha, g))
            }
            Law::Debiane => {
                let (h, l) = (need(a.h, "H", law)?, need(a.l, "L", law)?);
                let (mu, rho) = (need(a.mu, "mu", law)?, need(a.rho, "rho", law)?);
                Box::new(move |t| analytic::debiane_horizontal(t, h, l, mu, rho, g))
            }
            Law::DebianeInclined => {
                let (h, l) = (need(a.h, "H", law)?, need(a.l, "L", law)?);
                let (mu, rho) = (need(a.mu, "mu", law)?, need(a.rho, "rho", law)?);
                Box::new(move |t| {
                    if t > 0.0 {
                        analytic::debiane_inclined(t, h, l, mu, rho, alpha, g)
                    } else {
                        f64::NAN
                    }
                })
            }
        });
    }
    let mut out = String::from("t");
    for law in &a.law {
        out.push(',');
        out.push_str(law.name());
    }
    out.push('\n');
    for &t in &times {
        let _ = write!(out, "{t:.9e}");
        for f in &cols {
            let v = f(t);
            if v.is_finite() {
                let _ = write!(out, ",{v:.9e}");
            } else {
                out.push_str(",nan");
            }
        }
        out.push('\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(law: Vec<Law>) -> FrontArgs {
        FrontArgs {
            law,
            q: None,
            nu: None,
            slope_deg: 0.0,
            h: Some(0.2),
            l: Some(0.5),
            mu: Some(350.0),
            rho: Some(1420.0),
            g: 9.81,
            t: vec![1.0, 20.0],
            t_log: None,
            t_lin: None,
        }
    }

    #[test]
    fn prints_the_crate_values_and_derives_q_and_nu() {
        let csv = front_csv(&args(vec![Law::Huppert, Law::Debiane])).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "t,huppert,debiane");
        let row: Vec<f64> = lines[2].split(',').map(|v| v.parse().unwrap()).collect();
        let want = analytic::huppert_horizontal(0.1, 350.0 / 1420.0, 20.0, 9.81);
        assert!((row[1] / want - 1.0).abs() < 1e-8);
        assert!(
            (row[2] / analytic::debiane_horizontal(20.0, 0.2, 0.5, 350.0, 1420.0, 9.81) - 1.0)
                .abs()
                < 1e-8
        );
    }

    #[test]
    fn ranges_and_missing_inputs() {
        assert_eq!(parse_range("1:100:3", true).unwrap().len(), 3);
        assert!((parse_range("1:100:3", true).unwrap()[1] - 10.0).abs() < 1e-9);
        assert!(parse_range("0:1", false).is_err());
        let mut a = args(vec![Law::HuppertInclined]);
        assert!(front_csv(&a).unwrap_err().to_string().contains("slope"));
        a.slope_deg = 6.0;
        a.mu = None;
        assert!(front_csv(&a).unwrap_err().to_string().contains("--nu"));
        a.nu = Some(0.25);
        assert!(front_csv(&a).is_ok());
    }
}

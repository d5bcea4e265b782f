//! What a solute run is told: molecular diffusivity, which face is the inlet, how the inlet
//! imposes its concentration, the injection in time, the outlet sampling and the tracers.

use crate::error::SphError;
use crate::problem::{require, ConfigProblem, PeriodicUse, Requirement};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Default diffusive time-step factor C_d of dt ≤ C_d w²/D_m (w the kernel width).
///
/// The explicit update c_i ← c_i + dt D_m Σ_j K_ij (c_j − c_i) is a convex combination of old
/// values (so no new minimum or maximum: no negative concentration, no overshoot) while
/// dt D_m Σ_j K_ij ≤ 1. On the reference lattice w² Σ_j K_ij is 4.51 (Wendland C2 at
/// h = 1.3 Δx, 2-D), 5.61 (same, 3-D), 2.76 and 3.37 (quintic at h = Δx, 2-D and 3-D), so the
/// bound is dt ≤ 0.178 w²/D_m at the tightest; 0.1 leaves a factor 1.8 for particle disorder.
/// Where disorder eats that margin the diffusion stage sub-cycles
/// ([`crate::solute::Solute::substeps`]), so the bound holds on every step regardless.
pub const DIFFUSIVE_CFL: f64 = 0.1;

/// When the inlet face carries solute, in time (t measured from the start of the solute run).
/// Written `step` or `pulse:SECONDS` in scene files and on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum Injection {
    /// C_in = C0 for t ≥ 0 (a continuous injection; the breakthrough rises to 1).
    Step,
    /// C_in = C0 for 0 ≤ t < duration (s), then 0. Any duration > 0, also shorter than a step
    /// or than a particle's passage: see [`InletBoundary::Flux`] for how a particle takes its
    /// share.
    Pulse {
        /// Length of the pulse (s).
        duration: f64,
    },
}

impl Injection {
    /// Mean of C_in/C0 over [t0, t1] (s since the start of injection; C_in = 0 before it),
    /// t1 > t0: the overlap of [t0, t1] with the injection window divided by t1 − t0.
    pub fn mean_over(&self, t0: f64, t1: f64) -> f64 {
        let (a, b) = match *self {
            Injection::Step => (0.0, f64::INFINITY),
            Injection::Pulse { duration } => (0.0, duration),
        };
        if t1 <= t0 {
            return if (a..b).contains(&t0) { 1.0 } else { 0.0 };
        }
        let overlap = (t1.min(b) - t0.max(a)).max(0.0);
        overlap / (t1 - t0)
    }
}

/// Why an injection text could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("injection `{text}`: {problem} (expected `step` or `pulse:SECONDS`)")]
pub struct InjectionParseError {
    /// The text as given.
    pub text: String,
    /// What is wrong with it.
    pub problem: String,
}

impl FromStr for Injection {
    type Err = InjectionParseError;

    /// `step`, or `pulse:SECONDS` with a finite duration > 0 s.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |problem: &str| InjectionParseError { text: s.to_string(), problem: problem.to_string() };
        let t = s.trim();
        if t == "step" {
            return Ok(Injection::Step);
        }
        let Some(d) = t.strip_prefix("pulse:") else { return Err(bad("unknown kind")) };
        let duration: f64 = d.trim().parse().map_err(|_| bad("the pulse duration is not a number"))?;
        if !(duration.is_finite() && duration > 0.0) {
            return Err(bad("the pulse duration must be a finite time > 0 s"));
        }
        Ok(Injection::Pulse { duration })
    }
}

impl TryFrom<String> for Injection {
    type Error = InjectionParseError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<Injection> for String {
    fn from(i: Injection) -> String {
        i.to_string()
    }
}

impl fmt::Display for Injection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Injection::Step => f.write_str("step"),
            Injection::Pulse { duration } => write!(f, "pulse:{duration}"),
        }
    }
}

/// How the inlet imposes C_in. In both, the periodic face of the flow axis is the inlet and
/// the outlet at once: a particle leaving through the outlet re-enters through the inlet and
/// takes the inlet concentration there, and no diffusive flux crosses the face (pairs
/// straddling it do not exchange solute), so nothing diffuses back out of the inlet or from the
/// outlet into the inlet.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InletBoundary {
    /// Flux (third-type, Danckwerts) inlet: the solute entering is exactly the advective flux
    /// of the entering particles, v C − D ∂C/∂x = v C_in at the face. Closed at both ends, so
    /// the mean arrival time of a flux-weighted tracer is V_pore/Q for any D_m. The default.
    ///
    /// A particle is the fluid volume that passes the face in Δx/u_x (its spacing over its
    /// speed), so one crossing at time t_c takes the mean of C_in over [t_c − Δx/(2u_x),
    /// t_c + Δx/(2u_x)] (C_in = 0 before the start; particles already straddling the face at
    /// the start take the share of their volume still upstream). On a stream tube of particles
    /// these windows tile the time axis, so the solute entering is C0·Q·duration for any pulse,
    /// however short against the step or the passage time.
    #[default]
    Flux,
    /// Concentration (first-type) inlet: in addition, every particle within one kernel support
    /// downstream of the face is held at C_in, so the free fluid beyond that reservoir strip
    /// sees C = C_in on its upstream side (the Ogata–Banks boundary condition, at the strip's
    /// downstream edge).
    Reservoir,
}

/// A solute carried by the fluid particles.
#[derive(Clone, Debug, PartialEq)]
pub struct SoluteConfig {
    /// Molecular diffusivity D_m (m²/s), ≥ 0 (0: pure advection, no diffusion stage).
    pub diffusivity: f64,
    /// The flow axis whose periodic face is the inlet/outlet (default 0, x).
    pub axis: usize,
    /// The inlet injection; `None`: no inlet, the face is an ordinary periodic face (a released
    /// plume, e.g. the Taylor–Aris and Gaussian cases).
    pub injection: Option<Injection>,
    /// How the inlet imposes C_in (ignored without an injection).
    pub inlet: InletBoundary,
    /// Outlet sampling interval (s): the breakthrough series holds one value per interval (each
    /// interval ends on a step, so it is this long or slightly longer).
    pub sample_interval: f64,
    /// Tracer particles whose paths from the inlet face to the outlet face are recorded (0:
    /// none). Chosen at the start, flux-weighted, among the particles just upstream of the face.
    pub paths: usize,
    /// Diffusive time-step factor C_d (default [`DIFFUSIVE_CFL`]).
    pub cfl: f64,
}

impl SoluteConfig {
    /// A solute of diffusivity `diffusivity` (m²/s) with no inlet, sampled every
    /// `sample_interval` seconds, no tracers, the default C_d.
    pub fn new(diffusivity: f64, sample_interval: f64) -> Self {
        SoluteConfig {
            diffusivity,
            axis: 0,
            injection: None,
            inlet: InletBoundary::Flux,
            sample_interval,
            paths: 0,
            cfl: DIFFUSIVE_CFL,
        }
    }

    /// Checks the fields for a `dim`-dimensional run with the given periodic axes.
    pub fn validate(&self, dim: usize, periodic: &[bool]) -> Result<(), SphError> {
        require("solute.diffusivity", self.diffusivity, Requirement::NonNegative)?;
        if self.axis >= dim {
            return Err(SphError::config("solute.axis", ConfigProblem::AxisBeyondDimension { axis: self.axis, dim }));
        }
        let periodic_axis = periodic.get(self.axis).copied().unwrap_or(false);
        if self.injection.is_some() && !periodic_axis {
            let problem = ConfigProblem::NotPeriodic { axis: self.axis, use_: PeriodicUse::Inlet };
            return Err(SphError::config("solute.axis", problem));
        }
        if let Some(Injection::Pulse { duration }) = self.injection {
            require("solute.injection.duration", duration, Requirement::Positive)?;
        }
        require("solute.sample_interval", self.sample_interval, Requirement::Positive)?;
        require("solute.cfl", self.cfl, Requirement::Positive)?;
        if self.paths > 0 && !periodic_axis {
            let problem = ConfigProblem::NotPeriodic { axis: self.axis, use_: PeriodicUse::TracerPaths };
            return Err(SphError::config("solute.paths", problem));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn injection_text_round_trips_and_rejects_by_name() {
        assert_eq!("step".parse::<Injection>().unwrap(), Injection::Step);
        let p: Injection = "pulse:0.25".parse().unwrap();
        assert_eq!(p, Injection::Pulse { duration: 0.25 });
        assert_eq!(p.to_string().parse::<Injection>().unwrap(), p);
        for bad in ["pulse", "pulse:-1", "pulse:nan", "pulse:x", "steps", "pulse:0"] {
            let e = bad.parse::<Injection>().unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains("pulse:SECONDS"), "{e}");
        }
    }

    #[test]
    fn step_mean_is_the_overlap_with_the_pulse() {
        let p = Injection::Pulse { duration: 1e-3 };
        // A step of 0.01 s over a 1 ms pulse carries a tenth of C0 on average.
        assert!((p.mean_over(0.0, 0.01) - 0.1).abs() < 1e-15);
        assert_eq!(p.mean_over(0.02, 0.03), 0.0);
        assert!((p.mean_over(0.5e-3, 1.5e-3) - 0.5).abs() < 1e-12);
        assert_eq!(Injection::Step.mean_over(3.0, 4.0), 1.0);
    }

    #[test]
    fn bad_fields_are_named() {
        let ok = SoluteConfig::new(1e-9, 0.1);
        ok.validate(2, &[true, false]).unwrap();
        let e = SoluteConfig { diffusivity: f64::NAN, ..ok.clone() }.validate(2, &[true, false]).unwrap_err();
        assert!(matches!(e, SphError::Config(crate::problem::ConfigError { field: "solute.diffusivity", .. })));
        let inlet = SoluteConfig { injection: Some(Injection::Step), ..ok.clone() };
        let e = inlet.validate(2, &[false, true]).unwrap_err();
        assert!(matches!(e, SphError::Config(crate::problem::ConfigError { field: "solute.axis", .. })), "{e}");
        let e = SoluteConfig { sample_interval: 0.0, ..ok }.validate(2, &[true, true]).unwrap_err();
        assert!(matches!(e, SphError::Config(crate::problem::ConfigError { field: "solute.sample_interval", .. })));
    }
}

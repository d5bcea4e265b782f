//! Simulation parameters: fluid, discretisation, models, time stepping and monitoring, and the
//! stopping rule [`StopRule`] that [`crate::Simulation::run`] takes.
//!
//! Every field is SI. Vectors (`body_force`, domain corners) are `Vec<f64>` so a config
//! deserialises from TOML/JSON without knowing the dimension; [`crate::Simulation::new`] checks
//! their length against D.

use serde::{Deserialize, Serialize};

use crate::domain::Domain;
use crate::error::SphError;
use crate::kernel::KernelKind;
use crate::problem::{finite_vector, require, ConfigError, ConfigProblem, Requirement};
use crate::steady::StatisticalRule;

/// Viscous force model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViscosityModel {
    /// Morris, Fox & Zhu 1997 eq. 8: Σ m_j (μ_i+μ_j) r_ij·∇W_ij /(ρ_iρ_j(r²+η²)) v_ij.
    /// First-derivative based; accurate on disordered particles. The default.
    #[default]
    Morris,
    /// The seed's eq. 9: Σ m_j μ/(ρ_iρ_j) (v_j − v_i) ∇²W_ij. Uses the kernel's second
    /// derivative, which is noisy (cubic spline: discontinuous W''; cosine: singular at r = 0);
    /// kept for comparison (see the `viscosity_models` test).
    LaplacianW,
}

/// How the artificial sound speed c (m/s) is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SoundSpeed {
    /// Morris 1997 §2.4: c² = max(U²/δ, νU/(Lδ), |f|L/δ) with δ the target density variation
    /// ([`SimConfig::target_density_variation`], 1 % by default). U and L come from
    /// `reference_velocity` / `reference_length` when given; otherwise L is the smallest extent
    /// of the domain box (or of the fluid's bounding box) and U is the largest of the initial
    /// fluid speed, the wall speed and the plane-Poiseuille peak |f|L²/(8ν) — an upper bound for
    /// a pore of size L. The result is raised to (C_a/C_v)·ν/w when that is larger: the time
    /// step stays viscous-limited, and pressure relaxes faster (see [`crate::sound_speed`]).
    Auto {
        /// Characteristic length L (m), e.g. channel width or pore diameter.
        reference_length: Option<f64>,
        /// Characteristic velocity U (m/s).
        reference_velocity: Option<f64>,
    },
    /// Morris's bound alone, without the raise to the viscous-free value (same fields as
    /// `Auto`): for comparison with codes that use it; slower to settle at low Re.
    Morris {
        /// Characteristic length L (m).
        reference_length: Option<f64>,
        /// Characteristic velocity U (m/s).
        reference_velocity: Option<f64>,
    },
    /// A fixed sound speed (m/s). Too small a value shows up as density deviation warnings.
    Fixed(f64),
}

impl Default for SoundSpeed {
    fn default() -> Self {
        SoundSpeed::Auto { reference_length: None, reference_velocity: None }
    }
}

/// Steady-state criterion: the run is steady when the mean fluid velocity ū changes by less
/// than `tolerance`·|ū| over a window of `window` seconds (and, with `extrapolate`, the change
/// still to come is below it too), or, with `statistical`, when the drift of its mean is within
/// that rule's tolerance of its own scatter ([`crate::steady`]; checked at the end of every
/// window).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SteadyRule {
    /// Relative change of |ū| allowed over one window (default 1e-4).
    pub tolerance: f64,
    /// Window length (s). `None`: 0.05·L²/ν with L the sound-speed reference length, i.e. a
    /// twentieth of the viscous diffusion time across a pore.
    pub window: Option<f64>,
    /// Test the change still to come instead: the last window's change Δ_n plus its geometric
    /// continuation Δ_n r/(1 − r) (r = Δ_n/Δ_{n−1}; infinite when r ≥ 1) must be within the
    /// tolerance, on two windows in a row. An exponential approach with a slow mode changes
    /// little per window while far from its limit, and a run started close to steady state
    /// changes little at first; this test stops neither early, and with it the window can be
    /// short. Default false (the one-window test).
    #[serde(default)]
    pub extrapolate: bool,
    /// The drift test against the flow's own scatter, for flows whose ū keeps a noise (Re ≈ 1);
    /// default `None` (the relative change alone).
    #[serde(default)]
    pub statistical: Option<StatisticalRule>,
}

impl Default for SteadyRule {
    fn default() -> Self {
        SteadyRule { tolerance: 1e-4, window: None, extrapolate: false, statistical: None }
    }
}

/// When [`crate::Simulation::run`] stops: the first rule that fires.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StopRule {
    /// Stop when the simulated time reaches this (s).
    pub end_time: Option<f64>,
    /// Stop after this many steps.
    pub max_steps: Option<u64>,
    /// Stop at steady state.
    pub steady: Option<SteadyRule>,
}

impl StopRule {
    /// Checks that the rule can fire: at least one criterion, a finite positive end time and
    /// window, a finite positive steady tolerance (a NaN would never compare true, so the
    /// run would never end) and a statistical rule within its invariants.
    pub fn validate(&self) -> Result<(), SphError> {
        if self.end_time.is_none() && self.max_steps.is_none() && self.steady.is_none() {
            return Err(SphError::config("stop", ConfigProblem::NoStopRule));
        }
        if let Some(t) = self.end_time {
            positive("stop.end_time", t)?;
        }
        if let Some(s) = &self.steady {
            positive("stop.steady.tolerance", s.tolerance)?;
            if let Some(w) = s.window {
                positive("stop.steady.window", w)?;
            }
            if let Some(r) = &s.statistical {
                r.validate()?;
            }
        }
        Ok(())
    }
}

impl Default for StopRule {
    fn default() -> Self {
        StopRule { end_time: None, max_steps: Some(100_000), steady: Some(SteadyRule::default()) }
    }
}

/// Time-step safety factors (Morris 1997 eqs. 16–17; Monaghan 1992).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cfl {
    /// Acoustic: dt ≤ acoustic·w/(c + |v|max). Default 0.25.
    pub acoustic: f64,
    /// Viscous: dt ≤ viscous·w²/ν. Default 0.125.
    pub viscous: f64,
    /// Force: dt ≤ force·√(w/|a|max). Default 0.25.
    pub force: f64,
}

impl Default for Cfl {
    fn default() -> Self {
        Cfl { acoustic: 0.25, viscous: 0.125, force: 0.25 }
    }
}

/// The kernel of the solver and of every scene unless one is chosen: Morris 1997's quintic
/// spline, with [`DEFAULT_H_OVER_DX`]. It is within 1 % of plane Poiseuille, Couette and
/// Hagen–Poiseuille flow at 20 particles across (sph/tests/poiseuille.rs, couette.rs,
/// tube.rs), where Wendland C2 at h = 1.3 Δx is about 4 % off: its Morris operator is 2.6 %
/// weak on the lattice and the Adami wall extrapolation adds 1.8 %. Wendland C2 is faster
/// (support 2.6 Δx instead of 3 Δx) and is what the throughput benchmark runs.
pub const DEFAULT_KERNEL: KernelKind = KernelKind::QuinticSpline;

/// h/Δx of [`DEFAULT_KERNEL`]: 1, support 3 Δx.
pub const DEFAULT_H_OVER_DX: f64 = 1.0;

/// All parameters of a weakly compressible SPH run. `Default` gives water at 20 °C with the
/// [`DEFAULT_KERNEL`] at [`DEFAULT_H_OVER_DX`]; `dx` must always be set by the caller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimConfig {
    /// Reference fluid density ρ0 (kg/m³). Default 998.2 (water, 20 °C).
    pub density: f64,
    /// Dynamic viscosity μ (Pa·s). Default 1.002e-3 (water, 20 °C).
    pub viscosity: f64,
    /// Body force per unit mass f (m/s², length D), e.g. a pressure gradient G/ρ0 driving Darcy
    /// flow. `None`: no body force (no permeability is reported).
    pub body_force: Option<Vec<f64>>,
    /// Initial particle spacing Δx (m); particle mass is ρ0/σ0 ≈ ρ0·Δx^D with σ0 the number
    /// density of a perfect lattice (see `Kernel::lattice_number_density`).
    pub dx: f64,
    /// Kernel length over spacing, h/Δx (default [`DEFAULT_H_OVER_DX`]; see [`crate::kernel`]
    /// for what h means).
    pub h_over_dx: f64,
    /// Smoothing kernel (default [`DEFAULT_KERNEL`]).
    pub kernel: KernelKind,
    /// Viscous force model (default Morris 1997).
    pub viscosity_model: ViscosityModel,
    /// Adami, Hu & Adams 2013 transport-velocity correction: particles are advected with
    /// ṽ = v + dt/2·a_b, a_b = −(p_b/m_i) Σ (V_i² + V_j²) ∇W_ij, which keeps them evenly spaced.
    /// The A = ρ v(ṽ − v) stress term of the paper is left out: it is O(Re) and vanishes in the
    /// creeping-flow regime this solver targets. Default off.
    pub transport_velocity: bool,
    /// Background pressure p_b (Pa) of the transport-velocity term; `None`: ρ0·c².
    pub background_pressure: Option<f64>,
    /// Periodic box; `None`: no periodic axes and no superficial velocity/permeability.
    pub domain: Option<Domain>,
    /// Sound speed choice (default automatic, Morris 1997).
    pub sound_speed: SoundSpeed,
    /// Target density variation δ for the automatic sound speed (default 0.01).
    pub target_density_variation: f64,
    /// Time-step safety factors.
    pub cfl: Cfl,
    /// Warn (in [`crate::StepStats`]) when max |ρ−ρ0|/ρ0 exceeds this (default 0.01).
    pub density_warning: f64,
    /// Stop with [`SphError::BlowUp`] when max |ρ−ρ0|/ρ0 exceeds this (default 0.2): the weakly
    /// compressible model is no longer meaningful there.
    pub density_error: f64,
    /// Re-sort particles in Morton (Z-) order at the first neighbour-list rebuild after this
    /// many steps (default 20; ≥ 1).
    pub resort_interval: u64,
    /// Verlet skin as a fraction of the support radius (default 0.1): neighbour lists are
    /// built at support·(1 + skin) and rebuilt only once some particle has moved skin·support/2.
    /// Creeping flow moves particles ~1e-3 Δx per step, so lists live for hundreds of steps; the
    /// price is (1 + skin)^D more candidate pairs in each sum. 0 rebuilds every step.
    pub neighbour_skin: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            density: 998.2,
            viscosity: 1.002e-3,
            body_force: None,
            dx: f64::NAN,
            h_over_dx: DEFAULT_H_OVER_DX,
            kernel: DEFAULT_KERNEL,
            viscosity_model: ViscosityModel::Morris,
            transport_velocity: false,
            background_pressure: None,
            domain: None,
            sound_speed: SoundSpeed::default(),
            target_density_variation: 0.01,
            cfl: Cfl::default(),
            density_warning: 0.01,
            density_error: 0.2,
            resort_interval: 20,
            neighbour_skin: 0.1,
        }
    }
}

fn positive(field: &'static str, v: f64) -> Result<(), ConfigError> {
    require(field, v, Requirement::Positive)
}

impl SimConfig {
    /// Kinematic viscosity ν = μ/ρ0 (m²/s).
    pub fn kinematic_viscosity(&self) -> f64 {
        self.viscosity / self.density
    }

    /// Checks every field for a `dim`-dimensional run; names the first bad field.
    pub fn validate(&self, dim: usize) -> Result<(), SphError> {
        positive("density", self.density)?;
        positive("viscosity", self.viscosity)?;
        positive("dx", self.dx)?;
        positive("h_over_dx", self.h_over_dx)?;
        self.kernel.check_h_over_dx(self.h_over_dx).map_err(|p| ConfigError::new("h_over_dx", p))?;
        positive("target_density_variation", self.target_density_variation)?;
        positive("cfl.acoustic", self.cfl.acoustic)?;
        positive("cfl.viscous", self.cfl.viscous)?;
        positive("cfl.force", self.cfl.force)?;
        positive("density_warning", self.density_warning)?;
        positive("density_error", self.density_error)?;
        require("neighbour_skin", self.neighbour_skin, Requirement::NonNegative)?;
        require("resort_interval", self.resort_interval as f64, Requirement::AtLeastOne)?;
        if let Some(f) = &self.body_force {
            finite_vector("body_force", f, dim)?;
        }
        if let Some(p) = self.background_pressure {
            positive("background_pressure", p)?;
        }
        match self.sound_speed {
            SoundSpeed::Fixed(c) => positive("sound_speed", c)?,
            SoundSpeed::Auto { reference_length, reference_velocity }
            | SoundSpeed::Morris { reference_length, reference_velocity } => {
                if let Some(l) = reference_length {
                    positive("sound_speed.reference_length", l)?;
                }
                if let Some(u) = reference_velocity {
                    positive("sound_speed.reference_velocity", u)?;
                }
            }
        }
        if let Some(d) = &self.domain {
            d.validate(dim)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_needs_dx_and_names_the_field() {
        let err = SimConfig::default().validate(3).unwrap_err();
        assert!(matches!(err, SphError::Config(crate::problem::ConfigError { field: "dx", .. })), "{err}");
        let ok = SimConfig { dx: 1e-5, ..Default::default() };
        ok.validate(3).unwrap();
    }

    #[test]
    fn nan_and_wrong_lengths_are_rejected_by_name() {
        let base = SimConfig { dx: 1e-5, ..Default::default() };
        let c = SimConfig { viscosity: f64::NAN, ..base.clone() };
        assert!(matches!(c.validate(2), Err(SphError::Config(crate::problem::ConfigError { field: "viscosity", .. }))));
        let c = SimConfig { density: -1.0, ..base.clone() };
        assert!(matches!(c.validate(2), Err(SphError::Config(crate::problem::ConfigError { field: "density", .. }))));
        let c = SimConfig { body_force: Some(vec![1.0, 0.0, 0.0]), ..base.clone() };
        assert!(matches!(
            c.validate(2),
            Err(SphError::Config(crate::problem::ConfigError { field: "body_force", .. }))
        ));
        let c = SimConfig { body_force: Some(vec![f64::NAN, 0.0]), ..base };
        assert!(matches!(
            c.validate(2),
            Err(SphError::Config(crate::problem::ConfigError { field: "body_force", .. }))
        ));
    }

    #[test]
    fn round_trips_through_json_with_defaults() {
        let c: SimConfig = serde_json::from_str(r#"{"dx": 2e-6, "kernel": "wendland_c2"}"#).unwrap();
        assert_eq!(c.kernel, KernelKind::WendlandC2);
        assert_eq!(c.h_over_dx, DEFAULT_H_OVER_DX);
        let back: SimConfig = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
        assert_eq!(back, c);
    }
}

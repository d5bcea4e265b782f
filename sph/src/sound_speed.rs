//! Automatic choice of the artificial sound speed (Morris, Fox & Zhu 1997 §2.4).
//!
//! Weak compressibility keeps |Δρ|/ρ0 ≈ (pressure scale)/(ρ0 c²) below δ when
//! c² ≥ max(U²/δ, νU/(Lδ), |f|L/δ): the three terms bound the dynamic, viscous and body-force
//! pressure scales. At low Reynolds number the viscous and force terms dominate by far, which
//! is why the common c = 10·U_max (the first term alone, δ = 0.01) fails there: with
//! U = |f|L²/(8ν), |f|L/δ exceeds U²/δ by 64ν²/(|f|L³) = 8/Re.
//!
//! At low Re a second floor applies: in the viscous (overdamped) regime density perturbations
//! relax at the rate c²/ν, so Morris's minimum c can leave the flow creeping towards steady
//! state for thousands of viscous time steps. Any c up to c_free = (C_a/C_v)·ν/w costs nothing —
//! the viscous limit C_v·w²/ν still sets dt — so the automatic choice is
//! max(c_Morris, c_free). (PySPH's reference runs call the same value "c0 = 2ν/h: dt
//! unchanged".)
//!
//! A caller that knows the pressure drop the fluid must carry across its domain can raise c
//! further with [`pressure_drop_sound_speed`] ([`Choice::at_least`]): the same bound as Morris's
//! force term, Δp/(ρ0 c²) ≤ δ, with Δp over the domain's length instead of a pore's.

use crate::config::{SimConfig, SoundSpeed};
use crate::error::SphError;
use crate::problem::ConfigProblem;
use serde::Serialize;

/// Which bound set the sound speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Limit {
    /// Morris's three bounds ([`morris_sound_speed`]).
    Morris,
    /// The largest c that leaves the step viscous-limited ([`free_sound_speed`]).
    ViscousFree,
    /// The caller's pressure-drop floor ([`pressure_drop_sound_speed`]).
    PressureDrop,
    /// A fixed value from the configuration.
    Fixed,
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Limit::Morris => "Morris's bounds",
            Limit::ViscousFree => "viscous-free",
            Limit::PressureDrop => "pressure-drop floor",
            Limit::Fixed => "fixed",
        })
    }
}

/// A sound speed and the bound that set it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Choice {
    /// c (m/s).
    pub m_per_s: f64,
    /// The bound that set it.
    pub limit: Limit,
}

impl Choice {
    /// This choice raised to `floor` (m/s) where the floor is larger, then set by `limit`.
    pub fn at_least(self, floor: f64, limit: Limit) -> Choice {
        if floor > self.m_per_s {
            Choice { m_per_s: floor, limit }
        } else {
            self
        }
    }
}

/// The scales the automatic sound speed is derived from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowScales {
    /// Reference length L (m).
    pub length: f64,
    /// Reference velocity U (m/s).
    pub velocity: f64,
    /// |f| (m/s²).
    pub force: f64,
    /// Kinematic viscosity ν (m²/s).
    pub nu: f64,
}

/// c (m/s) from Morris's three bounds for a target density variation δ.
pub fn morris_sound_speed(s: &FlowScales, delta: f64) -> f64 {
    let u = s.velocity;
    let c2 = (u * u / delta).max(s.nu * u / (s.length * delta)).max(s.force * s.length / delta);
    c2.sqrt()
}

/// The largest sound speed (m/s) that leaves the time step viscous-limited:
/// (C_a/C_v)·ν/w for kernel width w (m).
pub fn free_sound_speed(cfg: &SimConfig, width: f64) -> f64 {
    cfg.cfl.acoustic / cfg.cfl.viscous * cfg.kinematic_viscosity() / width
}

/// The sound speed (m/s) at which a pressure drop `drop` (Pa) compresses fluid of density
/// `density` (kg/m³) by the fraction `delta`: c² = Δp/(ρ0 δ).
pub fn pressure_drop_sound_speed(drop: f64, density: f64, delta: f64) -> f64 {
    (drop / (density * delta)).sqrt()
}

/// The sound speed for `cfg`, with `extent` the smallest extent of the domain (or fluid) box
/// (m), `max_speed` the largest initial fluid or wall speed (m/s) and `width` the kernel width
/// (m). Returns c with the bound that set it, and L. [`crate::Simulation`] takes its sound speed from here, so a caller that
/// needs c before the set-up (a scene seeding a pressure into the particles) gets the same value.
pub fn choose(cfg: &SimConfig, extent: f64, max_speed: f64, width: f64) -> Result<(Choice, f64), SphError> {
    let nu = cfg.kinematic_viscosity();
    let force = cfg.body_force.as_ref().map_or(0.0, |f| f.iter().fold(0.0, |n: f64, &x| n.hypot(x)));
    let (length, velocity, raise) = match cfg.sound_speed {
        SoundSpeed::Auto { reference_length, reference_velocity } => (reference_length, reference_velocity, true),
        SoundSpeed::Morris { reference_length, reference_velocity } => (reference_length, reference_velocity, false),
        SoundSpeed::Fixed(c) => return Ok((Choice { m_per_s: c, limit: Limit::Fixed }, extent)),
    };
    let length = length.unwrap_or(extent);
    let velocity = velocity.unwrap_or_else(|| (force * length * length / (8.0 * nu)).max(max_speed));
    if !(length.is_finite() && length > 0.0) {
        return Err(SphError::config("sound_speed.reference_length", ConfigProblem::NoReferenceLength));
    }
    let c = morris_sound_speed(&FlowScales { length, velocity, force, nu }, cfg.target_density_variation);
    if !c.is_finite() {
        return Err(SphError::config(
            "sound_speed",
            ConfigProblem::FlowScalesOverflow { force, nu, length_m: length, velocity },
        ));
    }
    if c <= 0.0 {
        return Err(SphError::config("sound_speed", ConfigProblem::NoFlowScale));
    }
    let morris = Choice { m_per_s: c, limit: Limit::Morris };
    let free = if raise { free_sound_speed(cfg, width) } else { 0.0 };
    Ok((morris.at_least(free, Limit::ViscousFree), length))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_term_dominates_at_low_reynolds() {
        // Morris 1997 Poiseuille: L = 1e-3 m, ν = 1e-6 m²/s, f = 1e-4 m/s² → U = 1.25e-5 m/s,
        // Re = 0.0125; c² = fL/δ = 1e-5 ⇒ c = 3.16e-3 m/s, vs 10·U = 1.25e-4 m/s (25× too slow).
        let s = FlowScales { length: 1e-3, velocity: 1.25e-5, force: 1e-4, nu: 1e-6 };
        let c = morris_sound_speed(&s, 0.01);
        assert!((c - 1e-5f64.sqrt()).abs() < 1e-12);
        assert!(c > 25.0 * 10.0 * 1.25e-5 * 0.99);
    }

    #[test]
    fn auto_raises_to_the_viscous_free_value_and_morris_does_not() {
        // Morris Poiseuille, w = 5e-5 m: c_Morris = √(fL/δ) = 3.16e-3 m/s, c_free = 2ν/w = 0.04 m/s.
        let base = SimConfig {
            dx: 5e-5,
            density: 1000.0,
            viscosity: 1e-3,
            body_force: Some(vec![1e-4, 0.0]),
            ..Default::default()
        };
        let auto = SimConfig {
            sound_speed: SoundSpeed::Auto { reference_length: Some(1e-3), reference_velocity: None },
            ..base.clone()
        };
        let morris = SimConfig {
            sound_speed: SoundSpeed::Morris { reference_length: Some(1e-3), reference_velocity: None },
            ..base
        };
        let (ca, _) = choose(&auto, 1.0, 0.0, 5e-5).unwrap();
        let (cm, _) = choose(&morris, 1.0, 0.0, 5e-5).unwrap();
        assert!((ca.m_per_s - 0.04).abs() < 1e-12 && ca.limit == Limit::ViscousFree, "{ca:?}");
        assert!((cm.m_per_s - 1e-5f64.sqrt()).abs() < 1e-12 && cm.limit == Limit::Morris, "{cm:?}");
    }

    #[test]
    fn no_scale_is_an_error() {
        let cfg = SimConfig { dx: 1e-3, ..Default::default() };
        assert!(matches!(
            choose(&cfg, 1.0, 0.0, 1e-3),
            Err(SphError::Config(crate::problem::ConfigError { field: "sound_speed", .. }))
        ));
    }
}

//! `oscillating-plate`: a cantilever plate started in its first bending mode (Gray, Monaghan &
//! Swift 2001 §5.1; SPHinXsys `test_2d_oscillating_beam`).
//!
//! Plate L = 0.2 m long, H = 0.02 m thick, ρ = 1000 kg/m³, E = 2 MPa, ν = 0.3975, 2-D (plane
//! strain), clamped over x < 0 by four particle columns (more than the kernel support of
//! 2.6 Δx, so the first free column sees a full clamp). Initial velocity v_y = v_f c_s f(x)
//! (f the first-mode shape, 1 at the tip, c_s = √(K/ρ)), v_f = 0.01: the tip amplitude is
//! v_f c_s/ω ≈ 0.12 L, where the geometric nonlinearity shifts the period by well under 1 %.
//! Scored: the period of the tip's y-displacement (mean over the last column) against
//! thin-plate theory, T = 0.2540 s.

use serde::Serialize;
use std::time::Instant;

use super::signal::analyse;
use super::{lattice, mean_over, run_until, CaseResult, SolidBenchRun, SolidCase, Timer};
use crate::solid::{ElasticMaterial, ElasticSolid, SolidConfig, SolidError, SolidParticles};
use crate::space::Space;
use poresph_analytic::elastic::{cantilever_mode_shape, cantilever_plate_period};

/// Plate length L (m).
pub const LENGTH: f64 = 0.2;
/// Plate thickness H (m).
pub const THICKNESS: f64 = 0.02;
/// Density ρ (kg/m³).
pub const DENSITY: f64 = 1000.0;
/// Young's modulus E (Pa).
pub const YOUNGS_MODULUS: f64 = 2e6;
/// Poisson's ratio ν.
pub const POISSON: f64 = 0.3975;
/// Tip speed over c_s at t = 0.
pub const TIP_VELOCITY_OVER_CS: f64 = 0.01;
/// Clamp columns behind x = 0.
pub const CLAMP_COLUMNS: usize = 4;
const SOURCE: &str = "thin-plate theory: ω² = E H² k⁴ / (12 ρ (1 − ν²)), kL = 1.8751";

/// The case's settings.
#[derive(Clone, Debug)]
pub struct Plate {
    /// Particles across H.
    pub resolution: usize,
    /// Simulated periods (theory's T); default 3.
    pub periods: f64,
    /// Solid parameters (kernel, hourglass, CFL); `dx` is set from the resolution.
    pub config: SolidConfig,
}

/// What the plate run measured.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PlateResult {
    /// Measured period (s).
    pub period_s: f64,
    /// Thin-plate theory's period (s).
    pub reference_period_s: f64,
    /// Full periods the measurement spans.
    pub periods_measured: usize,
    /// Tip amplitude of the last cycle (m).
    pub tip_amplitude_m: f64,
    /// Ratio of successive peak-to-peak tip swings per period (1 = undamped).
    pub amplitude_ratio_per_period: Option<f64>,
    /// Tip speed at t = 0 over c_s.
    pub tip_velocity_over_cs: f64,
}

impl Plate {
    /// The full-length case at `resolution` particles across H.
    pub fn new(resolution: usize) -> Self {
        Plate { resolution, periods: 3.0, config: SolidConfig::default() }
    }

    /// The plate's particles (clamp first) and the last column's indices.
    pub fn build(&self) -> Result<(ElasticSolid<2>, Vec<usize>), SolidError> {
        let n = self.resolution.max(2);
        let dx = THICKNESS / n as f64;
        let columns = (LENGTH / dx).round() as usize;
        let pos = lattice([-(CLAMP_COLUMNS as f64) * dx, 0.0], [CLAMP_COLUMNS + columns, n], dx);
        let material = ElasticMaterial::new(YOUNGS_MODULUS, POISSON)?;
        let cs = material.sound_speed(DENSITY);
        let vel: Vec<[f64; 2]> = pos
            .iter()
            .map(|x| {
                if x[0] > 0.0 {
                    [0.0, TIP_VELOCITY_OVER_CS * cs * cantilever_mode_shape(x[0], LENGTH)]
                } else {
                    [0.0; 2]
                }
            })
            .collect();
        let tip: Vec<usize> = (0..pos.len()).filter(|&i| pos[i][0] > LENGTH - dx).collect();
        let mut p = SolidParticles::uniform(pos, dx, DENSITY);
        p.clamped = p.positions.iter().map(|x| x[0] < 0.0).collect();
        p.velocities = Some(vel);
        let config = SolidConfig { dx, ..self.config.clone() };
        Ok((ElasticSolid::new(p, material, config, Space::open())?, tip))
    }

    /// Runs `periods` theory periods and measures the tip's period.
    pub fn run(&self) -> Result<SolidBenchRun, SolidError> {
        let setup = Instant::now();
        let (mut solid, tip) = self.build()?;
        let reference = cantilever_plate_period(LENGTH, THICKNESS, DENSITY, YOUNGS_MODULUS, POISSON);
        let timer = Timer::start(setup);
        let (mut t, mut y) = (Vec::new(), Vec::new());
        run_until(&mut solid, self.periods * reference, |s| {
            t.push(s.time());
            y.push(mean_over(&tip, |i| s.displacement(i)[1]));
        })?;
        let osc = analyse(&t, &y);
        let period = osc.as_ref().map_or(f64::NAN, |o| o.period);
        let result = PlateResult {
            period_s: period,
            reference_period_s: reference,
            periods_measured: osc.as_ref().map_or(0, |o| o.periods),
            tip_amplitude_m: osc.as_ref().map_or(f64::NAN, |o| o.amplitude),
            amplitude_ratio_per_period: osc.as_ref().and_then(|o| o.decay_per_period),
            tip_velocity_over_cs: TIP_VELOCITY_OVER_CS,
        };
        Ok(timer.finish(
            SolidCase::OscillatingPlate,
            self.resolution,
            &solid,
            period / reference - 1.0,
            SOURCE,
            CaseResult::Plate(result),
        ))
    }
}

//! `turek-hron-csm3`: the Turek & Hron 2006 elastic flag under gravity, no fluid (CSM3).
//!
//! Flag 0.35 m × 0.02 m behind a rigid cylinder (radius 0.05 m, centre (0.2, 0.2) m), tip A at
//! (0.6, 0.2) m; ρ = 1000 kg/m³, ν = 0.4, μ = 0.5 MPa (E = 1.4 MPa), g = 2 m/s² along −y,
//! released from rest, undamped; 2-D (plane strain, as the benchmark). Particles fill the
//! rectangle x ∈ [0.2, 0.6], y ∈ [0.19, 0.21]; those inside the cylinder are clamped (the
//! flag is attached along the arc, with a clamp deeper than the kernel support). Measured: the
//! tip's y-displacement (mean of the last column, whose centre is A) over `periods` of the
//! published 1.0995 Hz, then ½(max + min), ½(max − min) and the frequency. Scored: the mean
//! against −63.607 mm; amplitude (65.160 mm) and frequency errors are in the result.

use serde::Serialize;
use std::time::Instant;

use super::signal::analyse;
use super::{lattice, mean_over, run_until, CaseResult, SolidBenchRun, SolidCase, Timer};
use crate::solid::{ElasticMaterial, ElasticSolid, SolidConfig, SolidError, SolidParticles};
use crate::space::Space;
use poresph_analytic::elastic::turek_hron as th;

const SOURCE: &str = "Turek & Hron 2006, CSM3 (finest grid)";

/// The case's settings.
#[derive(Clone, Debug)]
pub struct Csm3 {
    /// Particles across the flag's thickness.
    pub resolution: usize,
    /// Simulated periods of the published frequency (default 4).
    pub periods: f64,
    /// Solid parameters; `dx`, `body_force` are set by the case.
    pub config: SolidConfig,
}

/// What the CSM3 run measured (m, Hz).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Csm3Result {
    /// Tip y-displacement mean ½(max + min) of the last cycle (m).
    pub tip_y_mean_m: f64,
    /// Published mean (m).
    pub reference_tip_y_mean_m: f64,
    /// Tip y-displacement amplitude ½(max − min) (m).
    pub tip_y_amplitude_m: f64,
    /// Published amplitude (m).
    pub reference_tip_y_amplitude_m: f64,
    /// Amplitude / published − 1.
    pub amplitude_rel_error: f64,
    /// Frequency of the tip's oscillation (Hz).
    pub frequency_hz: f64,
    /// Published frequency (Hz).
    pub reference_frequency_hz: f64,
    /// Frequency / published − 1.
    pub frequency_rel_error: f64,
    /// Tip x-displacement mean of the last cycle (m).
    pub tip_x_mean_m: f64,
    /// Published x mean (m).
    pub reference_tip_x_mean_m: f64,
}

impl Csm3 {
    /// The full-length case at `resolution` particles across the flag.
    pub fn new(resolution: usize) -> Self {
        Csm3 { resolution, periods: 4.0, config: SolidConfig::default() }
    }

    /// Releases the flag and measures its tip.
    pub fn run(&self) -> Result<SolidBenchRun, SolidError> {
        let setup = Instant::now();
        let n = self.resolution.max(2);
        let dx = th::FLAG_THICKNESS / n as f64;
        let [cx, cy] = th::CYLINDER_CENTRE;
        let x_end = th::TIP[0];
        let columns = ((x_end - cx) / dx).round() as usize;
        let pos = lattice([x_end - columns as f64 * dx, th::TIP[1] - 0.5 * th::FLAG_THICKNESS], [columns, n], dx);
        let r2 = th::CYLINDER_RADIUS * th::CYLINDER_RADIUS;
        let tip: Vec<usize> = (0..pos.len()).filter(|&i| pos[i][0] > x_end - dx).collect();
        let e = 2.0 * th::SHEAR_MODULUS * (1.0 + th::POISSON);
        let material = ElasticMaterial::new(e, th::POISSON)?;
        let mut p = SolidParticles::uniform(pos, dx, th::DENSITY);
        p.clamped = p.positions.iter().map(|x| (x[0] - cx).powi(2) + (x[1] - cy).powi(2) < r2).collect();
        let config = SolidConfig { dx, body_force: Some(vec![0.0, -th::GRAVITY]), ..self.config.clone() };
        let mut solid = ElasticSolid::new(p, material, config, Space::open())?;
        let timer = Timer::start(setup);
        let (mut t, mut uy, mut ux) = (Vec::new(), Vec::new(), Vec::new());
        run_until(&mut solid, self.periods / th::CSM3_FREQUENCY, |s| {
            t.push(s.time());
            uy.push(mean_over(&tip, |i| s.displacement(i)[1]));
            ux.push(mean_over(&tip, |i| s.displacement(i)[0]));
        })?;
        let oy = analyse(&t, &uy);
        let ox = analyse(&t, &ux);
        let (mean, amplitude, frequency) =
            oy.as_ref().map_or((f64::NAN, f64::NAN, f64::NAN), |o| (o.mean, o.amplitude, 1.0 / o.period));
        let result = Csm3Result {
            tip_y_mean_m: mean,
            reference_tip_y_mean_m: th::CSM3_TIP_Y_MEAN,
            tip_y_amplitude_m: amplitude,
            reference_tip_y_amplitude_m: th::CSM3_TIP_Y_AMPLITUDE,
            amplitude_rel_error: amplitude / th::CSM3_TIP_Y_AMPLITUDE - 1.0,
            frequency_hz: frequency,
            reference_frequency_hz: th::CSM3_FREQUENCY,
            frequency_rel_error: frequency / th::CSM3_FREQUENCY - 1.0,
            tip_x_mean_m: ox.map_or(f64::NAN, |o| o.mean),
            reference_tip_x_mean_m: th::CSM3_TIP_X_MEAN,
        };
        Ok(timer.finish(
            SolidCase::TurekHronCsm3,
            self.resolution,
            &solid,
            mean / th::CSM3_TIP_Y_MEAN - 1.0,
            SOURCE,
            CaseResult::Csm3(result),
        ))
    }
}

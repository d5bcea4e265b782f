//! `compression`: a 3-D bar under equal and opposite end loads (uniaxial stress), relaxed to
//! rest, against Hooke's law.
//!
//! Bar 0.4 m × 0.1 m × 0.1 m, ρ = 1000 kg/m³, E = 1 MPa, ν = 0.3, free everywhere; the particles
//! of each end column carry an equal share of the end force σA, σ = −1e-4 E (compression), so
//! the bar is in equilibrium with zero net force and, away from the ends (Saint-Venant), in
//! uniaxial stress σ. Dynamic relaxation: mass damping γ = 2ω₁, ω₁ = πc/L the bar's first
//! free–free mode (c = √(E/ρ)), for 14/ω₁ (the slowest decay e^{−γt/2} reaches 1e-6).
//! Scored: σ/ε_xx with ε_xx the strain between the columns at L/4 and 3L/4, against E; the
//! lateral strain gives Poisson's ratio as a second check.

use serde::Serialize;
use std::time::Instant;

use super::{lattice, mean_over, run_until, CaseResult, SolidBenchRun, SolidCase, Timer};
use crate::solid::{ElasticMaterial, ElasticSolid, SolidConfig, SolidError, SolidParticles};
use crate::space::Space;

/// Bar length (m).
pub const LENGTH: f64 = 0.4;
/// Bar side (m).
pub const WIDTH: f64 = 0.1;
/// Density (kg/m³).
pub const DENSITY: f64 = 1000.0;
/// Young's modulus (Pa).
pub const YOUNGS_MODULUS: f64 = 1e6;
/// Poisson's ratio.
pub const POISSON: f64 = 0.3;
/// Applied stress over E (compression).
pub const STRESS_OVER_E: f64 = -1e-4;
const SOURCE: &str = "Hooke: uniaxial stress σ = E ε";

/// The case's settings.
#[derive(Clone, Debug)]
pub struct Compression {
    /// Particles across the bar's side.
    pub resolution: usize,
    /// Relaxation time in units of 1/ω₁ (default 14).
    pub relaxation: f64,
    /// Solid parameters; `dx`, `damping` are set by the case.
    pub config: SolidConfig,
}

/// What the compression run measured.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CompressionResult {
    /// Applied stress σ (Pa).
    pub stress_pa: f64,
    /// Axial strain between L/4 and 3L/4.
    pub strain: f64,
    /// σ / ε (Pa).
    pub modulus_pa: f64,
    /// Hooke's modulus E (Pa).
    pub reference_modulus_pa: f64,
    /// −ε_lateral / ε_axial in the middle half.
    pub poisson_ratio: f64,
    /// The material's ν.
    pub reference_poisson_ratio: f64,
}

impl Compression {
    /// The full-length case at `resolution` particles across the side.
    pub fn new(resolution: usize) -> Self {
        Compression { resolution, relaxation: 14.0, config: SolidConfig::default() }
    }

    /// Relaxes the loaded bar and measures σ/ε.
    pub fn run(&self) -> Result<SolidBenchRun, SolidError> {
        let setup = Instant::now();
        let n = self.resolution.max(2);
        let dx = WIDTH / n as f64;
        let nx = (LENGTH / dx).round() as usize;
        let pos = lattice([0.0; 3], [nx, n, n], dx);
        let material = ElasticMaterial::new(YOUNGS_MODULUS, POISSON)?;
        let omega = std::f64::consts::PI * (YOUNGS_MODULUS / DENSITY).sqrt() / LENGTH;
        let stress = STRESS_OVER_E * YOUNGS_MODULUS;
        let face = (n * n) as f64;
        let load: Vec<[f64; 3]> = pos
            .iter()
            .map(|x| {
                let f = stress * WIDTH * WIDTH / face;
                if x[0] < dx {
                    [-f, 0.0, 0.0]
                } else if x[0] > LENGTH - dx {
                    [f, 0.0, 0.0]
                } else {
                    [0.0; 3]
                }
            })
            .collect();
        let near = |x: f64, at: f64| (x - at).abs() <= 0.5 * dx + 1e-12 * LENGTH;
        // Columns closest to L/4 and 3L/4 (cell centres straddle them when nx/4 is whole).
        let column = |at: f64| -> Vec<usize> {
            let c = ((at / dx - 0.5).round() + 0.5) * dx;
            (0..pos.len()).filter(|&i| near(pos[i][0], c)).collect()
        };
        let (c1, c2) = (column(0.25 * LENGTH), column(0.75 * LENGTH));
        let (x1, x2) = (pos[c1[0]][0], pos[c2[0]][0]);
        let middle = |i: usize| pos[i][0] >= x1 && pos[i][0] <= x2;
        let top: Vec<usize> = (0..pos.len()).filter(|&i| middle(i) && pos[i][1] > WIDTH - dx).collect();
        let bottom: Vec<usize> = (0..pos.len()).filter(|&i| middle(i) && pos[i][1] < dx).collect();
        let p = SolidParticles::uniform(pos, dx, DENSITY);
        let config = SolidConfig { dx, damping: 2.0 * omega, ..self.config.clone() };
        let mut solid = ElasticSolid::new(p, material, config, Space::open())?;
        solid.set_load(load)?;
        let timer = Timer::start(setup);
        run_until(&mut solid, self.relaxation / omega, |_| {})?;
        let ux = |set: &[usize]| mean_over(set, |i| solid.displacement(i)[0]);
        let uy = |set: &[usize]| mean_over(set, |i| solid.displacement(i)[1]);
        let strain = (ux(&c2) - ux(&c1)) / (x2 - x1);
        let lateral = (uy(&top) - uy(&bottom)) / (WIDTH - dx);
        let modulus = stress / strain;
        let result = CompressionResult {
            stress_pa: stress,
            strain,
            modulus_pa: modulus,
            reference_modulus_pa: YOUNGS_MODULUS,
            poisson_ratio: -lateral / strain,
            reference_poisson_ratio: POISSON,
        };
        Ok(timer.finish(
            SolidCase::Compression,
            self.resolution,
            &solid,
            modulus / YOUNGS_MODULUS - 1.0,
            SOURCE,
            CaseResult::Compression(result),
        ))
    }
}

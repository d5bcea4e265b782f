//! `lame-cylinder`: a thick-walled cylinder under internal pressure (the pore pressure loading
//! a wall), relaxed to rest, against Lamé's plane-strain solution.
//!
//! Inner radius a = 0.5 m, outer b = 1 m, ρ = 1000 kg/m³, E = 1 MPa, ν = 0.3, p = 100 Pa
//! (strain ~1e-4), 2-D. Particles on concentric rings r_k = a + (k + ½)Δx, Δx = (b − a)/n, each
//! ring with N_k = round(2πr_k/Δx) particles of area (2πr_k/N_k)Δx, alternate rings rotated by
//! half a spacing; the pressure acts on the inner ring as forces p·(2πa/N₀) along r̂ (the
//! traction on the surface r = a that the ring's particles span). Dynamic relaxation with mass
//! damping γ = 2ω, ω = c_p/a (the wall's breathing mode is below this), for 14/ω... 30/ω.
//! Scored: the largest relative error of a ring's mean radial displacement against
//! u_r(r_k) = (1 + ν) p a² / (E (b² − a²)) · [(1 − 2ν) r_k + b²/r_k].

use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

use super::{mean_over, run_until, CaseResult, SolidBenchRun, SolidCase, Timer};
use crate::solid::{ElasticMaterial, ElasticSolid, SolidConfig, SolidError, SolidParticles};
use crate::space::Space;
use poresph_analytic::elastic::lame_radial_displacement;

/// Inner radius (m).
pub const INNER: f64 = 0.5;
/// Outer radius (m).
pub const OUTER: f64 = 1.0;
/// Density (kg/m³).
pub const DENSITY: f64 = 1000.0;
/// Young's modulus (Pa).
pub const YOUNGS_MODULUS: f64 = 1e6;
/// Poisson's ratio.
pub const POISSON: f64 = 0.3;
/// Internal pressure (Pa).
pub const PRESSURE: f64 = 100.0;
const SOURCE: &str = "Lamé thick-walled cylinder, plane strain";

/// The case's settings.
#[derive(Clone, Debug)]
pub struct Lame {
    /// Rings across the wall.
    pub resolution: usize,
    /// Relaxation time in units of 1/ω (default 30).
    pub relaxation: f64,
    /// Solid parameters; `dx`, `damping` are set by the case.
    pub config: SolidConfig,
}

/// What the Lamé run measured.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct LameResult {
    /// Mean radial displacement of the inner ring (m).
    pub inner_displacement_m: f64,
    /// Lamé's value at the inner ring's radius (m).
    pub exact_inner_displacement_m: f64,
    /// Mean radial displacement of the outer ring (m).
    pub outer_displacement_m: f64,
    /// Lamé's value at the outer ring's radius (m).
    pub exact_outer_displacement_m: f64,
    /// Ring with the largest error (0 = inner).
    pub worst_ring: usize,
}

impl Lame {
    /// The full-length case at `resolution` rings across the wall.
    pub fn new(resolution: usize) -> Self {
        Lame { resolution, relaxation: 30.0, config: SolidConfig::default() }
    }

    /// Relaxes the pressurised cylinder and compares every ring with Lamé.
    pub fn run(&self) -> Result<SolidBenchRun, SolidError> {
        let setup = Instant::now();
        let n = self.resolution.max(2);
        let dx = (OUTER - INNER) / n as f64;
        let (mut pos, mut vol, mut rings) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..n {
            let r = INNER + (k as f64 + 0.5) * dx;
            let m = (2.0 * PI * r / dx).round() as usize;
            let shift = if k % 2 == 1 { 0.5 } else { 0.0 };
            let mut ring = Vec::with_capacity(m);
            for j in 0..m {
                let th = 2.0 * PI * (j as f64 + shift) / m as f64;
                ring.push(pos.len());
                pos.push([r * th.cos(), r * th.sin()]);
                vol.push(2.0 * PI * r / m as f64 * dx);
            }
            rings.push((r, ring));
        }
        let inner_share = 2.0 * PI * INNER / rings[0].1.len() as f64;
        let mut load = vec![[0.0; 2]; pos.len()];
        for &i in &rings[0].1 {
            let r = (pos[i][0] * pos[i][0] + pos[i][1] * pos[i][1]).sqrt();
            load[i] = [PRESSURE * inner_share * pos[i][0] / r, PRESSURE * inner_share * pos[i][1] / r];
        }
        let material = ElasticMaterial::new(YOUNGS_MODULUS, POISSON)?;
        let omega = material.p_wave_speed(DENSITY) / INNER;
        let mut p = SolidParticles::uniform(pos, dx, DENSITY);
        p.volume = vol;
        let config = SolidConfig { dx, damping: 2.0 * omega, ..self.config.clone() };
        let mut solid = ElasticSolid::new(p, material, config, Space::open())?;
        solid.set_load(load)?;
        let timer = Timer::start(setup);
        run_until(&mut solid, self.relaxation / omega, |_| {})?;
        let radial = |i: usize| {
            let (x, u) = (solid.reference_positions()[i], solid.displacement(i));
            (x[0] * u[0] + x[1] * u[1]) / (x[0] * x[0] + x[1] * x[1]).sqrt()
        };
        let exact = |r: f64| lame_radial_displacement(r, INNER, OUTER, PRESSURE, YOUNGS_MODULUS, POISSON);
        let errors: Vec<f64> = rings.iter().map(|(r, ring)| mean_over(ring, radial) / exact(*r) - 1.0).collect();
        let worst = (0..errors.len()).max_by(|&a, &b| errors[a].abs().total_cmp(&errors[b].abs())).unwrap_or(0);
        let (r0, r1) = (rings[0].0, rings[n - 1].0);
        let result = LameResult {
            inner_displacement_m: mean_over(&rings[0].1, radial),
            exact_inner_displacement_m: exact(r0),
            outer_displacement_m: mean_over(&rings[n - 1].1, radial),
            exact_outer_displacement_m: exact(r1),
            worst_ring: worst,
        };
        Ok(timer.finish(
            SolidCase::LameCylinder,
            self.resolution,
            &solid,
            errors[worst],
            SOURCE,
            CaseResult::Lame(result),
        ))
    }
}

//! Validation cases of the elastic solid as `poresph sph bench` cases: a run at a resolution,
//! timed, scored by `rel_error` against an exact or published value.
//!
//! | case | dimension | measured | reference |
//! |---|---|---|---|
//! | `oscillating-plate` | 2 | first-mode period | thin-plate theory ([`poresph_analytic::elastic::cantilever_plate_period`]) |
//! | `compression` | 3 | σ/ε in the middle of a bar under end loads | Hooke (E) |
//! | `lame-cylinder` | 2 | radial displacement of every ring | Lamé (plane strain) |
//! | `turek-hron-csm3` | 2 | tip y mean, amplitude, frequency | Turek & Hron 2006 |

pub mod compression;
pub mod csm3;
pub mod lame;
pub mod plate;
pub mod signal;

use serde::Serialize;
use std::time::Instant;

use super::body::ElasticSolid;
use super::error::SolidError;
use crate::scene::bench::process_cpu_seconds;

/// A solid validation case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolidCase {
    /// Cantilever plate in its first bending mode (Gray, Monaghan & Swift 2001).
    OscillatingPlate,
    /// A bar under equal and opposite end loads (uniaxial stress), relaxed to rest.
    Compression,
    /// Thick-walled cylinder under internal pressure, relaxed to rest.
    LameCylinder,
    /// Turek & Hron 2006 CSM3: the elastic flag under gravity, no fluid.
    TurekHronCsm3,
}

/// Names accepted by [`SolidCase::parse`].
pub const SOLID_CASE_NAMES: [&str; 4] = ["oscillating-plate", "compression", "lame-cylinder", "turek-hron-csm3"];

impl SolidCase {
    /// Case by name; `None` for an unknown one.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "oscillating-plate" => SolidCase::OscillatingPlate,
            "compression" => SolidCase::Compression,
            "lame-cylinder" => SolidCase::LameCylinder,
            "turek-hron-csm3" => SolidCase::TurekHronCsm3,
            _ => return None,
        })
    }

    /// The case's name.
    pub fn name(&self) -> &'static str {
        match self {
            SolidCase::OscillatingPlate => SOLID_CASE_NAMES[0],
            SolidCase::Compression => SOLID_CASE_NAMES[1],
            SolidCase::LameCylinder => SOLID_CASE_NAMES[2],
            SolidCase::TurekHronCsm3 => SOLID_CASE_NAMES[3],
        }
    }

    /// Resolutions (particles across the plate, bar, wall or flag) run when none are given.
    pub fn default_resolutions(&self) -> Vec<usize> {
        match self {
            SolidCase::OscillatingPlate => vec![5, 10, 20],
            SolidCase::Compression => vec![4, 6, 8],
            SolidCase::LameCylinder => vec![5, 10, 20],
            SolidCase::TurekHronCsm3 => vec![4, 8, 16],
        }
    }

    /// Runs the case at `resolution` with its full-length settings.
    pub fn run(&self, resolution: usize) -> Result<SolidBenchRun, SolidError> {
        match self {
            SolidCase::OscillatingPlate => plate::Plate::new(resolution).run(),
            SolidCase::Compression => compression::Compression::new(resolution).run(),
            SolidCase::LameCylinder => lame::Lame::new(resolution).run(),
            SolidCase::TurekHronCsm3 => csm3::Csm3::new(resolution).run(),
        }
    }
}

/// What one case measured, beyond the score.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(untagged)]
pub enum CaseResult {
    /// `oscillating-plate`.
    Plate(plate::PlateResult),
    /// `compression`.
    Compression(compression::CompressionResult),
    /// `lame-cylinder`.
    Lame(lame::LameResult),
    /// `turek-hron-csm3`.
    Csm3(csm3::Csm3Result),
}

/// One timed run of a solid case (SI; times wall-clock or CPU seconds of the time loop).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SolidBenchRun {
    /// Case name.
    pub case: &'static str,
    /// Spatial dimension.
    pub dimension: usize,
    /// Particles across the case's thickness.
    pub resolution: usize,
    /// Solid particles (clamped included).
    pub particles: usize,
    /// Of which clamped.
    pub clamped_particles: usize,
    /// Bonded (directed) pairs.
    pub bonds: usize,
    /// Solid sub-steps taken.
    pub substeps: u64,
    /// Simulated time (s).
    pub t_final_s: f64,
    /// Solid sound speed c_s = √(K/ρ) (m/s).
    pub sound_speed_m_per_s: f64,
    /// P-wave speed c_p (m/s), which sets the step.
    pub wave_speed_m_per_s: f64,
    /// The scored quantity / its reference − 1.
    pub rel_error: f64,
    /// Where the reference comes from.
    pub reference_source: &'static str,
    /// The case's own numbers (flat in the JSON).
    #[serde(flatten)]
    pub result: CaseResult,
    /// Wall-clock time of the time loop (s).
    pub wall_s: f64,
    /// CPU time of the process during the time loop (s; Linux only).
    pub cpu_s: Option<f64>,
    /// Set-up time (bonds, corrections) (s).
    pub setup_s: f64,
    /// Rayon threads.
    pub threads: usize,
    /// CPU µs per particle per sub-step: the cost of the elastic solid's step, load-independent.
    pub cpu_us_per_particle_substep: Option<f64>,
    /// Particles × sub-steps per wall-clock second.
    pub particle_substeps_per_s: f64,
}

/// Timing of a case's time loop.
pub(crate) struct Timer {
    t0: Instant,
    c0: Option<f64>,
    setup_s: f64,
}

impl Timer {
    /// Starts the loop clock; `setup` is the clock started before the solid was built.
    pub fn start(setup: Instant) -> Self {
        Timer { setup_s: setup.elapsed().as_secs_f64(), t0: Instant::now(), c0: process_cpu_seconds() }
    }

    /// The run record of `solid` after its time loop.
    pub fn finish<const D: usize>(
        self,
        case: SolidCase,
        resolution: usize,
        solid: &ElasticSolid<D>,
        rel_error: f64,
        reference_source: &'static str,
        result: CaseResult,
    ) -> SolidBenchRun {
        let wall_s = self.t0.elapsed().as_secs_f64();
        let cpu_s = self.c0.zip(process_cpu_seconds()).map(|(a, b)| b - a);
        let work = solid.len() as f64 * solid.substeps() as f64;
        let rho_min = solid.masses().iter().zip(solid.volumes()).map(|(m, v)| m / v).fold(f64::INFINITY, f64::min);
        SolidBenchRun {
            case: case.name(),
            dimension: D,
            resolution,
            particles: solid.len(),
            clamped_particles: solid.clamped().iter().filter(|c| **c).count(),
            bonds: solid.bonds(),
            substeps: solid.substeps(),
            t_final_s: solid.time(),
            sound_speed_m_per_s: solid.material().sound_speed(rho_min),
            wave_speed_m_per_s: solid.wave_speed(),
            rel_error,
            reference_source,
            result,
            wall_s,
            cpu_s,
            setup_s: self.setup_s,
            threads: rayon::current_num_threads(),
            cpu_us_per_particle_substep: cpu_s.filter(|c| *c > 0.0).map(|c| 1e6 * c / work.max(1.0)),
            particle_substeps_per_s: work / wall_s.max(1e-12),
        }
    }
}

/// Steps `solid` at its stable step until `t_end` (s), the last step shortened to land on it,
/// calling `probe` after every sub-step.
pub(crate) fn run_until<const D: usize>(
    solid: &mut ElasticSolid<D>,
    t_end: f64,
    mut probe: impl FnMut(&ElasticSolid<D>) + Send,
) -> Result<(), SolidError> {
    // On a pool thread, as `ElasticSolid::advance`.
    rayon::scope(|_| {
        probe(solid);
        while solid.time() < t_end * (1.0 - 1e-12) {
            let dt = solid.stable_dt().min(t_end - solid.time());
            solid.substep(dt)?;
            probe(solid);
        }
        Ok(())
    })
}

/// Mean of `f(i)` over the particle indices `set`.
pub(crate) fn mean_over(set: &[usize], f: impl Fn(usize) -> f64) -> f64 {
    set.iter().map(|&i| f(i)).sum::<f64>() / set.len() as f64
}

/// Particles of a lattice block: `n` cells per axis from `origin` at spacing `dx` (cell
/// centres), axis 0 fastest.
pub(crate) fn lattice<const D: usize>(origin: [f64; D], n: [usize; D], dx: f64) -> Vec<[f64; D]> {
    let total: usize = n.iter().product();
    (0..total)
        .map(|mut idx| {
            let mut x = origin;
            for k in 0..D {
                x[k] += ((idx % n[k]) as f64 + 0.5) * dx;
                idx /= n[k];
            }
            x
        })
        .collect()
}

/// The observed order −d ln|rel_error| / d ln resolution over runs with a non-zero error.
pub fn observed_order(runs: &[SolidBenchRun]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = runs
        .iter()
        .filter(|r| r.rel_error != 0.0 && r.rel_error.is_finite())
        .map(|r| ((r.resolution as f64).ln(), r.rel_error.abs().ln()))
        .collect();
    crate::scene::bench::least_squares_slope(&pts).map(|s| -s)
}

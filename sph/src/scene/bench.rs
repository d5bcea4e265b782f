//! Timed runs of the [`cases`](super::cases) and their convergence study: error against the
//! reference at several resolutions and the observed order from the log–log slope.

use super::cases::{couette_linf_error, poiseuille_linf_error, BenchCase};
use super::layout::SceneError;
use super::outcome::RunOutcome;
use super::simulate::{prepare, stop_rule};
use super::spec::SceneSpec;
use crate::Simulation;
use serde::Serialize;
use std::ops::ControlFlow;
use std::time::Instant;

/// Where the Couette case's reference profile comes from.
const COUETTE_SOURCE: &str = "plane Couette u = U y/H; start-up series Morris 1997 eq. 22";

/// A velocity profile compared with its exact solution during a run.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct ProfileCheck {
    /// Simulated time of the comparison (s): the first step ending at or after the requested
    /// time, the exact solution taken at this time.
    pub t_s: f64,
    /// max |u − u_exact| / U over the fluid.
    pub linf_rel: f64,
}

/// One timed run (SI units; times are wall-clock seconds of the solver loop only).
#[derive(Clone, Debug, Serialize)]
pub struct BenchRun {
    /// Case name.
    pub case: &'static str,
    /// Spatial dimension.
    pub dimension: usize,
    /// Particles across the characteristic length.
    pub resolution: usize,
    /// Fluid + wall particles.
    pub particles: usize,
    /// Particles, steps, steady or not, permeability and its reference (flat in the JSON).
    #[serde(flatten)]
    pub outcome: RunOutcome,
    /// Wall-clock time of the time loop (s).
    pub wall_s: f64,
    /// CPU time of the whole process during the time loop (s; all threads; Linux only).
    pub cpu_s: Option<f64>,
    /// (fluid + wall particles) × steps / cpu_s: throughput per CPU-second, comparable
    /// across loaded machines and with single-threaded codes.
    pub particle_steps_per_cpu_s: Option<f64>,
    /// Wall-clock time of seeding and solver set-up (s).
    pub setup_s: f64,
    /// Rayon worker threads used.
    pub threads: usize,
    /// Plane Poiseuille and Couette: max |u − u_exact| / U over the fluid at the end, U the
    /// peak (Poiseuille, PySPH's `linf_rel`) or the plate speed (Couette).
    pub profile_linf_rel: Option<f64>,
    /// Couette: the start-up profile against Morris 1997 eq. 22 at the case's check times.
    pub transient_profile_linf_rel: Option<Vec<ProfileCheck>>,
    /// (fluid + wall particles) × steps / wall_s.
    pub particle_steps_per_s: f64,
    /// `particle_steps_per_s / threads`.
    pub particle_steps_per_s_per_thread: f64,
}

/// Runs `case` at `resolution` to its stop rule and times it.
pub fn run_case(case: BenchCase, resolution: usize) -> Result<BenchRun, SceneError> {
    match case.dimension() {
        2 => run_dim::<2>(case, resolution),
        _ => run_dim::<3>(case, resolution),
    }
}

fn run_dim<const D: usize>(case: BenchCase, resolution: usize) -> Result<BenchRun, SceneError> {
    let spec = case.scene(resolution);
    let t0 = Instant::now();
    let mut prepared = prepare::<D>(&spec)?;
    let setup_s = t0.elapsed().as_secs_f64();
    let (t1, c1) = (Instant::now(), process_cpu_seconds());
    let check_times = case.check_times();
    let mut transient = Vec::with_capacity(check_times.len());
    let summary = prepared.simulation.run_observed(stop_rule(&spec), |sim, step| {
        if transient.len() < check_times.len() && step.time >= check_times[transient.len()] {
            let linf_rel = profile_error(case, &spec, sim, step.time).unwrap_or(f64::NAN);
            transient.push(ProfileCheck { t_s: step.time, linf_rel });
        }
        ControlFlow::Continue(())
    })?;
    let wall_s = t1.elapsed().as_secs_f64();
    let cpu_s = c1.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    let sim = &prepared.simulation;
    let mut outcome = RunOutcome::new(&prepared.layout, &summary);
    if case == BenchCase::Couette2d {
        outcome.reference_source = Some(COUETTE_SOURCE);
    }
    let profile_linf_rel = profile_error(case, &spec, sim, f64::INFINITY);
    let threads = rayon::current_num_threads();
    let throughput = outcome.particle_steps_per(wall_s);
    Ok(BenchRun {
        case: case.name(),
        dimension: D,
        resolution,
        particles: outcome.particles(),
        wall_s,
        cpu_s,
        particle_steps_per_cpu_s: cpu_s.filter(|c| *c > 0.0).map(|c| outcome.particle_steps_per(c)),
        setup_s,
        threads,
        outcome,
        profile_linf_rel,
        transient_profile_linf_rel: (!check_times.is_empty()).then_some(transient),
        particle_steps_per_s: throughput,
        particle_steps_per_s_per_thread: throughput / threads as f64,
    })
}

/// max |u − u_exact| / U over the fluid of the plate cases, against the exact profile at time
/// `t` (s; Couette start-up, `f64::INFINITY` for steady) or the steady Poiseuille profile;
/// `None` for the other cases.
fn profile_error<const D: usize>(case: BenchCase, spec: &SceneSpec, sim: &Simulation<D>, t: f64) -> Option<f64> {
    let gap = spec.characteristic_length();
    let y0 = 0.5 * (spec.domain.size[1] - gap);
    let nu = spec.fluid.viscosity / spec.fluid.density;
    let (pos, vel) = (sim.fluid_positions(), sim.fluid_velocities());
    match case {
        BenchCase::Poiseuille2d | BenchCase::Poiseuille3d => {
            Some(poiseuille_linf_error(pos, vel, y0, gap, spec.driving.body_force, nu))
        }
        BenchCase::Couette2d => {
            let u_wall = spec.geometry.plate_velocities().1.map_or(0.0, |v| v[0]);
            Some(couette_linf_error(pos, vel, y0, gap, u_wall, nu, t))
        }
        _ => None,
    }
}

impl BenchRun {
    /// The run's score: k/k_ref − 1 where a permeability is defined, else the final profile
    /// error (Couette).
    pub fn error(&self) -> Option<f64> {
        self.outcome.rel_error.or(self.profile_linf_rel)
    }
}

/// User + system CPU time of this process (s) from `/proc/self/stat` (fields 14–15, in
/// USER_HZ = 100 ticks/s, fixed by the Linux ABI); `None` where that file does not exist.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) may contain spaces; fields after it start past the last ')'.
    let rest = &stat[stat.rfind(')')? + 1..];
    let mut fields = rest.split_whitespace().skip(11);
    let utime: f64 = fields.next()?.parse().ok()?;
    let stime: f64 = fields.next()?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// Observed order of convergence: −slope of the least-squares line through
/// (ln resolution, ln |error|), error as [`BenchRun::error`]. `None` with fewer than two runs
/// with a non-zero error.
pub fn observed_order(runs: &[BenchRun]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            r.error().filter(|e| *e != 0.0 && e.is_finite()).map(|e| ((r.resolution as f64).ln(), e.abs().ln()))
        })
        .collect();
    least_squares_slope(&pts).map(|s| -s)
}

/// Slope of ln |error| ([`BenchRun::error`]) against ln wall_s (error per cost; negative is
/// good).
pub fn error_vs_time_slope(runs: &[BenchRun]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            r.error().filter(|e| *e != 0.0 && e.is_finite() && r.wall_s > 0.0).map(|e| (r.wall_s.ln(), e.abs().ln()))
        })
        .collect();
    least_squares_slope(&pts)
}

/// Least-squares slope dy/dx of `pts` (x, y); `None` with fewer than two points or all x equal.
pub fn least_squares_slope(pts: &[(f64, f64)]) -> Option<f64> {
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law() {
        let pts: Vec<(f64, f64)> = [10.0f64, 20.0, 40.0].iter().map(|&n| (n.ln(), (3.0 * n.powf(-2.0)).ln())).collect();
        assert!((least_squares_slope(&pts).unwrap() + 2.0).abs() < 1e-12);
        assert!(least_squares_slope(&pts[..1]).is_none());
    }

    #[test]
    fn cpu_time_is_read_and_grows() {
        if let Some(a) = process_cpu_seconds() {
            let mut x = 0.0f64;
            for i in 0..20_000_000 {
                x += (i as f64).sqrt();
            }
            assert!(x > 0.0);
            assert!(process_cpu_seconds().unwrap() >= a);
        }
    }
}

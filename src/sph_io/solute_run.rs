//! The solute stage of an SPH run and its report: once the flow has settled, a tracer enters
//! through the inlet face ([`SoluteSpec`]: D_m, step or pulse, tracers), the run carries on for
//! the stage's pore volumes, and the outlet record becomes a [`Breakthrough`] (the same
//! analysis and JSON shape as `poresph transport`), the tracers' paths a PolyData of lines and
//! their travel-time distribution.
//!
//! Q and V: V is the fluid volume, N Δx^D (each particle the lattice cell it was seeded in; the
//! density stays within ~1 % of ρ0); Q = V ū / L with ū the time-weighted mean fluid velocity
//! along the flow axis over the stage and L the box length along it. For a steady flow through
//! the closed (flux-inlet) sample the flux-weighted mean arrival is then V/Q = L/ū exactly, so
//! `arrival_balance` checks the SPH solute's conservation and the curve's completeness.

use crate::breakthrough::{
    Breakthrough, BreakthroughError, BreakthroughInput, DispersionRelation, Injection, LengthScale,
};
use crate::export::vtk::{DataArray, PolyData};
use poresph_sph::solute::{self, SoluteSpec, StageError};
use poresph_sph::{Simulation, SoluteConfig, SphError, StepStats, StopRule};
use serde::Serialize;
use std::ops::ControlFlow;

/// Why the solute stage could not run or be analysed.
#[derive(Debug, thiserror::Error)]
pub enum SoluteRunError {
    /// The request or the settled flow does not allow a stage. (Each variant's message carries
    /// its inner error's, which is therefore not also its `source`: a chain names it once.)
    #[error("solute stage: {0}")]
    Stage(StageError),
    /// The solver refused the solute or failed while carrying it.
    #[error("solute stage: {0}")]
    Solver(SphError),
    /// The flow axis has no periodic box face to be the inlet.
    #[error("solute stage: the flow axis {axis} needs a periodic box (its face is the inlet and the outlet)")]
    NoInletFace {
        /// The flow axis (0 = x).
        axis: usize,
    },
    /// The outlet record could not be analysed.
    #[error("solute breakthrough: {0}")]
    Breakthrough(BreakthroughError),
}

impl From<StageError> for SoluteRunError {
    fn from(e: StageError) -> Self {
        SoluteRunError::Stage(e)
    }
}

impl From<SphError> for SoluteRunError {
    fn from(e: SphError) -> Self {
        SoluteRunError::Solver(e)
    }
}

impl From<BreakthroughError> for SoluteRunError {
    fn from(e: BreakthroughError) -> Self {
        SoluteRunError::Breakthrough(e)
    }
}

/// The tracers' travel times from the inlet face to the outlet face (s).
#[derive(Clone, Debug, Default, Serialize)]
pub struct TravelTimes {
    /// Tracers released.
    pub tracers: usize,
    /// Of those, the ones that reached the outlet within the stage.
    pub arrived: usize,
    /// Mean travel time of the arrived tracers (s); each stands for an equal share of the flow,
    /// so this estimates V/Q.
    pub mean_s: Option<f64>,
    /// Their standard deviation (s).
    pub std_s: Option<f64>,
    /// Shortest, median and longest (s).
    pub min_median_max_s: Option<[f64; 3]>,
    /// Every arrived tracer's travel time, ascending (s).
    pub times_s: Vec<f64>,
}

impl TravelTimes {
    /// The distribution of `times` (s) among `tracers` released.
    fn new(tracers: usize, mut times: Vec<f64>) -> Self {
        times.sort_by(f64::total_cmp);
        let n = times.len();
        let mean = (n > 0).then(|| times.iter().sum::<f64>() / n as f64);
        let std = mean
            .filter(|_| n > 1)
            .map(|m| (times.iter().map(|t| (t - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt());
        let spread = (n > 0).then(|| [times[0], times[n / 2], times[n - 1]]);
        TravelTimes { tracers, arrived: n, mean_s: mean, std_s: std, min_median_max_s: spread, times_s: times }
    }
}

/// How the stage ran.
#[derive(Clone, Debug, Serialize)]
pub struct SoluteStageSummary {
    /// Length of the stage (s) and in pore volumes.
    pub duration_s: f64,
    /// Pore volumes the stage lasted.
    pub pore_volumes: f64,
    /// Time steps of the stage.
    pub steps: u64,
    /// Of those, the steps whose dt the diffusive limit 0.1 w²/D_m set.
    pub diffusion_limited_steps: u64,
    /// Wall-clock time of the stage (s).
    pub wall_s: f64,
    /// Smallest and largest particle C/C0 at the end (0 ≤ · ≤ 1 by the convex update).
    pub c_range: [f64; 2],
    /// |inventory − (injected − outflow)| / injected: the solute balance.
    pub balance_error: f64,
}

/// The solute part of an SPH run's report (`solute` in its JSON).
#[derive(Clone, Debug, Serialize)]
pub struct SphSolute {
    /// Breakthrough, moments, D_L and Pe (flat: `peclet`, `mean_arrival_s`, `pore_volume_m3`,
    /// `flow_rate_m3_s`, `dispersion_m2_s`, `breakthrough`, …).
    #[serde(flatten)]
    pub breakthrough: Breakthrough,
    /// The stage.
    pub stage: SoluteStageSummary,
    /// Tracer travel times.
    pub travel_times: TravelTimes,
}

/// A finished solute stage: the report part and the tracers' paths as lines.
pub struct SoluteOutcome {
    /// What the JSON carries.
    pub report: SphSolute,
    /// The tracers' paths (m; `None` without tracers): one polyline per tracer, consecutive
    /// samples joined, with `tracer` and `travel_time_s` (NaN: not arrived) per segment.
    pub paths: Option<PolyData>,
}

/// How far a solute stage has come, handed to the observer after every step.
#[derive(Clone, Copy, Debug)]
pub struct StageProgress<'a, const D: usize> {
    /// The step just taken (its `time` is the run's clock, s).
    pub stats: &'a StepStats<D>,
    /// Steps of the stage so far.
    pub steps: u64,
    /// Stage time so far in pore volumes V/Q (the flow's mean transit time at the start).
    pub pore_volumes_done: f64,
    /// Length of the whole stage in pore volumes.
    pub pore_volumes: f64,
}

impl<const D: usize> StageProgress<'_, D> {
    /// Steps the whole stage will take at the pace so far (`None` before any stage time).
    pub fn expected_steps(&self) -> Option<u64> {
        (self.pore_volumes_done > 0.0)
            .then(|| (self.steps as f64 * self.pore_volumes / self.pore_volumes_done).round() as u64)
    }
}

impl<const D: usize> std::fmt::Display for StageProgress<'_, D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "solute stage: step {}", self.steps)?;
        if let Some(n) = self.expected_steps() {
            write!(f, " of about {n}")?;
        }
        write!(
            f,
            ", {:.2} of {:.2} pore volumes, dt {:.3e} s",
            self.pore_volumes_done, self.pore_volumes, self.stats.dt
        )
    }
}

/// The breakthrough module's injection for the solver's.
fn injection(i: solute::Injection) -> Injection {
    match i {
        solute::Injection::Step => Injection::Step,
        solute::Injection::Pulse { duration } => Injection::Pulse { duration_s: duration },
    }
}

/// Runs the solute stage `spec` on `sim` (whose flow has settled) along the flow axis `axis`,
/// whose periodic box face is the inlet and the outlet, calling `observe` after every step with
/// the stage's progress, and analyses it. ℓ of the Péclet number is `length_scale`.
pub fn run_solute_stage<const D: usize>(
    sim: &mut Simulation<D>,
    spec: &SoluteSpec,
    axis: usize,
    length_scale: LengthScale,
    mut observe: impl FnMut(&StageProgress<D>) + Send,
) -> Result<SoluteOutcome, SoluteRunError> {
    let length = match &sim.config().domain {
        Some(d) if d.periodic.get(axis).copied().unwrap_or(false) => d.max[axis] - d.min[axis],
        _ => return Err(SoluteRunError::NoInletFace { axis }),
    };
    let n = sim.fluid_len() as f64;
    let u0 = sim.fluid_velocities().iter().map(|v| v[axis]).sum::<f64>() / n.max(1.0);
    let stage = spec.stage(u0, length)?;
    let config = SoluteConfig { axis, ..stage.config.clone() };
    sim.add_solute(config.clone(), |_| 0.0)?;
    let start = sim.time();
    let (steps0, clock) = (sim.steps(), std::time::Instant::now());
    let (mut ut, mut tt, mut diffusive) = (0.0, 0.0, 0u64);
    let stop = StopRule { end_time: Some(start + stage.duration), max_steps: None, steady: None };
    sim.run_observed(stop, |_, st| {
        ut += st.mean_velocity[axis] * st.dt;
        tt += st.dt;
        diffusive += (st.dt_limit == poresph_sph::DtLimit::Diffusive) as u64;
        let done = (st.time - start) / stage.pore_volume_time;
        let pore_volumes = stage.duration / stage.pore_volume_time;
        observe(&StageProgress { stats: st, steps: st.step - steps0, pore_volumes_done: done, pore_volumes });
        ControlFlow::Continue(())
    })?;
    let wall_s = clock.elapsed().as_secs_f64();
    let s = sim.solute().expect("the stage added a solute");
    let curve: Vec<[f64; 2]> = s
        .outlet_samples()
        .iter()
        .filter_map(|o| o.concentration().map(|c| [o.t_mid() - start, c]))
        .filter(|p| p[0] > 0.0)
        .collect();
    let u = if tt > 0.0 { ut / tt } else { u0 };
    let volume = n * sim.config().dx.powi(D as i32);
    let breakthrough = Breakthrough::analyse(BreakthroughInput {
        curve,
        injection: injection(config.injection.unwrap_or(solute::Injection::Step)),
        flow_rate_m3_s: volume * u / length,
        pore_volume_m3: volume,
        length_m: length,
        diffusivity_m2_s: config.diffusivity,
        length_scale,
        implicit_step_s: 0.0,
        relation: DispersionRelation::ClosedVessel,
    })?;
    let c = s.concentrations();
    let c_range =
        [c.iter().copied().fold(f64::INFINITY, f64::min), c.iter().copied().fold(f64::NEG_INFINITY, f64::max)];
    let injected = s.injected();
    let balance_error = (s.inventory() - (injected - s.outflow())).abs() / injected.abs().max(f64::MIN_POSITIVE);
    let times: Vec<f64> = s.paths().iter().filter_map(|p| p.travel_time()).collect();
    let travel_times = TravelTimes::new(s.paths().len(), times);
    let paths = (!s.paths().is_empty()).then(|| paths_polydata(s.paths()));
    let summary = SoluteStageSummary {
        duration_s: stage.duration,
        pore_volumes: stage.duration / stage.pore_volume_time,
        steps: sim.steps() - steps0,
        diffusion_limited_steps: diffusive,
        wall_s,
        c_range,
        balance_error,
    };
    Ok(SoluteOutcome { report: SphSolute { breakthrough, stage: summary, travel_times }, paths })
}

/// The tracers' paths as line segments between consecutive recorded positions (z = 0 in 2-D).
pub fn paths_polydata<const D: usize>(paths: &[solute::TracerPath<D>]) -> PolyData {
    let mut poly = PolyData::default();
    let (mut tracer, mut travel) = (Vec::new(), Vec::new());
    for (k, p) in paths.iter().enumerate() {
        let first = poly.points.len() as u32;
        for (_, x) in &p.points {
            poly.points.push(std::array::from_fn(|i| if i < D { x[i] } else { 0.0 }));
        }
        for j in 1..p.points.len() as u32 {
            poly.lines.push([first + j - 1, first + j]);
            tracer.push(k as f64);
            travel.push(p.travel_time().unwrap_or(f64::NAN));
        }
    }
    poly.cell_data = vec![DataArray::scalar("tracer", tracer), DataArray::scalar("travel_time_s", travel)];
    poly
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn travel_times_summarise_what_arrived() {
        let t = TravelTimes::new(4, vec![3.0, 1.0, 2.0]);
        assert_eq!((t.tracers, t.arrived), (4, 3));
        assert_eq!(t.min_median_max_s, Some([1.0, 2.0, 3.0]));
        assert!((t.mean_s.unwrap() - 2.0).abs() < 1e-15 && (t.std_s.unwrap() - 1.0).abs() < 1e-15);
        assert!(TravelTimes::new(2, vec![]).mean_s.is_none());
    }

    #[test]
    fn stage_progress_says_how_far_and_how_long() {
        let stats = StepStats::<3> {
            step: 1250,
            time: 3.0,
            dt: 2.5e-3,
            dt_limit: poresph_sph::DtLimit::Acoustic,
            kinetic_energy: 0.0,
            mean_velocity: [1.0, 0.0, 0.0],
            max_speed: 1.0,
            max_density_deviation: 0.0,
            max_deviation_particle: 0,
            mach: 0.1,
            density_warning: false,
        };
        let p = StageProgress { stats: &stats, steps: 250, pore_volumes_done: 0.5, pore_volumes: 3.0 };
        assert_eq!(p.expected_steps(), Some(1500));
        assert_eq!(p.to_string(), "solute stage: step 250 of about 1500, 0.50 of 3.00 pore volumes, dt 2.500e-3 s");
        let first = StageProgress { pore_volumes_done: 0.0, steps: 0, ..p };
        assert_eq!(first.expected_steps(), None);
        assert!(first.to_string().starts_with("solute stage: step 0, 0.00 of 3.00"));
    }
}

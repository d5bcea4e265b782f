//! Timed runs of the solute [`cases`](super::cases), each scored against its exact answer:
//! the Gaussian's diffusivity from the growth of its variance, the Ogata–Banks profile by its
//! relative L2 error, the Taylor–Aris D_eff from the growth rate of the plume variance.
//!
//! D_eff (Taylor–Aris) is measured as half the least-squares slope of σ²(t) over the late
//! window [t_fit, t_end] ([`super::cases::Dispersion`]), σ² the central second moment along x
//! of Σ m c ([`crate::solute::plume_moments`]: the cross-section-averaged concentration, about
//! the plume centre followed in the frame moving with it), sampled 200 times per run. The
//! reference takes the run's own mean velocity (the volume-weighted mean over the window), so
//! Pe is the SPH's; a flow error shows up in Pe, not as dispersion error.

use super::cases::{column, dispersion, gaussian, Conduit, SoluteCase, SoluteRun, DIFFUSIVITY};
use super::InletBoundary;
use crate::scene::bench::{least_squares_slope, process_cpu_seconds};
use crate::scene::layout::SceneError;
use crate::{DtLimit, Simulation, StepStats, StopRule};
use poresph_analytic::ade as exact;
use serde::Serialize;
use std::ops::ControlFlow;
use std::time::Instant;

/// One scored run (SI units; times are wall-clock seconds of the time loop).
#[derive(Clone, Debug, Serialize)]
pub struct SoluteBenchRun {
    /// Case name.
    pub case: &'static str,
    /// Spatial dimension.
    pub dimension: usize,
    /// Particles across the case's length ([`SoluteRun::resolution`]).
    pub resolution: usize,
    /// The Péclet number of the run: as asked (Ogata–Banks, Gaussian 0), or from the run's own
    /// mean velocity (Taylor–Aris).
    pub peclet: f64,
    /// What `peclet` is.
    pub peclet_definition: &'static str,
    /// Inlet boundary of the Ogata–Banks runs (`reservoir` or `flux`).
    pub inlet: Option<&'static str>,
    /// Fluid + wall particles.
    pub particles: usize,
    /// Time steps.
    pub steps: u64,
    /// Steps whose dt the diffusive limit set.
    pub diffusion_limited_steps: u64,
    /// Extra diffusion sub-steps (0 when C_d kept every step convex).
    pub diffusion_substeps: u64,
    /// What `value` is: `D_m2_s` (Gaussian, measured diffusivity), `l2_rel` (Ogata–Banks) or
    /// `D_eff_m2_s` (Taylor–Aris).
    pub quantity: &'static str,
    /// The measured value.
    pub value: f64,
    /// The exact value (0 for an L2 error).
    pub reference: f64,
    /// Formula the reference comes from.
    pub reference_source: &'static str,
    /// value/reference − 1, or the L2 error itself.
    pub rel_error: f64,
    /// |inventory − (initial + injected − outflow)| / (initial + injected): solute balance.
    pub solute_balance_error: f64,
    /// Smallest C/C0 seen at the samples.
    pub min_concentration: f64,
    /// Largest C/C0 seen at the samples.
    pub max_concentration: f64,
    /// Wall-clock time of the time loop (s).
    pub wall_s: f64,
    /// CPU time of the process during the time loop (s; Linux only).
    pub cpu_s: Option<f64>,
    /// (fluid + wall particles) × steps / wall_s.
    pub particle_steps_per_s: f64,
    /// Rayon worker threads used.
    pub threads: usize,
}

/// What a timed run measured, before scoring.
struct Timed {
    steps: u64,
    diffusive: u64,
    wall_s: f64,
    cpu_s: Option<f64>,
    lo: f64,
    hi: f64,
}

/// Runs `sim` to `t_end` (s after its current time), calling `sample(sim, step)` after every
/// step, tracking the concentration range at each outlet sample.
fn timed<const D: usize>(
    sim: &mut Simulation<D>,
    t_end: f64,
    mut sample: impl FnMut(&Simulation<D>, &StepStats<D>) + Send,
) -> Result<Timed, SceneError> {
    let stop = StopRule { end_time: Some(sim.time() + t_end), max_steps: None, steady: None };
    let (mut diffusive, mut lo, mut hi) = (0u64, f64::INFINITY, f64::NEG_INFINITY);
    let range = |sim: &Simulation<D>, lo: &mut f64, hi: &mut f64| {
        for &c in sim.solute().map_or(&[][..], |s| s.concentrations()) {
            *lo = lo.min(c);
            *hi = hi.max(c);
        }
    };
    range(sim, &mut lo, &mut hi);
    let (t0, c0) = (Instant::now(), process_cpu_seconds());
    let mut samples = sim.solute().map_or(0, |s| s.outlet_samples().len());
    sim.run_observed(stop, |sim, st| {
        diffusive += (st.dt_limit == DtLimit::Diffusive) as u64;
        let n = sim.solute().map_or(0, |s| s.outlet_samples().len());
        if n != samples {
            samples = n;
            range(sim, &mut lo, &mut hi);
        }
        sample(sim, st);
        ControlFlow::Continue(())
    })?;
    range(sim, &mut lo, &mut hi);
    let wall_s = t0.elapsed().as_secs_f64();
    let cpu_s = c0.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    Ok(Timed { steps: sim.steps(), diffusive, wall_s, cpu_s, lo, hi })
}

/// The solute balance residual of `sim`'s solute started with `initial` (kg × C/C0).
fn balance_error<const D: usize>(sim: &Simulation<D>, initial: f64) -> f64 {
    let s = sim.solute().expect("a solute run");
    let expected = initial + s.injected() - s.outflow();
    (s.inventory() - expected).abs() / (initial + s.injected()).abs().max(f64::MIN_POSITIVE)
}

/// Runs one run of `case` and scores it.
pub fn run_solute_case(case: SoluteCase, run: SoluteRun) -> Result<SoluteBenchRun, SceneError> {
    match (case, run.dimension) {
        (SoluteCase::DiffusionGaussian, 2) => gaussian_run::<2>(run),
        (SoluteCase::DiffusionGaussian, _) => gaussian_run::<3>(run),
        (SoluteCase::OgataBanks, _) => ogata_run(run),
        (SoluteCase::TaylorArisPlates, _) => taylor_run::<2>(case, Conduit::Plates, run),
        (SoluteCase::TaylorArisTube, _) => taylor_run::<3>(case, Conduit::Tube, run),
    }
}

/// Mean variance per axis of the solute about `centre` (m on every axis).
fn variance<const D: usize>(sim: &Simulation<D>, centre: f64) -> f64 {
    (0..D).map(|k| sim.solute_moments(k, centre).map_or(f64::NAN, |m| m.variance)).sum::<f64>() / D as f64
}

/// σ0 = resolution × Δx (Δx = 1 cm), run until the variance has doubled (t_end = σ0²/(2 D_m),
/// σ_end = √2 σ0) in a box of ±4.5 σ_end (C at the box edge e^{−10}, so the periodic images'
/// tails change the variance by ~1e-4 of itself).
fn gaussian_run<const D: usize>(run: SoluteRun) -> Result<SoluteBenchRun, SceneError> {
    let dx = 0.01;
    let sigma0 = run.resolution as f64 * dx;
    let n = (2.0 * 4.5 * 2f64.sqrt() * run.resolution as f64).ceil() as usize;
    let t_end = sigma0 * sigma0 / (2.0 * DIFFUSIVITY);
    let mut sim = gaussian::<D>(n, dx, sigma0, DIFFUSIVITY, t_end / 20.0)?;
    let centre = 0.5 * n as f64 * dx;
    let v0 = variance(&sim, centre);
    let m0 = sim.solute().map_or(0.0, |s| s.inventory());
    let t = timed(&mut sim, t_end, |_, _| {})?;
    let d = (variance(&sim, centre) - v0) / (2.0 * sim.time());
    Ok(SoluteBenchRun {
        case: SoluteCase::DiffusionGaussian.name(),
        dimension: D,
        resolution: run.resolution,
        peclet: 0.0,
        peclet_definition: "no flow",
        inlet: None,
        quantity: "D_m2_s",
        value: d,
        reference: DIFFUSIVITY,
        reference_source: "variance sigma0^2 + 2 D_m t per axis (ground-truth.md 5.3)",
        rel_error: d / DIFFUSIVITY - 1.0,
        solute_balance_error: balance_error(&sim, m0),
        ..blank(&t, &sim)
    })
}

/// The Ogata–Banks column: v = 1 m/s along a 1 m column, compared at v t = L/4 (the exact
/// semi-infinite solution is below 5e-4 at the outlet then, Pe ≥ 10), over the free fluid
/// (beyond the reservoir strip for the first-type inlet, whose downstream edge is x = 0 of
/// the exact solution; from the face for the flux inlet).
fn ogata_run(run: SoluteRun) -> Result<SoluteBenchRun, SceneError> {
    let v = 1.0;
    let t_end = 0.25;
    let inlet = run.inlet.unwrap_or_default();
    let mut sim = column(run.resolution, v, run.peclet, inlet, t_end / 100.0)?;
    let d = v / run.peclet;
    let t = timed(&mut sim, t_end, |_, _| {})?;
    let (x0, source, name) = match inlet {
        InletBoundary::Reservoir => {
            (sim.kernel().support_radius(), "Ogata & Banks 1961 (first-type inlet at the reservoir edge)", "reservoir")
        }
        InletBoundary::Flux => (0.0, "Lindstrom et al. 1967 / van Genuchten & Alves 1982 (flux inlet)", "flux"),
    };
    let s = sim.solute().expect("a solute run");
    let (mut num, mut den) = (0.0, 0.0);
    for (p, &c) in sim.fluid_positions().iter().zip(s.concentrations()) {
        let x = p[0] - x0;
        if x < 0.0 {
            continue;
        }
        let e = match inlet {
            InletBoundary::Reservoir => exact::ogata_banks(x, t_end, v, d),
            InletBoundary::Flux => exact::flux_inlet(x, t_end, v, d),
        };
        num += (c - e).powi(2);
        den += e * e;
    }
    let l2 = (num / den).sqrt();
    Ok(SoluteBenchRun {
        case: SoluteCase::OgataBanks.name(),
        dimension: 2,
        resolution: run.resolution,
        peclet: run.peclet,
        peclet_definition: "v L / D_m, L the column length",
        inlet: Some(name),
        quantity: "l2_rel",
        value: l2,
        reference: 0.0,
        reference_source: source,
        rel_error: l2,
        solute_balance_error: balance_error(&sim, 0.0),
        ..blank(&t, &sim)
    })
}

fn taylor_run<const D: usize>(
    case: SoluteCase,
    conduit: Conduit,
    run: SoluteRun,
) -> Result<SoluteBenchRun, SceneError> {
    let mut set = dispersion::<D>(conduit, run.resolution, run.peclet)?;
    let m0 = set.simulation.solute().map_or(0.0, |s| s.inventory());
    let start = set.simulation.time();
    let mut centre = set.x0;
    let (t_fit, t_end) = (set.t_fit, set.t_end);
    let every = t_end / 200.0;
    let mut next = 0.0;
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let (mut u_sum, mut u_n) = (0.0, 0u64);
    let t = timed(&mut set.simulation, t_end, |sim, st| {
        let age = st.time - start;
        if age >= t_fit * (1.0 - 1e-9) {
            u_sum += st.mean_velocity[0];
            u_n += 1;
        }
        if age >= next * (1.0 - 1e-9) {
            next += every;
            if let Some(m) = sim.solute_moments(0, centre) {
                centre = m.mean;
                if age >= t_fit * (1.0 - 1e-9) {
                    pts.push((age, m.variance));
                }
            }
        }
    })?;
    let slope = least_squares_slope(&pts).unwrap_or(f64::NAN);
    let d_eff = 0.5 * slope;
    let u = u_sum / u_n.max(1) as f64;
    let (reference, source, definition) = match conduit {
        Conduit::Plates => (
            DIFFUSIVITY * exact::taylor_aris_plates(u * set.length / DIFFUSIVITY),
            "Taylor 1953 / Aris 1956: D_m (1 + (2/105) Pe_b^2)",
            "U b / D_m, b the half-gap, U the run's mean velocity",
        ),
        Conduit::Tube => (
            DIFFUSIVITY * exact::taylor_aris_tube(u * set.length / DIFFUSIVITY),
            "Taylor 1953 / Aris 1956: D_m (1 + Pe_a^2 / 48)",
            "U a / D_m, a the radius, U the run's mean velocity",
        ),
    };
    let sim = &set.simulation;
    Ok(SoluteBenchRun {
        case: case.name(),
        dimension: D,
        resolution: run.resolution,
        peclet: u * set.length / DIFFUSIVITY,
        peclet_definition: definition,
        inlet: None,
        quantity: "D_eff_m2_s",
        value: d_eff,
        reference,
        reference_source: source,
        rel_error: d_eff / reference - 1.0,
        solute_balance_error: balance_error(sim, m0),
        ..blank(&t, sim)
    })
}

/// The cost fields of a run of `sim` timed as `t`, the rest to be filled in.
fn blank<const D: usize>(t: &Timed, sim: &Simulation<D>) -> SoluteBenchRun {
    let particles = sim.fluid_len() + sim.wall_positions().map_or(0, |w| w.len());
    SoluteBenchRun {
        case: "",
        dimension: 0,
        resolution: 0,
        peclet: 0.0,
        peclet_definition: "",
        inlet: None,
        particles,
        steps: t.steps,
        diffusion_limited_steps: t.diffusive,
        diffusion_substeps: sim.solute().map_or(0, |s| s.substeps()),
        quantity: "",
        value: f64::NAN,
        reference: f64::NAN,
        reference_source: "",
        rel_error: f64::NAN,
        solute_balance_error: f64::NAN,
        min_concentration: t.lo,
        max_concentration: t.hi,
        wall_s: t.wall_s,
        cpu_s: t.cpu_s,
        particle_steps_per_s: particles as f64 * t.steps as f64 / t.wall_s.max(1e-12),
        threads: rayon::current_num_threads(),
    }
}

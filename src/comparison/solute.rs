//! The solute on one axis of a comparison: a step of tracer through the pore network (the
//! exponential-scheme ADE of `poresph transport`) and through the SPH particles (the solute
//! stage of `poresph sph image`), at the same Péclet number Pe = U ℓ / D_m with ℓ the
//! network's throat spacing, analysed by the same [`crate::breakthrough::Breakthrough`].
//!
//! The network runs at the requested D_m, its pressure drop set for Pe. The SPH run is a
//! similar flow, not the same seconds: a passive solute in a creeping flow depends on Pe alone,
//! and a particle run at the creeping Reynolds number of the permeability runs would need
//! ~10⁶ steps per pore volume. So SPH is driven at the peak Reynolds number
//! [`SoluteParams::sph_reynolds`] (≈ 1: a few 10⁴ steps per pore volume), its mean pore
//! velocity ū measured once the flow is steady, and its D_m set to ū ℓ / Pe. Dimensionless
//! results (t̄ / (V/Q), σ² / (V/Q)², D_L / D_m) compare directly; seconds are each model's own.

use crate::breakthrough::{BreakthroughError, DispersionRelation, Injection, LengthScale};
use crate::hybrid::network_flow::NetworkFlow;
use crate::hybrid::{run_image, ImageRunError, ImageRunParams, Progress};
use crate::report::compare_solute::{SoluteModel, SoluteOnAxis, SphFlowRun};
use crate::report::transport::{network_breakthrough, NETWORK_LENGTH_SCALE};
use crate::sph_io::solute_run::{run_solute_stage, SoluteRunError, StageProgress};
use poresph_network::error::NetworkError;
use poresph_network::grid::{Axis, Grid};
use poresph_network::permeability::FlowParams;
use poresph_network::solve::SolveParams;
use poresph_network::transport::{transport, Drive, TransportParams};
use poresph_sph::solute::SoluteSpec;

/// What `compare --solute D_M --peclet PE` asks for.
#[derive(Clone, Debug)]
pub struct SoluteParams {
    /// Molecular diffusivity D_m of the network run (m²/s), > 0.
    pub diffusivity_m2_s: f64,
    /// Pe = U ℓ / D_m of both runs (ℓ the network's throat spacing), > 0.
    pub peclet: f64,
    /// Peak Reynolds number of the SPH run's driving (default 1).
    pub sph_reynolds: f64,
    /// Length of the SPH solute stage in pore volumes (default 3).
    pub sph_pore_volumes: f64,
}

impl SoluteParams {
    /// D_m and Pe with the SPH settings at their defaults.
    pub fn new(diffusivity_m2_s: f64, peclet: f64) -> Self {
        SoluteParams { diffusivity_m2_s, peclet, sph_reynolds: 1.0, sph_pore_volumes: 3.0 }
    }
}

/// What the solute's SPH run reports as it runs.
pub enum SoluteProgress<'a> {
    /// Its flow run (stages and steps up to the steady flow).
    Flow(Progress<'a>),
    /// Its solute stage.
    Stage(&'a StageProgress<'a, 3>),
}

/// Why the solute could not be compared.
#[derive(Debug, thiserror::Error)]
pub enum SoluteCompareError {
    /// The network's transport failed.
    #[error("network transport")]
    Network(#[from] NetworkError),
    /// A breakthrough could not be analysed.
    #[error("breakthrough")]
    Breakthrough(#[from] BreakthroughError),
    /// The SPH flow run failed.
    #[error("SPH flow for the solute")]
    SphFlow(#[from] ImageRunError),
    /// The SPH solute stage failed.
    #[error("SPH solute stage")]
    SphSolute(#[from] SoluteRunError),
}

/// The solute through `network` (of `pore`, voxel edge `h` m, viscosity `mu` Pa·s) along
/// `axis`, and with `sph` (SPH at its first K) through the particles; `progress` sees the SPH
/// flow's stages and steps, then the solute stage's progress.
pub fn solute_on_axis(
    pore: &Grid<bool>,
    (h, mu): (f64, f64),
    axis: Axis,
    network: &NetworkFlow,
    sph: Option<&ImageRunParams>,
    params: &SoluteParams,
    progress: &mut (dyn FnMut(SoluteProgress) + Send),
) -> Result<SoluteOnAxis, SoluteCompareError> {
    let clock = std::time::Instant::now();
    let flow_params =
        FlowParams { voxel_size_m: h, viscosity_pa_s: mu, model: network.model.clone(), solve: SolveParams::default() };
    let tp = TransportParams { diffusivity_m2_s: params.diffusivity_m2_s, ..Default::default() };
    let run = transport(&network.network, axis, &flow_params, &network.result, Drive::Peclet(params.peclet), &tp)?;
    let ade = run.ade.as_ref().expect("the default transport runs the ADE");
    let setup = (Injection::Step, params.diffusivity_m2_s, DispersionRelation::ClosedVessel);
    let b = network_breakthrough(&run, setup, ade.curve.clone(), ade.time_step_s)?;
    let spacing = run.system.throat_spacing_m;
    let net = SoluteModel { breakthrough: b, wall_s: clock.elapsed().as_secs_f64(), flow: None };
    let sph = match sph {
        Some(base) => Some(sph_solute(pore, h, axis, base, spacing, params, progress)?),
        None => None,
    };
    Ok(SoluteOnAxis { peclet: params.peclet, length_scale_m: spacing, network: net, sph })
}

/// The SPH side: the flow at the solute's Reynolds number, then the stage at D_m = ū ℓ / Pe.
fn sph_solute(
    pore: &Grid<bool>,
    h: f64,
    axis: Axis,
    base: &ImageRunParams,
    spacing: f64,
    params: &SoluteParams,
    progress: &mut (dyn FnMut(SoluteProgress) + Send),
) -> Result<SoluteModel, SoluteCompareError> {
    let clock = std::time::Instant::now();
    let run_params = ImageRunParams { axis, reynolds: params.sph_reynolds, ..base.clone() };
    let mut out = run_image(pore, h, &run_params, &mut |p| progress(SoluteProgress::Flow(p)))?;
    let sim = &mut out.simulation;
    let a = axis.xyz_index();
    let u = sim.fluid_velocities().iter().map(|v| v[a]).sum::<f64>() / (sim.fluid_len().max(1) as f64);
    let spec = SoluteSpec { pore_volumes: params.sph_pore_volumes, ..SoluteSpec::new(u * spacing / params.peclet) };
    let scale = LengthScale { value_m: spacing, definition: NETWORK_LENGTH_SCALE.into() };
    let s = run_solute_stage(sim, &spec, a, scale, |p| progress(SoluteProgress::Stage(p)))?;
    let r = &out.report;
    let flow = SphFlowRun {
        steps: r.steps,
        t_final_s: r.t_final_s,
        wall_s: r.wall_s,
        steady_by: r.steady_by,
        steady_scatter: r.steady_scatter,
        stage_steps: s.report.stage.steps,
    };
    Ok(SoluteModel { breakthrough: s.report.breakthrough, wall_s: clock.elapsed().as_secs_f64(), flow: Some(flow) })
}

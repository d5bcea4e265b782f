//! The lattice Boltzmann solve's entry in a comparison: the image mirrored along the flow axis
//! and made periodic (no buffer), mirror lateral faces, on N³ lattice nodes per voxel for each
//! requested N; the finest level's field, brought back onto one copy of the image's voxels,
//! checks the network throat by throat.

use crate::hybrid::network_flow::NetworkFlow;
use crate::hybrid::scene::mirrored;
use crate::hybrid::throat_check::{check, ThroatCheck};
use crate::report::compare::{HistoryPoint, Level, ModelResult, SizeUnit};
use poresph_lbm::study::{refinement_study, StudyEvent};
use poresph_lbm::{Lateral, LbmError, LbmParams};
use poresph_network::direct_check::coarsened;
use poresph_network::grid::{Axis, Grid};
use poresph_network::weak_flux::pair_fluxes;
use poresph_sph::scene::bench::process_cpu_seconds;
use std::time::Instant;

/// The direct solve of `pore` (voxel edge `h`, m) along `axis` on each of `refine`
/// (strictly increasing) lattices, by [`refinement_study`]; `base` gives τ, tolerance and step
/// limit. `network` is checked against the finest level when given. `progress(n, step, k_m2,
/// change)` at every check.
pub fn lbm_run(
    pore: &Grid<bool>,
    h: f64,
    axis: Axis,
    refine: &[usize],
    base: &LbmParams,
    network: Option<&NetworkFlow>,
    progress: &mut dyn FnMut(usize, usize, f64, f64),
) -> Result<(ModelResult, Option<ThroatCheck>, Vec<HistoryPoint>), LbmError> {
    let image = mirrored(pore, axis);
    let params = LbmParams { buffer: 0, lateral: Lateral::Mirror, field: network.is_some(), ..base.clone() };
    // CPU seconds and k history of each level, from the study's events.
    let (mut clock, mut cpu0) = (Instant::now(), process_cpu_seconds());
    let (mut points, mut history, mut cpu) = (Vec::new(), Vec::new(), Vec::new());
    let mut studies = refinement_study(&image, &[axis], refine, &params, &mut |event| match event {
        StudyEvent::Start { .. } => {
            (clock, cpu0) = (Instant::now(), process_cpu_seconds());
            points.clear();
        }
        StudyEvent::Check { nodes_per_voxel: n, progress: p, .. } => {
            let hl = h / n as f64;
            progress(n, p.step, p.k_voxel2 * hl * hl, p.change);
            points.push(HistoryPoint {
                time_s: clock.elapsed().as_secs_f64(),
                steps: p.step,
                m2: p.k_voxel2 * hl * hl,
            });
        }
        StudyEvent::Done { .. } => {
            cpu.push(cpu0.zip(process_cpu_seconds()).map(|(a, b)| b - a));
            history = std::mem::take(&mut points);
        }
    })?;
    let mut study = studies.pop().expect("one axis asked for");
    let levels = study
        .levels
        .iter()
        .zip(&cpu)
        .map(|(l, &cpu)| {
            let r = &l.result;
            let k = if r.percolating { l.k_voxel2 * h * h } else { 0.0 };
            Level::new(l.nodes_per_voxel, k, l.time_s, cpu, r.fluid_nodes as u64, r.steps as u64, r.converged)
        })
        .collect();
    let mut throats = None;
    if let (Some(net), Some(finest)) = (network, study.levels.last_mut()) {
        let n = finest.nodes_per_voxel;
        if let (Some(v), Some(p)) = (finest.result.field.take(), finest.result.pressure.take()) {
            let (v, p) = one_copy(pore, &image, n, axis, &v, &p);
            let fluxes = pair_fluxes(&net.regions.grid, net.network.pores.len(), &v, axis);
            throats = Some(check(net, axis, fluxes, None, &p));
        }
    }
    Ok((ModelResult::from_levels(SizeUnit::FluidNodes, levels), throats, history))
}

/// The lattice field (per unit driving) of the mirrored image on `n`³ nodes per voxel,
/// averaged onto the mirrored image's voxels and cut to its first copy, the voxels of `pore`.
fn one_copy(
    pore: &Grid<bool>,
    image: &Grid<bool>,
    n: usize,
    axis: Axis,
    velocity: &[[f32; 3]],
    pressure: &[f32],
) -> (Vec<[f32; 3]>, Vec<f32>) {
    let (velocity, pressure) = if n > 1 {
        let s = n as f64;
        let v = coarsened(image.dims(), n, 1.0 / (s * s), |j| velocity[j]);
        let p = coarsened(image.dims(), n, 1.0 / s, |j| [pressure[j]]).into_iter().map(|[p]| p).collect();
        (v, p)
    } else {
        (velocity.to_vec(), pressure.to_vec())
    };
    let d = image.dims();
    let keep = |i: &usize| {
        let (z, y, x) = d.coords(*i);
        [x, y, z][axis.xyz_index()] < pore.dims().extent(axis)
    };
    // The first copy's voxels, in C order of `pore`: along x the rows are cut, along y or z
    // whole rows or slices, so filtering the mirrored image's C order keeps the cropped order.
    let v: Vec<[f32; 3]> = (0..d.len()).filter(keep).map(|i| velocity[i]).collect();
    let p: Vec<f32> = (0..d.len()).filter(keep).map(|i| pressure[i]).collect();
    debug_assert_eq!(v.len(), pore.dims().len());
    (v, p)
}

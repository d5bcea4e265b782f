//! SPH's entry in a comparison: [`crate::hybrid::run_image`] at each requested K (particles per
//! voxel edge), coarsest first; the finest run's throat-by-throat check of the network.

use crate::hybrid::throat_check::ThroatCheck;
use crate::hybrid::{run_image, ImageRunError, ImageRunParams, Progress};
use crate::report::compare::{Level, ModelResult, SizeUnit};
use poresph_network::grid::{Axis, Grid};

/// SPH on `pore` (voxel edge `h`, m) along `axis` at each of `per_voxel` (increasing), with
/// `base` for everything else; `progress` sees every stage and step.
pub fn sph_run(
    pore: &Grid<bool>,
    h: f64,
    axis: Axis,
    per_voxel: &[usize],
    base: &ImageRunParams,
    progress: &mut (dyn FnMut(usize, Progress) + Send),
) -> Result<(ModelResult, Option<ThroatCheck>), ImageRunError> {
    let mut levels = Vec::new();
    let mut check = None;
    for &k in per_voxel {
        let params = ImageRunParams { axis, per_voxel: k, ..base.clone() };
        let out = run_image(pore, h, &params, &mut |p| progress(k, p))?;
        let r = out.report;
        let particles = (r.particles.fluid + r.particles.wall) as u64;
        levels.push(Level::new(k, r.permeability.m2, r.wall_s + r.setup_s, r.cpu_s, particles, r.steps, r.steady));
        check = r.throats;
    }
    Ok((ModelResult::from_levels(SizeUnit::Particles, levels), check))
}

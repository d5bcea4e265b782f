//! Issue 24: the rigid/elastic choice on image runs ([`poresph::hybrid::run_image`]).
//!
//! The image: a square duct 4 × 4 voxels in a 6 × 6 section (the frame, touching the lateral
//! faces), 6 voxels long, with a 2 × 2 × 2 voxel grain floating in its middle; K = 2, voxel
//! 1 µm. Under a 100 Pa drop across the sample a quartz skeleton (E = 94.5 GPa) strains 1e-9
//! and `auto` keeps it rigid with no solid arrays; a clay aggregate (E = 10 MPa) strains 1e-5
//! and `auto` makes it elastic: the frame is clamped behind its skin, the grain floats, and
//! the run stays stable. Forcing elastic on the quartz sub-cycles some 750 solid steps per
//! fluid step and stays stable. With `permeability_check` the run re-measures k against the solid
//! frozen at its reference positions (the rigid scene's k) and at its final ones.

use poresph::hybrid::solid::SolidParams;
use poresph::hybrid::{run_image, ImageRunParams, WallModel};
use poresph_network::grid::{Dims, Grid};
use poresph_sph::solid::{ChoiceReason, ElasticMaterial, ModelRequest, PressureBasis, SolidModel};
use std::sync::Arc;

const H: f64 = 1e-6;

/// The duct with its floating grain, flow along x.
fn duct_with_grain() -> Grid<bool> {
    Grid::from_fn(Dims::new(6, 6, 6).unwrap(), |z, y, x| {
        let duct = (1..5).contains(&z) && (1..5).contains(&y);
        let grain = (2..4).contains(&z) && (2..4).contains(&y) && (2..4).contains(&x);
        duct && !grain
    })
}

fn params(request: ModelRequest, material: ElasticMaterial, density: f64, steps: u64) -> ImageRunParams {
    ImageRunParams {
        pressure_drop: Some(100.0),
        max_steps: steps,
        solid: SolidParams { request, material, density, ..SolidParams::default() },
        ..ImageRunParams::default()
    }
}

/// Per-voxel densities as a CT calibration gives them: 2600 kg/m³ in the floating grain,
/// 1800 kg/m³ in the frame (pore voxels carry the water's, unused).
fn densities(pore: &Grid<bool>) -> Grid<f64> {
    Grid::from_fn(pore.dims(), |z, y, x| {
        let grain = (2..4).contains(&z) && (2..4).contains(&y) && (2..4).contains(&x);
        match (grain, *pore.get(z, y, x)) {
            (true, _) => 2600.0,
            (false, true) => 998.2,
            (false, false) => 1800.0,
        }
    })
}

#[test]
fn quartz_is_rigid_without_solid_arrays_and_clay_elastic_and_stable() {
    let pore = duct_with_grain();
    let quartz = SolidParams::default();
    let out =
        run_image(&pore, H, &params(ModelRequest::Auto, quartz.material, quartz.density, 5), &mut |_| {}).unwrap();
    let s = &out.report.solid;
    assert_eq!((s.choice.model, s.choice.reason), (SolidModel::Rigid, ChoiceReason::StrainBelowTolerance));
    // ε = Δp / E = 100 Pa / 94.5 GPa.
    assert!((s.choice.expected_strain / (100.0 / 94.5e9) - 1.0).abs() < 1e-12);
    assert!(out.simulation.solid().is_none() && s.elastic.is_none(), "rigid: no solid arrays");

    let clay = ElasticMaterial::new(10e6, 0.3).unwrap();
    let mut p = params(ModelRequest::Auto, clay, 2000.0, 60);
    p.solid.density_field = Some(Arc::new(densities(&pore)));
    let out = run_image(&pore, H, &p, &mut |_| {}).unwrap();
    let s = &out.report.solid;
    assert_eq!((s.choice.model, s.choice.reason), (SolidModel::Elastic, ChoiceReason::StrainAboveTolerance));
    let e = s.elastic.as_ref().expect("elastic report");
    let solid = out.simulation.solid().expect("the elastic solid");
    assert_eq!(solid.len(), e.counts.particles);
    // The frame (one grain through the lateral faces) and the floating grain of 8 voxels × 8
    // particles, twice: the run's box is the image and its mirror image along the flow.
    assert_eq!((e.counts.grains, e.counts.floating_grains), (3, 2));
    let floating = e.grains.iter().find(|g| g.clamped_particles == 0).expect("a free grain");
    assert_eq!(floating.particles, 64);
    assert!(e.grains.iter().any(|g| g.clamped_particles > 0), "the frame is held");
    // Masses ρ Δx³ from each particle's voxel (Δx = H / 2), grain by grain.
    let dx3 = (0.5 * H).powi(3);
    for (i, &m) in solid.masses().iter().enumerate() {
        let free = e.grains.iter().any(|g| g.grain == solid.grains()[i] && g.clamped_particles == 0);
        let rho = if free { 2600.0 } else { 1800.0 };
        assert!((m / (rho * dx3) - 1.0).abs() < 1e-12, "particle {i}: {m:e} kg");
    }
    // 120 frame voxels and 8 grain voxels.
    let [lo, mean, hi] = s.density_kg_per_m3;
    assert!(lo == 1800.0 && hi == 2600.0 && (mean - (1800.0 * 120.0 + 2600.0 * 8.0) / 128.0).abs() < 1e-9);
    // Stable: finite, small displacements (a free grain dragged for 60 steps moves well under
    // a voxel), and the fluid's force on the grain points down the flow.
    assert!(e.max_displacement_m.is_finite() && e.max_displacement_m > 0.0 && e.max_displacement_m < 0.1 * H);
    assert!(floating.fluid_force_n.as_ref().unwrap()[0] > 0.0);
    assert!(e.mean_effective_stress_pa.is_some_and(f64::is_finite));
    // The floating grains are free bodies (virial pore pressure); the frame is clamped and runs
    // through the periodic box (wetted-mean pore pressure).
    for g in &e.grains {
        let basis = if g.clamped_particles == 0 { PressureBasis::Virial } else { PressureBasis::WettedMean };
        assert_eq!(g.pressure_basis, Some(basis), "grain {}", g.grain);
    }
    assert!(out.report.max_density_deviation < 0.05);
}

#[test]
fn forcing_elastic_on_quartz_sub_cycles_stably() {
    // c_p = 6.0 km/s at Δx = 0.5 µm: a solid step of 0.5 Δx / c_p = 42 ps against a fluid step
    // of ~30 ns, some 700 sub-steps per fluid step (below the 10 000 budget; beyond it the
    // solid is refused as SolidError::TooManySubsteps, tested in the sph crate).
    let quartz = SolidParams::default();
    let out = run_image(
        &duct_with_grain(),
        H,
        &params(ModelRequest::Elastic, quartz.material, quartz.density, 3),
        &mut |_| {},
    )
    .unwrap();
    let s = &out.report.solid;
    assert_eq!((s.choice.model, s.choice.reason), (SolidModel::Elastic, ChoiceReason::Requested));
    let e = s.elastic.as_ref().unwrap();
    let dt_solid = 0.5 * 0.5 * H / e.wave_speed_m_per_s;
    let expected = (out.report.dt_s / dt_solid).ceil() as u64;
    // The solid's dt also holds |v|max, negligible here; the fluid's dt may adapt by a little.
    let n = e.substeps_per_fluid_step;
    assert!(n > 500 && (n as f64 / expected as f64 - 1.0).abs() < 0.02, "{n} sub-steps, expected {expected}");
    // Under 100 Pa a quartz skeleton moves by ~Δp/E × size = 1e-15 m: far below 1e-3 voxel.
    assert!(e.max_displacement_m.is_finite() && e.max_displacement_m < 1e-3 * H);
}

#[test]
fn permeability_check_freezes_the_solid_at_its_reference_and_final_positions() {
    // Adami walls throughout: the elastic solid's particles are Adami walls in the coupled
    // run, so the frozen runs and the rigid run compare like with like.
    let pore = duct_with_grain();
    let clay = ElasticMaterial::new(10e6, 0.3).unwrap();
    let steps = 60;
    let mut p = params(ModelRequest::Elastic, clay, 2000.0, steps);
    p.walls = WallModel::Adami;
    p.solid.permeability_check = true;
    let out = run_image(&pore, H, &p, &mut |_| {}).unwrap();
    let e = out.report.solid.elastic.as_ref().expect("elastic report");
    let c = e.permeability_change.expect("the check was asked for");
    assert_eq!(c.coupled_m2, out.report.permeability.m2);
    // Frozen at its reference positions the solid is the rigid scene's wall: the same k as the
    // rigid Adami run to round-off (the walls are the same particles in another order, plus
    // the clamp layer one node beyond the fluid's kernel reach, which no fluid particle sees).
    let mut rigid = params(ModelRequest::Rigid, clay, 2000.0, steps);
    rigid.walls = WallModel::Adami;
    let k_rigid = run_image(&pore, H, &rigid, &mut |_| {}).unwrap().report.permeability.m2;
    assert!((c.reference_m2 / k_rigid - 1.0).abs() < 1e-8, "{} against {k_rigid} m²", c.reference_m2);
    // A wall displacement u changes a gap w by at most 2u and a slit's k ∝ w² by at most
    // 6 u / w (w = the duct's 4 voxels); the frozen change must lie within that.
    let bound = 6.0 * e.max_displacement_m / (4.0 * H);
    assert!(c.dk_over_k.abs() <= bound, "Δk/k {:e} beyond {bound:e}", c.dk_over_k);
    assert!(c.deformed_m2 != c.reference_m2, "the final positions differ from the reference");
    assert!(c.uncertainty.is_finite() && c.resolved == (c.dk_over_k.abs() > c.uncertainty));
}

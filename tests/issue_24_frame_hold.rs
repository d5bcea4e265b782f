//! Issue 24: a soft frame that its clamps hold only thinly is held on its symmetry planes and
//! does not creep down the flow ([`poresph_sph::scene::seed_solid`]).
//!
//! The image: a square duct 4 × 4 voxels in a 6 × 6 section (flow along x), 6 voxels long,
//! whose frame is one voxel thick except a corner bump of three voxels along 1 ≤ x < 5; K = 2,
//! voxel 1 µm, the network's creeping-flow driving (Δp 17.8 Pa), E = 5 kPa (strain Δp/E
//! 3.6e-3), ν = 0.3, ρ_s = 2000 kg/m³. Only the bump's core lies L + 1 nodes from the fluid: 20
//! clamps against the frame's mean cross-section normal to the flow of 2112 nodes / 24 = 88.
//! Left to slip on the lateral planes (held there along their normals only) the frame hangs on
//! those 20 nodes and creeps down the flow: 3000 steps do not make the run steady, and its k
//! lies 24 % above the fluid's against the same solid frozen where it ended. Held on its planes
//! the run is steady after some 700 steps and its k agrees with the frozen solid's.

use poresph::hybrid::solid::SolidParams;
use poresph::hybrid::{run_image, ImageRunParams, WallModel};
use poresph_network::grid::{Dims, Grid};
use poresph_sph::solid::{ElasticMaterial, ModelRequest};

const H: f64 = 1e-6;

/// The duct with its corner bump (`true` = pore).
fn bumped_duct() -> Grid<bool> {
    Grid::from_fn(Dims::new(6, 6, 6).unwrap(), |z, y, x| {
        let duct = (1..5).contains(&z) && (1..5).contains(&y);
        let bump = (1..5).contains(&x) && matches!((z, y), (1, 1) | (1, 2) | (2, 1));
        duct && !bump
    })
}

#[test]
fn a_thinly_clamped_soft_frame_is_held_on_its_planes_and_does_not_creep() {
    let p = ImageRunParams {
        max_steps: 3000,
        walls: WallModel::Adami,
        solid: SolidParams {
            request: ModelRequest::Elastic,
            material: ElasticMaterial::new(5e3, 0.3).unwrap(),
            density: 2000.0,
            permeability_check: true,
            ..SolidParams::default()
        },
        ..ImageRunParams::default()
    };
    let out = run_image(&bumped_duct(), H, &p, &mut |_| {}).unwrap();
    let e = out.report.solid.elastic.as_ref().expect("elastic report");
    let c = e.counts;
    // One frame grain of 2112 nodes (the image and its mirror image along the flow): 20 deep
    // clamps and its 1036 nodes on the planes, none left slipping.
    assert_eq!((c.grains, c.particles, c.clamped, c.on_symmetry_plane), (1, 2112, 1056, 0));
    assert!(out.report.steady, "the coupled run settles within {} steps", p.max_steps);
    // Static walls: the coupled run sees the same walls as the fluid run against the solid
    // frozen where it ended. Each run stops when its k is within the steady tolerance 1e-3 of
    // where it is going (extrapolated), so the two agree to 2e-3 (the creeping frame: 0.24).
    let k = e.permeability_change.expect("the check was asked for");
    let gap = (k.coupled_m2 - k.deformed_m2).abs() / k.reference_m2;
    assert!(gap <= 2e-3, "coupled k {:e} against frozen {:e} m²: {gap:e}", k.coupled_m2, k.deformed_m2);
    // The frozen change lies within the first-order bound 6 u / w of a slit of gap w = 4 voxels.
    let bound = 6.0 * e.max_displacement_m / (4.0 * H);
    assert!(k.dk_over_k.abs() <= bound, "Δk/k {:e} beyond {bound:e}", k.dk_over_k);
}

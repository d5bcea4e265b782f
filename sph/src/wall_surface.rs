//! Where the solid surface lies between a fluid particle and a wall particle: the geometry
//! Morris's no-slip mirror needs (Morris, Fox & Zhu 1997 §2.3, eq. 26–27).
//!
//! For a fluid particle i and a wall particle j, the straight segment from i to j enters the
//! solid at a fraction t of its length; along that line i lies t·r from the surface and j
//! (1 − t)·r, so d_j/d_i = (1 − t)/t. For a flat wall this is the ratio of the normal distances;
//! for a staircase of voxels it is taken across the voxel face the pair's own line crosses, so
//! each pair sees the wall where the image has it. The wall particle then takes the velocity
//! −(d_j/d_i)(v_i − u_wall) + u_wall in the pair's viscous term: the linear continuation of the
//! fluid's velocity through zero slip at the surface, second order for a flat wall, where the
//! Shepard extrapolation of Adami 2012 is first order. β = 1 + d_j/d_i is capped at
//! [`BETA_MAX`] for a fluid particle that comes very close to the surface.

/// Largest β = 1 + d_j/d_i. Morris et al. capped it at 1.5 for particles that approach a wall
/// arbitrarily closely; a particle of a lattice seeded half a spacing from the surface has
/// d_j/d_i ≤ 2 layers + ½ over ½ = 5 at the deepest wall layer of a 3-spacing support, so 6
/// keeps the mirror exact there and only caps particles that drift within a tenth of a spacing.
pub const BETA_MAX: f64 = 6.0;

/// The solid surface of a scene, for Morris's mirror.
pub trait WallSurface<const D: usize>: Send + Sync {
    /// The fraction t ∈ (0, 1] of the way from `fluid` to `wall` (m; `wall` as the minimum image
    /// seen from `fluid`) at which the straight segment between them first enters solid; `None`
    /// when the segment stays in fluid (then the pair has no surface between them).
    fn entry(&self, fluid: [f64; D], wall: [f64; D]) -> Option<f64>;
}

/// β = min([`BETA_MAX`], 1 + (1 − t)/t) of a pair whose segment enters solid at `t`; 1 without
/// a surface crossing.
pub fn beta(entry: Option<f64>) -> f64 {
    match entry {
        Some(t) if t > 0.0 => (1.0 + (1.0 - t) / t).min(BETA_MAX),
        Some(_) => BETA_MAX,
        None => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beta_is_the_distance_ratio_plus_one_capped() {
        assert_eq!(beta(None), 1.0);
        assert_eq!(beta(Some(1.0)), 1.0);
        assert!((beta(Some(0.25)) - 4.0).abs() < 1e-12, "d_i = r/4: d_j/d_i = 3");
        assert_eq!(beta(Some(0.01)), BETA_MAX);
        assert_eq!(beta(Some(0.0)), BETA_MAX);
    }
}

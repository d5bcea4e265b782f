//! The steady flow's pressure field put into the particles before the first step, by moving
//! them.
//!
//! The solver's density is a summation over positions (ρ_i = m Σ_j W_ij over the fluid and the
//! fixed wall and mirror particles; p = c² (ρ − ρ0)), so a pressure field lives in the
//! particles' arrangement. Under the body force f (G = ρ0 f) the steady pressure of the
//! mirror-periodic box is p = P + G s, with P the pressure of the same flow driven by a drop
//! G L between isobaric faces ([`super::scene`]). With P from the voxel graph of
//! [`super::initial_field`] (1 at the inlet, 0 at the outlet for a unit drop),
//!
//!   δp = G L [P₁ − (1 − s / L)],
//!
//! zero on both mirror planes and odd across them, so the mirrored copy takes −δp and the mean
//! is 0 (the particles' total mass is fixed). At a fluid particle whose kernel sum holds a
//! fraction φ_i of moving fluid neighbours ([`fluid_fraction`]; the wall and mirror particles do
//! not move), a compression ε of the fluid raises ρ by φ_i ρ0 ε, so the arrangement carries δp
//! with ε = δp / (ρ0 c² φ_i). The particles move by ξ = ∇ψ with −∇²ψ = ε on the fluid cells of
//! the particle lattice (−∇·ξ = ε), ψ = 0 on the mirror planes (where δp is zero), no normal
//! displacement at solid faces and the lateral symmetry planes. ξ is interpolated between the
//! cell centres as the velocity seed is ([`CellVelocities`]: flow-axis component kept, lateral
//! ones reversed in the mirrored copy, the parity of ∇ψ for an odd ψ), so it vanishes on solid
//! faces.
//!
//! A displacement smooth on the lattice puts the smooth part of the steady density into the
//! particles, not its particle-scale part; what that leaves to the run is in
//! `bench/archive/2026-12-24-sph-density-seed.md`.

use super::cell_velocity::CellVelocities;
use super::initial_field::{lattice_solve_params, FaceFluxes, FieldError};
use poresph_network::grid::{Axis, Dims, Grid};
use poresph_network::solve::solve_graph;
use poresph_sph::Kernel;

/// `positions` (m: the fluid particles at the centres of the fluid cells of `lattice`, both
/// copies of the mirrored box) moved so that their summation density with `kernel` carries the
/// pressure of the voxel graph `faces` (solved on `lattice`), with `drop_over_rho_c2` = G L /
/// (ρ0 c²) (module docs).
pub fn seed_positions(
    positions: &[[f64; 3]],
    lattice: &Grid<bool>,
    faces: &FaceFluxes,
    kernel: &Kernel,
    drop_over_rho_c2: f64,
) -> Result<Vec<[f64; 3]>, FieldError> {
    let (axis, dx) = (faces.axis(), faces.cell_edge_m());
    let fraction = fluid_fraction(lattice, axis, kernel, dx);
    let target = pressure_target(lattice.dims(), axis, faces.unit_pressure(), drop_over_rho_c2);
    let xi = displacements(lattice, axis, dx, &target, &fraction)?;
    Ok(positions
        .iter()
        .map(|&p| {
            let d = xi.velocity(lattice, p);
            std::array::from_fn(|k| p[k] + d[k])
        })
        .collect())
}

/// Per cell of `lattice` (the particle lattice: one fluid particle at the centre of every fluid
/// cell of edge `dx` m), the fraction of a full lattice's kernel sum Σ W that its moving fluid
/// neighbours give: cells beyond the flow-axis ends are the mirrored copy (fluid where the
/// reflection is), cells beyond the lateral faces stand for fixed mirror particles and solid
/// cells for fixed wall particles, neither counted. 1 in the bulk; 0 in solid cells.
pub fn fluid_fraction(lattice: &Grid<bool>, axis: Axis, kernel: &Kernel, dx: f64) -> Vec<f64> {
    let dims = lattice.dims();
    let a = axis.xyz_index();
    let extents = [dims.nx as i64, dims.ny as i64, dims.nz as i64];
    let m = (kernel.support_radius() / dx).ceil() as i64;
    let mut offsets = Vec::new();
    for k in -m..=m {
        for j in -m..=m {
            for i in -m..=m {
                let w = kernel.w(((i * i + j * j + k * k) as f64).sqrt() * dx);
                if w > 0.0 {
                    offsets.push(([i, j, k], w));
                }
            }
        }
    }
    let full: f64 = offsets.iter().map(|&(_, w)| w).sum();
    let fluid = lattice.as_slice();
    (0..dims.len())
        .map(|c| {
            if !fluid[c] {
                return 0.0;
            }
            let (z, y, x) = dims.coords(c);
            let at = [x as i64, y as i64, z as i64];
            let sum: f64 = offsets
                .iter()
                .filter_map(|&(o, w)| {
                    let mut n = [0usize; 3];
                    for d in 0..3 {
                        let mut s = at[d] + o[d];
                        let e = extents[d];
                        if d == a {
                            // The mirrored copy continues the axis either way.
                            s = if s < 0 {
                                -1 - s
                            } else if s >= e {
                                2 * e - 1 - s
                            } else {
                                s
                            };
                        } else if s < 0 || s >= e {
                            return None;
                        }
                        n[d] = s as usize;
                    }
                    fluid[dims.index(n[2], n[1], n[0])].then_some(w)
                })
                .sum();
            sum / full
        })
        .collect()
}

/// Per cell of the particle lattice (`dims`, flow along `axis`), the seeded density change
/// δρ/ρ0 = δp/(ρ0 c²) of the module docs, from the voxel graph's unit pressure `unit_pressure`
/// (`None`: no flow, no change) and `drop_over_rho_c2` = G L / (ρ0 c²).
pub fn pressure_target(
    dims: Dims,
    axis: Axis,
    unit_pressure: &[Option<f64>],
    drop_over_rho_c2: f64,
) -> Vec<Option<f64>> {
    let a = axis.xyz_index();
    let n_axis = dims.extent(axis) as f64;
    unit_pressure
        .iter()
        .enumerate()
        .map(|(c, p)| {
            let (z, y, x) = dims.coords(c);
            let s = [x, y, z][a] as f64;
            p.map(|p| drop_over_rho_c2 * (p - (1.0 - (s + 0.5) / n_axis)))
        })
        .collect()
}

/// The largest |δp| / (G L) of the module docs over the cells of `dims` (flow along `axis`)
/// that carry flow, from the voxel graph's unit pressure `unit_pressure`: the fraction of the
/// drop across the image the steady flow holds as pressure differences in the body-force frame
/// (0 in a straight channel, where the graph's pressure falls linearly).
pub fn largest_pressure_deviation(dims: Dims, axis: Axis, unit_pressure: &[Option<f64>]) -> f64 {
    pressure_target(dims, axis, unit_pressure, 1.0).into_iter().flatten().fold(0.0, |m, d| m.max(d.abs()))
}

/// The particles' displacement field (m) on `lattice` (the particle lattice, cell edge `dx` m,
/// flow along `axis`) that raises the density of every cell by `target` (δρ/ρ0; `None`: the
/// cell does not move), given the fluid fractions `fraction` of [`fluid_fraction`].
pub fn displacements(
    lattice: &Grid<bool>,
    axis: Axis,
    dx: f64,
    target: &[Option<f64>],
    fraction: &[f64],
) -> Result<CellVelocities, FieldError> {
    let dims = lattice.dims();
    let a = axis.xyz_index();
    let n_axis = dims.extent(axis);
    let strides = [1, dims.nx, dims.slice_len()];
    let extents = [dims.nx, dims.ny, dims.nz];
    let mut unknown = vec![u32::MAX; dims.len()];
    let mut rhs = Vec::new();
    let mut extra = Vec::new();
    for (c, t) in target.iter().enumerate() {
        let Some(t) = t else { continue };
        let (z, y, x) = dims.coords(c);
        let s = [x, y, z][a];
        unknown[c] = rhs.len() as u32;
        rhs.push(t / fraction[c]);
        // ψ = 0 on a mirror plane half a cell away.
        extra.push(2.0 * (s == 0) as u8 as f64 + 2.0 * (s == n_axis - 1) as u8 as f64);
    }
    let mut edges = Vec::new();
    for c in (0..dims.len()).filter(|&c| unknown[c] != u32::MAX) {
        let (z, y, x) = dims.coords(c);
        let at = [x, y, z];
        for d in 0..3 {
            if at[d] + 1 < extents[d] && unknown[c + strides[d]] != u32::MAX {
                edges.push((unknown[c], unknown[c + strides[d]], 1.0));
            }
        }
    }
    let (psi, _) = solve_graph(rhs.len(), &edges, &extra, &rhs, &lattice_solve_params())?;
    let value = |c: usize| (unknown[c] != u32::MAX).then(|| psi[unknown[c] as usize]);
    let centre = (0..dims.len())
        .map(|c| {
            let Some(own) = value(c) else { return [0.0; 3] };
            let (z, y, x) = dims.coords(c);
            let at = [x, y, z];
            std::array::from_fn(|d| {
                // ∂ψ/∂d on the cell's two faces (cell units); solid and lateral faces: 0.
                let low = match (at[d], d == a) {
                    (0, true) => 2.0 * own,
                    (0, false) => 0.0,
                    _ => value(c - strides[d]).map_or(0.0, |v| own - v),
                };
                let high = match (at[d] + 1 == extents[d], d == a) {
                    (true, true) => -2.0 * own,
                    (true, false) => 0.0,
                    _ => value(c + strides[d]).map_or(0.0, |v| v - own),
                };
                0.5 * (low + high) * dx
            })
        })
        .collect();
    Ok(CellVelocities::new(dims, axis, dx, centre))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hybrid::scene::ImageScene;
    use poresph_network::grid::Dims;
    use poresph_sph::config::{DEFAULT_H_OVER_DX, DEFAULT_KERNEL};
    use poresph_sph::{SimConfig, Simulation, SoundSpeed, WallParticles};

    #[test]
    fn a_straight_channel_has_no_pressure_to_seed() {
        // Under a body force a uniform channel's pressure is uniform: the voxel graph's unit
        // pressure falls linearly, and the target is zero to round-off.
        let dims = Dims::new(5, 5, 6).unwrap();
        let fluid = Grid::from_fn(dims, |z, y, _| (1..4).contains(&z) && (1..4).contains(&y));
        let faces = FaceFluxes::new(&fluid, Axis::X, 1e-6, 1e-12).unwrap();
        let target = pressure_target(dims, Axis::X, faces.unit_pressure(), 1e-3);
        assert_eq!(target.iter().flatten().count(), 3 * 3 * 6);
        assert!(target.iter().flatten().all(|t| t.abs() < 1e-15), "{target:?}");
    }

    #[test]
    fn the_moved_particles_carry_the_target_density() {
        // A slot 4 cells high between solid walls (z) and 4 wide between symmetry planes (y),
        // 20 long (x), K = 1: every particle sees fixed wall or mirror particles. Target
        // δρ/ρ0 = A sin(π (s + ½) / 20), odd across the mirror planes. The solver's summation
        // density of the moved particles must give it, and −A sin in the mirrored copy, better
        // than without the fluid fraction. Measured: worst 15.8 % of A, 39.0 % without the
        // fraction. The remainder was not traced (a candidate: a compression along x moves a
        // particle's density by its neighbours' moment Σ x ∂_x W, whose fluid share next to a
        // wall differs from the share of Σ W the fraction counts). 20 % of A bounds the one, 30 %
        // lies well below the other, so the test fails if the correction is lost.
        let dx = 1e-6;
        let (n, amp) = (20usize, 1e-3);
        let dims = Dims::new(6, 4, n).unwrap();
        let fluid = Grid::from_fn(dims, |z, _, _| (1..5).contains(&z));
        let kernel = Kernel::new(DEFAULT_KERNEL, DEFAULT_H_OVER_DX * dx, 3).unwrap();
        let scene = ImageScene::new(fluid.clone(), dx, Axis::X, 1, kernel.support_radius() / dx).unwrap();
        let fraction = fluid_fraction(&fluid, Axis::X, &kernel, dx);
        let (lo, hi) = fraction.iter().filter(|&&f| f > 0.0).fold((1.0f64, 0.0f64), |(a, b), &f| (a.min(f), b.max(f)));
        assert!(lo > 0.5 && hi < 1.0, "fluid fraction {lo}..{hi}");
        let sine = |x: f64| amp * (std::f64::consts::PI * x / (n as f64 * dx)).sin();
        let target: Vec<Option<f64>> = (0..dims.len())
            .map(|c| {
                let (_, _, x) = dims.coords(c);
                fluid.as_slice()[c].then(|| sine((x as f64 + 0.5) * dx))
            })
            .collect();
        let config = SimConfig {
            density: 1000.0,
            viscosity: 1e-3,
            dx,
            domain: Some(scene.domain.clone()),
            sound_speed: SoundSpeed::Fixed(1.0),
            ..Default::default()
        };
        // The largest error of the moved particles' density against the target, in units of A.
        let worst = |fraction: &[f64]| {
            let xi = displacements(&fluid, Axis::X, dx, &target, fraction).unwrap();
            let moved: Vec<[f64; 3]> = scene
                .seeding
                .fluid
                .iter()
                .map(|&p| {
                    let d = xi.velocity(&fluid, p);
                    std::array::from_fn(|k| p[k] + d[k])
                })
                .collect();
            let walls = scene.seeding.walls.clone().map(|positions| WallParticles {
                positions,
                velocities: None,
                mirror: scene.seeding.wall_mirror.clone(),
            });
            let sim = Simulation::<3>::new(config.clone(), moved, walls).unwrap();
            sim.fluid_positions()
                .iter()
                .zip(sim.fluid_densities())
                .map(|(p, rho)| (rho / 1000.0 - 1.0 - sine(p[0])).abs() / amp)
                .fold(0.0, f64::max)
        };
        let (worst, uncorrected) = (worst(&fraction), worst(&vec![1.0; fraction.len()]));
        eprintln!(
            "fluid fraction {lo:.3}..{hi:.3}; worst error {worst:.4} of A, without the fraction {uncorrected:.4}"
        );
        assert!(worst < 0.2, "worst error {worst} of the amplitude");
        assert!(uncorrected > 0.3, "without the fluid fraction: {uncorrected}");
    }
}

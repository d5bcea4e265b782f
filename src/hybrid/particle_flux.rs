//! The particles' flows between the network's regions, integrated over the steps of the run's
//! second half at the particles' own positions ([`poresph_network::point_flux`]), in the units
//! of [`poresph_network::direct_check`] (per unit driving: mean pressure gradient 1 and μ = 1).
//!
//! Every step adds every particle, as seen in the first copy of the image
//! (`voxel_field::fold`), with its volume m/ρ0 = Δx³: the volume flux is the mass flux
//! over ρ0, so that a pore's balance is the change of its particle content over the span.
//! Both copies of the image fall on one, so each counts half.
//!
//! The span is the second half of the run (the span the steady test's drift judges), not one
//! steady window: a pore's content Σ_i φ(x_i) changes while the particle lattice moves by a
//! fraction of its spacing, by up to a particle's worth, and this averages out only over spans
//! in which the particles travel several spacings (Leopard 20³ crop at K = 1, Re 1: max |ΣQ|
//! 3.5 % of a pore's throughput over 9 steps, 0.43 % over the last 2 049; sitting
//! `2026-12-24-pore-balance-travel`). The report gives the span's steps and the mean travel
//! along the axis in particle spacings ([`FlowSpan`]).
//!
//! Beside the flows, the pores' compression storage over the same span: a pore's particle
//! content (what its balance measures the change of) is its particles' volume Σ V_i,
//! V_i = m/ρ_i, plus its excess Σ (Δx³ − V_i), which grows as the fluid there compresses. The
//! excess's rate per pore ([`SpanFlows::storage`]) is the weakly compressible flow's own
//! ∂ρ/∂t term of the balance; what the balance shows beyond it is the particles' volume
//! moving in or out, which averages out with travel. A particle counts in the pore of the voxel
//! it is in (not φ-weighted: the excess is 1e-3 of a particle, so a particle crossing a voxel
//! face moves it by a thousandth of the crossing).
//!
//! The running sums are checkpointed every `stride` steps; when more than [`KEEP`] + 1
//! checkpoints are held, every other one is dropped and the stride doubles, so memory stays
//! bounded and the span starts within n/[`KEEP`] steps after the run's midpoint n/2.

use super::voxel_field::fold;
use poresph_network::grid::{Axis, Grid};
use poresph_network::point_flux::PointFluxes;
use poresph_network::weak_flux::{PairFluxes, RegionIndicators};
use serde::Serialize;

/// Checkpoints kept after a thinning (twice as many at most before the next).
const KEEP: usize = 64;

/// The span the flows are averaged over.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FlowSpan {
    /// Steps in the span (the run's last steps, from about its midpoint).
    pub steps: u64,
    /// Mean fluid displacement along the flow axis over the span, in particle spacings Δx: the
    /// balance of a pore averages out only when this is several.
    pub travel_spacings: f64,
}

/// The flows over the run's second half, per unit driving.
pub struct SpanFlows {
    /// The flows between regions (voxel³).
    pub fluxes: PairFluxes,
    /// Per network pore (region code − 1): the rate of its compression excess Σ (Δx³ − V_i)
    /// over the span, per unit driving in the flows' units (positive: the pore's fluid
    /// compresses, taking in more than it gives out). None when the span starts at step 0
    /// (no densities there).
    pub storage: Option<Vec<f64>>,
    /// The span.
    pub span: FlowSpan,
}

/// The state of the running sums after `steps` steps.
struct Checkpoint {
    steps: u64,
    /// Simulated time (s).
    time_s: f64,
    /// Σ over steps of the mean fluid velocity along the axis × dt (m).
    travel_m: f64,
    /// [`PointFluxes::sums`] then (empty at step 0).
    sums: Vec<f64>,
    /// Per network pore: Σ (Δx³ − V_i)/h³ over its particles then, both copies counting half
    /// (voxel³); None at step 0.
    excess: Option<Vec<f64>>,
}

/// Running flows of the particles between regions.
pub struct ParticleFluxes {
    points: PointFluxes,
    /// Region code per voxel of the image (0 solid, pores from 1), and the number of pores.
    regions: Grid<u32>,
    pores: usize,
    /// Reference density ρ0 (kg/m³): a particle's volume is Δx³ ρ0/ρ_i.
    rho0: f64,
    /// Flow axis as an x, y, z index.
    axis: usize,
    /// Voxel edge (m) and the image's length along the axis (m).
    h: f64,
    length: f64,
    /// Particle spacing Δx (m).
    dx: f64,
    steps: u64,
    time_s: f64,
    travel_m: f64,
    /// Steps between checkpoints (a power of two).
    stride: u64,
    checkpoints: Vec<Checkpoint>,
}

impl ParticleFluxes {
    /// Empty sums over `regions` (0 solid, `pores` pores numbered from 1) and their
    /// `indicators`, flow along `axis`, voxel edge `h` (m), particle spacing `dx` (m),
    /// reference density `rho0` (kg/m³).
    pub fn new(
        regions: &Grid<u32>,
        pores: usize,
        indicators: &RegionIndicators,
        axis: Axis,
        (h, dx, rho0): (f64, f64, f64),
    ) -> Self {
        ParticleFluxes {
            points: PointFluxes::new(indicators),
            regions: regions.clone(),
            pores,
            rho0,
            axis: axis.xyz_index(),
            h,
            length: regions.dims().extent(axis) as f64 * h,
            dx,
            steps: 0,
            time_s: 0.0,
            travel_m: 0.0,
            stride: 1,
            checkpoints: vec![Checkpoint { steps: 0, time_s: 0.0, travel_m: 0.0, sums: Vec::new(), excess: None }],
        }
    }

    /// Per pore, Σ (Δx³ − V_i)/h³ over the particles in its voxels, both copies counting half.
    fn excess(&self, pos: &[[f64; 3]], rho: &[f64]) -> Vec<f64> {
        let dims = self.regions.dims();
        let ext = [dims.nx, dims.ny, dims.nz];
        let per = 0.5 * (self.dx / self.h).powi(3);
        let mut excess = vec![0.0; self.pores];
        for (x, r) in pos.iter().zip(rho) {
            let (x, _, _) = fold(*x, [0.0; 3], self.axis, self.length);
            let c: [usize; 3] = std::array::from_fn(|d| ((x[d] / self.h).floor().max(0.0) as usize).min(ext[d] - 1));
            let code = self.regions.as_slice()[dims.index(c[2], c[1], c[0])] as usize;
            if let Some(e) = code.checked_sub(1).and_then(|p| excess.get_mut(p)) {
                *e += per * (1.0 - self.rho0 / r);
            }
        }
        excess
    }

    /// Adds one step of length `dt` (s): the particle positions (m), velocities (m/s) and
    /// densities (kg/m³) at its end.
    pub fn add(&mut self, pos: &[[f64; 3]], vel: &[[f64; 3]], rho: &[f64], dt: f64) {
        let (a, len, h) = (self.axis, self.length, self.h);
        // Volume in voxels; both copies of the image count half.
        let weight = 0.5 * self.dx.powi(3) / (h * h * h);
        self.points.add(pos.len(), weight, |i| {
            let (x, u, _) = fold(pos[i], vel[i], a, len);
            (x.map(|c| c / h), u)
        });
        let mean = vel.iter().map(|v| v[a]).sum::<f64>() / vel.len().max(1) as f64;
        self.travel_m += mean * dt;
        self.time_s += dt;
        self.steps += 1;
        if self.steps.is_multiple_of(self.stride) {
            let sums = self.points.sums().to_vec();
            let excess = Some(self.excess(pos, rho));
            let (steps, time_s, travel_m) = (self.steps, self.time_s, self.travel_m);
            self.checkpoints.push(Checkpoint { steps, time_s, travel_m, sums, excess });
            if self.checkpoints.len() > 2 * KEEP + 1 {
                self.stride *= 2;
                let stride = self.stride;
                self.checkpoints.retain(|c| c.steps.is_multiple_of(stride));
            }
        }
    }

    /// The mean flows over the run's second half (from the last checkpoint at or before its
    /// midpoint), per unit driving for viscosity `mu` (Pa·s) and the driving gradient
    /// `gradient` (Pa/m): voxel³; with the pores' storage up to the particles' state `pos` (m),
    /// `rho` (kg/m³) after the last step, and the span. None before any step.
    pub fn fluxes(&self, mu: f64, gradient: f64, pos: &[[f64; 3]], rho: &[f64]) -> Option<SpanFlows> {
        let from = self.checkpoints.iter().rev().find(|c| 2 * c.steps <= self.steps)?;
        let steps = self.steps - from.steps;
        (steps > 0).then(|| {
            // A velocity u (m/s) is u μ / (G h²) per unit driving (voxel²).
            let scale = mu / (gradient * self.h * self.h) / steps as f64;
            let span = FlowSpan { steps, travel_spacings: (self.travel_m - from.travel_m) / self.dx };
            // A volume rate (voxel³ h³ per s) is, per unit driving, that × μ / (G h⁴).
            let per = mu / (gradient * self.h) / (self.time_s - from.time_s);
            let storage = from.excess.as_ref().map(|a| {
                let b = self.excess(pos, rho);
                a.iter().zip(b).map(|(a, b)| (b - a) * per).collect()
            });
            SpanFlows { fluxes: self.points.fluxes_since(&from.sums, scale), storage, span }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use poresph_network::grid::{Dims, Grid};
    use poresph_network::weak_flux::Region;

    const RHO0: f64 = 1000.0;

    /// A straight channel of 1 × 1 voxels, 8 long along x, split into pores 1 and 2 at x = 4
    /// (their bands do not overlap), with particles on a 2³ sub-lattice of every voxel of both
    /// copies of the period (16 voxels) moving at u: the flow through each interface is the
    /// section's, u μ / (G h²) per unit driving, from the mirrored copy as from the first. (The
    /// sub-lattice keeps the points off the voxel centres, where the trilinear indicators have
    /// their kinks and a rounding would move a point into the next cell.)
    #[test]
    fn both_copies_carry_the_section_flux_per_unit_driving() {
        let dims = Dims::new(1, 1, 8).unwrap();
        let regions = Grid::from_fn(dims, |_, _, x| if x < 4 { 1 } else { 2 });
        let indicators = RegionIndicators::new(&regions, 2, Axis::X);
        let (h, u, mu, g) = (2.0e-6, 3.0e-4, 1.0e-3, 50.0);
        let per_unit = u * mu / (g * h * h);
        let c = |j: usize| (j as f64 + 0.5) * 0.5 * h;
        for copies in [&[0usize][..], &[1], &[0, 1]] {
            let mut f = ParticleFluxes::new(&regions, 2, &indicators, Axis::X, (h, 0.5 * h, RHO0));
            let pos: Vec<[f64; 3]> = copies
                .iter()
                .flat_map(|&copy| {
                    (0..16 * 4).map(move |i| [16.0 * copy as f64 * 0.5 * h + c(i % 16), c((i / 16) % 2), c(i / 32)])
                })
                .collect();
            let (vel, rho) = (vec![[u, 0.0, 0.0]; pos.len()], vec![RHO0; pos.len()]);
            f.add(&pos, &vel, &rho, 1.0);
            f.add(&pos, &vel, &rho, 1.0);
            let SpanFlows { fluxes: q, span, .. } = f.fluxes(mu, g, &pos, &rho).unwrap();
            assert_eq!(span.steps, 1, "the second half of two steps");
            // One copy alone carries half the flow: the other copy's particles are missing.
            let expected = 0.5 * copies.len() as f64 * per_unit;
            let (p1, p2) = (Region::Pore(1), Region::Pore(2));
            for (got, name) in [
                (q.flow(Region::Inlet, p1), "inlet"),
                (q.flow(p1, p2), "1 → 2"),
                (q.flow(p2, Region::Outlet), "outlet"),
            ] {
                assert!((got / expected - 1.0).abs() < 1e-12, "copies {copies:?}, {name}: {got} against {expected}");
            }
        }
    }

    /// The flows and travel are averaged over the run's second half: with the velocity growing
    /// step by step, the reported flow is the mean of the span's steps exactly (not of the whole
    /// run), and the span starts at most n/64 steps after the midpoint, through the thinning of
    /// the checkpoints (1 000 steps: strides 1 → 16).
    #[test]
    fn the_flows_are_the_mean_over_the_second_half() {
        let dims = Dims::new(1, 1, 8).unwrap();
        let regions = Grid::from_fn(dims, |_, _, x| if x < 4 { 1 } else { 2 });
        let indicators = RegionIndicators::new(&regions, 2, Axis::X);
        let (h, u, mu, g, dt) = (2.0e-6, 3.0e-4, 1.0e-3, 50.0, 1.0e-7);
        let c = |j: usize| (j as f64 + 0.5) * 0.5 * h;
        let pos: Vec<[f64; 3]> = (0..2 * 16 * 4).map(|i| [c(i % 32), c((i / 32) % 2), c(i / 64)]).collect();
        let mut f = ParticleFluxes::new(&regions, 2, &indicators, Axis::X, (h, 0.5 * h, RHO0));
        let n = 1000u64;
        let speed = |step: u64| u * (1.0 + step as f64);
        let rho = vec![RHO0; pos.len()];
        for step in 1..=n {
            f.add(&pos, &vec![[speed(step), 0.0, 0.0]; pos.len()], &rho, dt);
        }
        let SpanFlows { fluxes: q, span, .. } = f.fluxes(mu, g, &pos, &rho).unwrap();
        assert!(span.steps >= n / 2 && span.steps <= n / 2 + n / KEEP as u64, "span {} of {n} steps", span.steps);
        let first = n - span.steps + 1;
        let mean = (first..=n).map(speed).sum::<f64>() / span.steps as f64;
        let expected = mean * mu / (g * h * h);
        let got = q.flow(Region::Pore(1), Region::Pore(2));
        assert!((got / expected - 1.0).abs() < 1e-12, "flow {got} against the span's mean {expected}");
        let travel = (first..=n).map(|s| speed(s) * dt).sum::<f64>() / (0.5 * h);
        assert!(
            (span.travel_spacings / travel - 1.0).abs() < 1e-12,
            "travel {} against {travel}",
            span.travel_spacings
        );
    }

    /// The storage is the rate of the pores' compression excess over the span, per unit
    /// driving. Particles at rest on the channel's sub-lattice (both copies), pore 1's density
    /// rising linearly by ε ρ0 per step of dt, pore 2's fixed: pore 1 stores
    /// d/dt Σ (Δx³ − V_i) = its volume × ε / dt to first order in ε (the exact change of
    /// Σ (1 − 1/(1 + ε s)) over the span is computed here, so the check is to rounding, 1e-9),
    /// pore 2 nothing; and a one-step run has no storage (its span starts at step 0).
    #[test]
    fn the_storage_is_the_rate_of_the_compression_excess() {
        let dims = Dims::new(1, 1, 8).unwrap();
        let regions = Grid::from_fn(dims, |_, _, x| if x < 4 { 1 } else { 2 });
        let indicators = RegionIndicators::new(&regions, 2, Axis::X);
        let (h, mu, g, dt, eps) = (2.0e-6, 1.0e-3, 50.0, 1.0e-7, 1.0e-5);
        let c = |j: usize| (j as f64 + 0.5) * 0.5 * h;
        let pos: Vec<[f64; 3]> = (0..2 * 16 * 4).map(|i| [c(i % 32), c((i / 32) % 2), c(i / 64)]).collect();
        let in_first = |x: [f64; 3]| x[0] < 4.0 * h || x[0] > 12.0 * h;
        let rho_at = |step: u64| -> Vec<f64> {
            pos.iter().map(|&x| if in_first(x) { RHO0 * (1.0 + eps * step as f64) } else { RHO0 }).collect()
        };
        let vel = vec![[0.0; 3]; pos.len()];
        let mut f = ParticleFluxes::new(&regions, 2, &indicators, Axis::X, (h, 0.5 * h, RHO0));
        f.add(&pos, &vel, &rho_at(1), dt);
        assert!(f.fluxes(mu, g, &pos, &rho_at(1)).unwrap().storage.is_none(), "a span from step 0");
        let n = 100u64;
        for step in 2..=n {
            f.add(&pos, &vel, &rho_at(step), dt);
        }
        let flows = f.fluxes(mu, g, &pos, &rho_at(n)).unwrap();
        let storage = flows.storage.unwrap();
        let first = n - flows.span.steps;
        // Pore 1 holds 4 voxels per copy, 8 particles each; both copies count half.
        let excess = |s: u64| 4.0 * 8.0 * (0.5f64).powi(3) * (1.0 - 1.0 / (1.0 + eps * s as f64));
        let expected = (excess(n) - excess(first)) * h * h * h / (flows.span.steps as f64 * dt) * mu / (g * h.powi(4));
        assert!((storage[0] / expected - 1.0).abs() < 1e-9, "pore 1 stores {} against {expected}", storage[0]);
        assert_eq!(storage[1], 0.0, "pore 2 keeps its density");
    }
}

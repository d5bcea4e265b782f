//! Which pore voxels of an image become fluid particles for a flow along one axis.
//!
//! The pore phase is labelled with 26-connectivity (as `poresph pores`); a component that
//! touches both faces normal to the flow axis carries the flow and is kept. A component that
//! touches some face but does not span the flow axis (a dead end for this flow, including a
//! component that percolates along another axis only) holds stagnant fluid: dropped by default,
//! kept with [`DeadEnds::Keep`]. A component that touches no face (a closed pore) is always
//! dropped. Dropped pore voxels count as solid; floating grains of the solid phase stay solid.

use poresph_network::classify::{classify, ComponentClass};
use poresph_network::grid::{Axis, Grid};
use poresph_network::labeling::{label, Connectivity};
use serde::Serialize;

/// What to do with pore components that touch a face but do not span the flow axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum DeadEnds {
    /// Leave them out (solid for the particle run).
    #[default]
    Drop,
    /// Keep them as stagnant fluid.
    Keep,
}

/// Pore voxels by the rule that decided them (voxel counts).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct FluidCounts {
    /// Pore voxels of the image (crop).
    pub pore_voxels: u64,
    /// Kept as fluid.
    pub fluid_voxels: u64,
    /// Dropped: in components touching no face (closed pores).
    pub dropped_isolated: u64,
    /// Dropped: in components touching a face without spanning the flow axis (dead ends);
    /// 0 with [`DeadEnds::Keep`].
    pub dropped_dead_end: u64,
    /// Kept dead-end voxels (stagnant fluid; 0 with [`DeadEnds::Drop`]).
    pub kept_dead_end: u64,
}

/// The fluid voxels of an image for flow along an axis.
#[derive(Clone, Debug)]
pub struct FluidSelection {
    /// `true` where a voxel is fluid.
    pub fluid: Grid<bool>,
    /// How the pore voxels were decided.
    pub counts: FluidCounts,
}

/// Selects the fluid voxels of `pore` (`true` = pore) for flow along `axis`.
pub fn select_fluid(pore: &Grid<bool>, axis: Axis, dead_ends: DeadEnds) -> FluidSelection {
    let labels = label(pore, Connectivity::TwentySix);
    let classes = classify(&labels, Connectivity::TwentySix);
    // Per component id (1-based): Some(true) spans the axis, Some(false) dead end, None closed.
    let decision: Vec<Option<bool>> = std::iter::once(None)
        .chain(classes.components.iter().map(|c| match c.class() {
            ComponentClass::Isolated => None,
            _ => Some(c.faces.spans(axis)),
        }))
        .collect();
    let mut counts =
        FluidCounts { pore_voxels: 0, fluid_voxels: 0, dropped_isolated: 0, dropped_dead_end: 0, kept_dead_end: 0 };
    let fluid = labels
        .grid
        .map(|&id| id != 0 && decision[id as usize].is_some_and(|spans| spans || dead_ends == DeadEnds::Keep));
    for c in &classes.components {
        counts.pore_voxels += c.voxels;
        match decision[c.id as usize] {
            None => counts.dropped_isolated += c.voxels,
            Some(true) => counts.fluid_voxels += c.voxels,
            Some(false) if dead_ends == DeadEnds::Keep => {
                counts.fluid_voxels += c.voxels;
                counts.kept_dead_end += c.voxels;
            }
            Some(false) => counts.dropped_dead_end += c.voxels,
        }
    }
    FluidSelection { fluid, counts }
}

#[cfg(test)]
mod tests {
    use super::*;
    use poresph_network::grid::Dims;

    #[test]
    fn keeps_what_spans_the_axis_and_counts_the_rest() {
        // 5 x 5 x 8 (z, y, x): a channel along x at (z, y) = (1, 1), a dead end from the x− face
        // at (3, 3) for 3 voxels, and a closed pore at (3, 1, 4).
        let dims = Dims::new(5, 5, 8).unwrap();
        let pore =
            Grid::from_fn(dims, |z, y, x| (z == 1 && y == 1) || (z == 3 && y == 3 && x < 3) || (z, y, x) == (3, 1, 4));
        let s = select_fluid(&pore, Axis::X, DeadEnds::Drop);
        assert_eq!(
            s.counts,
            FluidCounts {
                pore_voxels: 12,
                fluid_voxels: 8,
                dropped_isolated: 1,
                dropped_dead_end: 3,
                kept_dead_end: 0
            }
        );
        assert!(*s.fluid.get(1, 1, 7) && !*s.fluid.get(3, 3, 0) && !*s.fluid.get(3, 1, 4));
        let k = select_fluid(&pore, Axis::X, DeadEnds::Keep);
        assert_eq!((k.counts.fluid_voxels, k.counts.kept_dead_end, k.counts.dropped_dead_end), (11, 3, 0));
        assert!(*k.fluid.get(3, 3, 0));
        // Along y nothing spans: the channel is a dead end too.
        let y = select_fluid(&pore, Axis::Y, DeadEnds::Drop);
        assert_eq!((y.counts.fluid_voxels, y.counts.dropped_dead_end), (0, 11));
    }
}

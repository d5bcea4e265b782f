//! Classification of labeled components by the image faces they touch.
//!
//! Input: [`Labels`] of one phase, or the same as x-runs ([`RunLabels`], no voxel grid).
//! Output: per component its voxel count, bounding box and the
//! faces touched, and per phase the totals of each class:
//! - **percolating along an axis**: touches both faces normal to that axis (a component may
//!   percolate along several axes);
//! - **blind**: touches at least one face but spans no axis (dead-end pore);
//! - **isolated**: touches no face (closed pore; for the solid phase, a floating grain).
//!
//! Volumes are in voxels and fractions of the whole image (solid included), so the pore-phase
//! fractions are porosities. The statistics are exact integer counts and min/max, computed in
//! parallel over z-slabs and merged in slab order, so they do not depend on the thread count.

use crate::grid::{Axis, Dims};
use crate::labeling::{Connectivity, Labels, RunLabels};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;

/// The six image faces as bits: `x−`, `x+`, `y−`, `y+`, `z−`, `z+` (bit 0 … bit 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
#[serde(transparent)]
pub struct Faces(pub u8);

impl Faces {
    /// Bit of the low (index 0) face normal to `axis`.
    pub fn low(axis: Axis) -> u8 {
        1 << (2 * axis.xyz_index())
    }

    /// Bit of the high (index n−1) face normal to `axis`.
    pub fn high(axis: Axis) -> u8 {
        1 << (2 * axis.xyz_index() + 1)
    }

    /// Touches both faces normal to `axis`.
    pub fn spans(self, axis: Axis) -> bool {
        let both = Faces::low(axis) | Faces::high(axis);
        self.0 & both == both
    }

    /// Touches no face.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

/// Inclusive voxel bounding box, `[z, y, x]` order like [`Dims`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct BoundingBox {
    /// Smallest `[z, y, x]` of the component.
    pub min: [u32; 3],
    /// Largest `[z, y, x]` of the component.
    pub max: [u32; 3],
}

/// The class of one component.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ComponentClass {
    /// Spans at least one axis.
    Percolating,
    /// Touches a face, spans no axis.
    Blind,
    /// Touches no face.
    Isolated,
}

/// Statistics of one component.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Component {
    /// Label id in 1..=count.
    pub id: u32,
    /// Number of voxels.
    pub voxels: u64,
    /// Inclusive bounding box.
    pub bbox: BoundingBox,
    /// Faces touched.
    pub faces: Faces,
}

impl Component {
    /// Percolating, blind or isolated.
    pub fn class(&self) -> ComponentClass {
        if self.faces.is_empty() {
            ComponentClass::Isolated
        } else if Axis::ALL.iter().any(|&a| self.faces.spans(a)) {
            ComponentClass::Percolating
        } else {
            ComponentClass::Blind
        }
    }
}

/// Count, voxels and volume fraction of a set of components.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize)]
pub struct ClassTotals {
    /// Number of components.
    pub components: u64,
    /// Their voxels.
    pub voxels: u64,
    /// Their voxels divided by the image voxel count (in [0, 1]).
    pub fraction: f64,
}

impl ClassTotals {
    fn add(&mut self, c: &Component) {
        self.components += 1;
        self.voxels += c.voxels;
    }

    fn finish(mut self, image_voxels: usize) -> Self {
        self.fraction = self.voxels as f64 / image_voxels as f64;
        self
    }
}

/// Classification of one phase.
#[derive(Clone, Debug, Serialize)]
pub struct Classification {
    /// Image shape.
    pub dims: Dims,
    /// Connectivity used by the labeling.
    pub connectivity: Connectivity,
    /// All components of the phase together (fraction = porosity for the pore phase).
    pub phase: ClassTotals,
    /// Components spanning each axis, `[x, y, z]`.
    pub percolating: [ClassTotals; 3],
    /// Components spanning at least one axis.
    pub percolating_any: ClassTotals,
    /// Touching a face but spanning no axis.
    pub blind: ClassTotals,
    /// Touching no face.
    pub isolated: ClassTotals,
    /// Every component, in id order.
    pub components: Vec<Component>,
}

impl Classification {
    /// Totals of the components percolating along `axis`.
    pub fn percolating_along(&self, axis: Axis) -> &ClassTotals {
        &self.percolating[axis.xyz_index()]
    }
}

/// Measures and classifies every component of `labels`.
pub fn classify(labels: &Labels, connectivity: Connectivity) -> Classification {
    let grid = &labels.grid;
    let nx = grid.dims().nx;
    let data = grid.as_slice();
    let components = measure(grid.dims(), labels.count, |r, add| {
        let row = &data[r * nx..(r + 1) * nx];
        let mut x0 = 0usize;
        while x0 < row.len() {
            let id = row[x0];
            let x1 = x0 + run_length(&row[x0..], id) - 1;
            if id != 0 {
                add(x0 as u32, x1 as u32, id);
            }
            x0 = x1 + 1;
        }
    });
    summarize(grid.dims(), connectivity, components)
}

/// [`classify`] of labels kept as x-runs ([`label_runs`](crate::labeling::label_runs)): the
/// same result, read from the runs instead of a label volume.
pub fn classify_runs(labels: &RunLabels, connectivity: Connectivity) -> Classification {
    let components = measure(labels.dims(), labels.count, |r, add| {
        for (x0, x1, id) in labels.row(r) {
            add(x0 as u32, x1 as u32, id);
        }
    });
    summarize(labels.dims(), connectivity, components)
}

/// The per-phase totals of `components`.
fn summarize(dims: Dims, connectivity: Connectivity, components: Vec<Component>) -> Classification {
    let mut phase = ClassTotals::default();
    let mut percolating = [ClassTotals::default(); 3];
    let (mut any, mut blind, mut isolated) = (ClassTotals::default(), ClassTotals::default(), ClassTotals::default());
    for c in &components {
        phase.add(c);
        for axis in Axis::ALL {
            if c.faces.spans(axis) {
                percolating[axis.xyz_index()].add(c);
            }
        }
        match c.class() {
            ComponentClass::Percolating => any.add(c),
            ComponentClass::Blind => blind.add(c),
            ComponentClass::Isolated => isolated.add(c),
        }
    }
    let n = dims.len();
    Classification {
        dims,
        connectivity,
        phase: phase.finish(n),
        percolating: percolating.map(|t| t.finish(n)),
        percolating_any: any.finish(n),
        blind: blind.finish(n),
        isolated: isolated.finish(n),
        components,
    }
}

/// Running count and bounding box of one component.
#[derive(Clone, Copy, Debug)]
struct Acc {
    voxels: u64,
    min: [u32; 3],
    max: [u32; 3],
}

impl Acc {
    const EMPTY: Acc = Acc { voxels: 0, min: [u32::MAX; 3], max: [0; 3] };

    /// Adds the x-run `x0..=x1` of row `(z, y)`.
    #[inline]
    fn add_run(&mut self, z: u32, y: u32, x0: u32, x1: u32) {
        self.voxels += (x1 - x0 + 1) as u64;
        self.min = [self.min[0].min(z), self.min[1].min(y), self.min[2].min(x0)];
        self.max = [self.max[0].max(z), self.max[1].max(y), self.max[2].max(x1)];
    }

    fn merge(&mut self, o: &Acc) {
        self.voxels += o.voxels;
        for k in 0..3 {
            self.min[k] = self.min[k].min(o.min[k]);
            self.max[k] = self.max[k].max(o.max[k]);
        }
    }
}

/// Voxel count and bounding box of every component of `count`, in id order, from
/// `row_runs(r, add)`, which calls `add(x0, x1, id)` for each run `x0..=x1` of component `id`
/// in row `r = z · ny + y`, in increasing x.
///
/// Parallel over z-slabs. Because ids follow the C order of first voxels, the ids that first
/// appear in slab `s` form the range `(M_{s−1}, M_s]` (`M_s` = largest id in slabs `0..=s`) and
/// go into a dense array; ids from earlier slabs must cross the slab's first plane, so there are
/// at most `ny · nx` of them, kept in a small map. Memory ≈ 28 bytes per component.
fn measure(dims: Dims, count: u32, row_runs: impl Fn(usize, &mut dyn FnMut(u32, u32, u32)) + Sync) -> Vec<Component> {
    let nslabs = (2 * rayon::current_num_threads()).min(dims.nz).max(1);
    let bounds: Vec<(usize, usize)> = (0..nslabs).map(|s| (s * dims.nz / nslabs, (s + 1) * dims.nz / nslabs)).collect();
    let rows =
        |z0: usize, z1: usize| (z0 * dims.ny..z1 * dims.ny).map(|r| (r, (r / dims.ny) as u32, (r % dims.ny) as u32));
    let slab_max: Vec<u32> = bounds
        .par_iter()
        .map(|&(z0, z1)| {
            let mut max = 0u32;
            for (r, _, _) in rows(z0, z1) {
                row_runs(r, &mut |_, _, id| max = max.max(id));
            }
            max
        })
        .collect();
    let mut first_new = Vec::with_capacity(nslabs);
    let mut running = 0u32;
    for &m in &slab_max {
        first_new.push(running);
        running = running.max(m);
    }
    let parts: Vec<(Vec<Acc>, HashMap<u32, Acc>)> = bounds
        .par_iter()
        .enumerate()
        .map(|(s, &(z0, z1))| {
            let old_max = first_new[s];
            let mut dense = vec![Acc::EMPTY; (slab_max[s].max(old_max) - old_max) as usize];
            let mut old: HashMap<u32, Acc> = HashMap::new();
            for (r, z, y) in rows(z0, z1) {
                row_runs(r, &mut |x0, x1, id| {
                    let acc = if id > old_max {
                        &mut dense[(id - old_max - 1) as usize]
                    } else {
                        old.entry(id).or_insert(Acc::EMPTY)
                    };
                    acc.add_run(z, y, x0, x1);
                });
            }
            (dense, old)
        })
        .collect();
    let mut all: Vec<Acc> = Vec::with_capacity(count as usize);
    for (dense, _) in &parts {
        all.extend_from_slice(dense);
    }
    all.resize(count as usize, Acc::EMPTY);
    for (_, old) in &parts {
        for (&id, acc) in old {
            all[id as usize - 1].merge(acc);
        }
    }
    let hi = [dims.nz as u32 - 1, dims.ny as u32 - 1, dims.nx as u32 - 1];
    all.iter()
        .enumerate()
        .map(|(i, a)| {
            let mut faces = 0u8;
            for axis in Axis::ALL {
                let k = axis.dims_index();
                if a.voxels > 0 && a.min[k] == 0 {
                    faces |= Faces::low(axis);
                }
                if a.voxels > 0 && a.max[k] == hi[k] {
                    faces |= Faces::high(axis);
                }
            }
            Component {
                id: i as u32 + 1,
                voxels: a.voxels,
                bbox: BoundingBox { min: a.min, max: a.max },
                faces: Faces(faces),
            }
        })
        .collect()
}

/// Length of the leading run of `id` in `s` (≥ 1 when `s[0] == id`); compares 8 labels at a
/// time (one SIMD compare) through long runs.
#[inline]
fn run_length(s: &[u32], id: u32) -> usize {
    let same = [id; 8];
    let mut n = 0;
    for c in s.chunks_exact(8) {
        if c != same {
            break;
        }
        n += 8;
    }
    n + s[n..].iter().position(|&v| v != id).unwrap_or(s.len() - n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::labeling::label;

    fn classify_mask(dims: Dims, f: impl FnMut(usize, usize, usize) -> bool) -> Classification {
        let mask = Grid::from_fn(dims, f);
        classify(&label(&mask, Connectivity::TwentySix), Connectivity::TwentySix)
    }

    #[test]
    fn enclosed_cavity_is_isolated() {
        let dims = Dims::new(9, 9, 9).unwrap();
        let c = classify_mask(dims, |z, y, x| (3..6).contains(&z) && (3..6).contains(&y) && (3..6).contains(&x));
        assert_eq!(c.components.len(), 1);
        assert_eq!(c.components[0].class(), ComponentClass::Isolated);
        assert_eq!(c.components[0].bbox, BoundingBox { min: [3, 3, 3], max: [5, 5, 5] });
        assert_eq!(c.isolated, ClassTotals { components: 1, voxels: 27, fraction: 27.0 / 729.0 });
        assert_eq!(c.blind.components, 0);
        assert_eq!(c.percolating_any.components, 0);
    }

    #[test]
    fn dead_end_is_blind() {
        // A channel from the x− face that stops halfway.
        let dims = Dims::new(7, 7, 12).unwrap();
        let c = classify_mask(dims, |z, y, x| z == 3 && y == 3 && x < 6);
        assert_eq!(c.components.len(), 1);
        assert_eq!(c.components[0].faces, Faces(Faces::low(Axis::X)));
        assert_eq!(c.components[0].class(), ComponentClass::Blind);
        assert_eq!(c.blind.voxels, 6);
        assert!(c.percolating.iter().all(|t| t.components == 0));
    }

    #[test]
    fn straight_tube_percolates_along_its_axis_only() {
        // A 3×3 tube along y, away from the x and z faces.
        let dims = Dims::new(8, 10, 8).unwrap();
        let c = classify_mask(dims, |z, _, x| (2..5).contains(&z) && (3..6).contains(&x));
        assert_eq!(c.components.len(), 1);
        assert_eq!(c.components[0].class(), ComponentClass::Percolating);
        assert_eq!(c.percolating_along(Axis::Y).voxels, 90);
        assert_eq!(c.percolating_along(Axis::X).components, 0);
        assert_eq!(c.percolating_along(Axis::Z).components, 0);
        assert_eq!(c.percolating_any.fraction, 90.0 / 640.0);
    }

    #[test]
    fn mixed_classes_sum_to_the_phase() {
        // Tube along z at one corner, a blind stub on the y+ face, a closed cavity; many slabs.
        let dims = Dims::new(40, 12, 12).unwrap();
        let c = classify_mask(dims, |z, y, x| {
            (x < 2 && y < 2)
                || (z == 20 && x == 6 && y >= 8)
                || ((10..12).contains(&z) && (5..7).contains(&y) && (5..7).contains(&x))
        });
        let counts = [c.percolating_any.components, c.blind.components, c.isolated.components];
        assert_eq!(counts, [1, 1, 1]);
        assert_eq!(c.percolating_along(Axis::Z).voxels, 160);
        assert_eq!(c.blind.voxels, 4);
        assert_eq!(c.isolated.voxels, 8);
        assert_eq!(c.phase.voxels, 172);
    }

    #[test]
    fn empty_phase_gives_zero_totals() {
        let dims = Dims::new(4, 4, 4).unwrap();
        let c = classify_mask(dims, |_, _, _| false);
        assert!(c.components.is_empty());
        assert_eq!(c.phase.fraction, 0.0);
        assert_eq!(c.isolated.fraction, 0.0);
    }
}

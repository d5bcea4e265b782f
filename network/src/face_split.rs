//! Pores that conduct only where flow can pass: every watershed region is cut into its parts in
//! different face-connected (6-connected) components of the pore space.
//!
//! The watershed floods 26-connected pore voxels, as the labeling does, so a region can hold
//! voxels that touch the rest of it only at an edge or a corner. Stokes flow in the voxelised
//! pore space crosses voxel faces only (the open area across an edge or a corner is zero), so
//! such a region would carry flow between parts that no flow joins: a checkerboard of pore
//! voxels is one 26-connected component, one region that touches all six faces, and a network
//! built on it percolates while the image's permeability is zero. After the split no pore
//! spans two 6-connected components, so the network percolates along an axis only where the
//! pore space does through faces (throats are face interfaces already).
//!
//! The piece holding the region's deepest voxel (largest distance to solid, the lowest index
//! on ties: the centre of its inscribed sphere) keeps the region's id; every other piece becomes
//! a new region, numbered `count + 1, …` in the order of (region, component), so the result
//! does not depend on the thread count, and an image without edge- or corner-only contacts
//! keeps its regions exactly. (A piece is the region's voxels in one 6-connected component;
//! it may reach its other voxels through neighbouring regions only, which flow also does.)

use crate::grid::Grid;
use crate::labeling::RunLabels;
use crate::watershed::Regions;
use rayon::prelude::*;

/// `regions` of a mask with every region split along the mask's 6-connected components,
/// `faces` = [`label_runs`](crate::labeling::label_runs)`(mask, Connectivity::Six)` (x-runs, not a second voxel grid
/// beside the regions; they need the mask only, so the pipeline labels them beside the flood);
/// `dt` is the distance map the regions were flooded on (see the module docs).
pub fn split_face_disconnected(mut regions: Regions, faces: &RunLabels, dt: &Grid<f32>) -> Regions {
    assert_eq!(faces.dims(), regions.grid.dims(), "components of the regions' image");
    let main = deepest_voxel_component(&regions, dt, faces);
    let d = faces.dims();
    let (nx, ny) = (d.nx, d.ny);
    let reg = regions.grid.as_slice();
    let mut pieces: Vec<(u32, u32)> = (0..d.nz)
        .into_par_iter()
        .flat_map_iter(|z| {
            let mut v = Vec::new();
            for r in z * ny..(z + 1) * ny {
                faces.for_each_voxel_of_row(r, |i, c| {
                    let g = reg[i];
                    if g > 0 && c != main[g as usize] {
                        v.push((g, c));
                    }
                });
            }
            v.sort_unstable();
            v.dedup();
            v
        })
        .collect();
    if pieces.is_empty() {
        return regions;
    }
    pieces.par_sort_unstable();
    pieces.dedup();
    let first_new = regions.count + 1;
    regions.grid.as_mut_slice().par_chunks_mut(nx).enumerate().for_each(|(r, row)| {
        faces.for_each_voxel_of_row(r, |i, c| {
            let g = &mut row[i - r * nx];
            if *g > 0 && c != main[*g as usize] {
                let k = pieces
                    .binary_search(&(*g, c))
                    .expect("every (region, component) piece off the main one was collected above");
                *g = first_new + k as u32;
            }
        });
    });
    regions.count += pieces.len() as u32;
    regions
}

/// Per region id (index 0 unused): the 6-connected component of its deepest voxel.
fn deepest_voxel_component(regions: &Regions, dt: &Grid<f32>, faces: &RunLabels) -> Vec<u32> {
    let n = regions.count as usize + 1;
    let dtv = dt.as_slice();
    // (depth, index) per region; deeper wins, then the lower index.
    let better = |a: (f32, usize), b: (f32, usize)| b.0 > a.0 || (b.0 == a.0 && b.1 < a.1);
    let none = (f32::NEG_INFINITY, usize::MAX);
    let deepest = regions
        .grid
        .as_slice()
        .par_iter()
        .enumerate()
        .fold(
            || vec![none; n],
            |mut acc, (i, &r)| {
                if r > 0 && better(acc[r as usize], (dtv[i], i)) {
                    acc[r as usize] = (dtv[i], i);
                }
                acc
            },
        )
        .reduce(
            || vec![none; n],
            |mut a, b| {
                for (x, y) in a.iter_mut().zip(b) {
                    if better(*x, y) {
                        *x = y;
                    }
                }
                a
            },
        );
    deepest.iter().map(|&(_, i)| if i == usize::MAX { 0 } else { faces.id_at(i) }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Dims;
    use crate::labeling::{label_runs, Connectivity};

    fn regions_of(grid: Grid<u32>) -> Regions {
        let count = grid.as_slice().iter().copied().max().unwrap_or(0);
        Regions { grid, count }
    }

    #[test]
    fn a_region_joined_only_at_an_edge_is_split_and_the_deeper_piece_keeps_its_id() {
        // Region 1: a 3 × 3 × 3 block (deepest voxel at its centre) and one voxel touching the
        // block only along an edge; region 2 elsewhere, face-connected to nothing.
        let d = Dims::new(5, 5, 7).unwrap();
        let inside = |z: usize, y: usize, x: usize| (1..4).contains(&z) && (1..4).contains(&y) && (1..4).contains(&x);
        let mask = Grid::from_fn(d, |z, y, x| inside(z, y, x) || (z, y, x) == (2, 4, 4) || (z, y, x) == (2, 2, 6));
        let grid = Grid::from_fn(d, |z, y, x| {
            if (z, y, x) == (2, 2, 6) {
                2
            } else if *mask.get(z, y, x) {
                1
            } else {
                0
            }
        });
        let dt = Grid::from_fn(d, |z, y, x| {
            if (z, y, x) == (2, 2, 2) {
                2.0
            } else if *mask.get(z, y, x) {
                1.0
            } else {
                0.0
            }
        });
        let split = split_face_disconnected(regions_of(grid), &label_runs(&mask, Connectivity::Six), &dt);
        assert_eq!(split.count, 3);
        assert_eq!(*split.grid.get(2, 2, 2), 1, "the block holds the deepest voxel");
        assert_eq!(*split.grid.get(2, 4, 4), 3, "the edge-joined voxel is a new region");
        assert_eq!(*split.grid.get(2, 2, 6), 2);
    }

    #[test]
    fn face_connected_regions_are_left_exactly_as_they_were() {
        let d = Dims::new(4, 6, 6).unwrap();
        let mask = Grid::from_fn(d, |_, y, x| y != 2 || x == 3);
        let grid = Grid::from_fn(d, |_, y, x| {
            if !(y != 2 || x == 3) {
                0
            } else if y < 2 {
                1
            } else {
                2
            }
        });
        let dt = mask.map(|&p| if p { 1.0 } else { 0.0 });
        let before = grid.clone();
        let split = split_face_disconnected(regions_of(grid), &label_runs(&mask, Connectivity::Six), &dt);
        assert_eq!(split.count, 2);
        assert_eq!(split.grid.as_slice(), before.as_slice());
    }
}

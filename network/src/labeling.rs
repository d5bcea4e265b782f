//! Connected-component labeling of a binary phase with 6, 18 or 26 connectivity.
//!
//! Output labels are compact `u32`: 0 = not in the phase, 1..=count = component id, numbered
//! in order of each component's first voxel in C order (so the result does not depend on the
//! thread count).

use crate::grid::{Dims, Grid};
use serde::{Deserialize, Serialize};

/// Voxel neighbourhood: faces (6), faces + edges (18), faces + edges + corners (26).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Connectivity {
    /// Face neighbours only.
    Six,
    /// Face and edge neighbours.
    Eighteen,
    /// Face, edge and corner neighbours (default: the pore graph of the seed method).
    #[default]
    TwentySix,
}

impl Connectivity {
    /// Builds from 6, 18 or 26.
    pub fn from_count(n: u32) -> Option<Self> {
        match n {
            6 => Some(Connectivity::Six),
            18 => Some(Connectivity::Eighteen),
            26 => Some(Connectivity::TwentySix),
            _ => None,
        }
    }

    /// 6, 18 or 26.
    pub fn count(self) -> u32 {
        match self {
            Connectivity::Six => 6,
            Connectivity::Eighteen => 18,
            Connectivity::TwentySix => 26,
        }
    }

    /// Neighbour offsets `(dz, dy, dx)` of this connectivity.
    pub fn offsets(self) -> Vec<(i32, i32, i32)> {
        let mut out = Vec::with_capacity(26);
        for dz in -1i32..=1 {
            for dy in -1i32..=1 {
                for dx in -1i32..=1 {
                    let manhattan = dz.abs() + dy.abs() + dx.abs();
                    let keep = match self {
                        Connectivity::Six => manhattan == 1,
                        Connectivity::Eighteen => manhattan == 1 || manhattan == 2,
                        Connectivity::TwentySix => manhattan >= 1,
                    };
                    if keep {
                        out.push((dz, dy, dx));
                    }
                }
            }
        }
        out
    }
}

/// Component labels of one phase. Invariant: every label in `grid` is ≤ `count`.
#[derive(Clone, Debug)]
pub struct Labels {
    /// 0 outside the phase, else the component id in 1..=count.
    pub grid: Grid<u32>,
    /// Number of components.
    pub count: u32,
}

/// Labels the `true` voxels of `mask`.
///
/// Reference implementation: breadth-first flood fill, O(N · connectivity). The fast parallel
/// labeling replaces the body, not the contract.
pub fn label(mask: &Grid<bool>, connectivity: Connectivity) -> Labels {
    let dims: Dims = mask.dims();
    let offsets = connectivity.offsets();
    let m = mask.as_slice();
    let mut labels = vec![0u32; dims.len()];
    let mut count = 0u32;
    let mut queue = Vec::new();
    for start in 0..dims.len() {
        if !m[start] || labels[start] != 0 {
            continue;
        }
        count += 1;
        labels[start] = count;
        queue.clear();
        queue.push(start);
        while let Some(i) = queue.pop() {
            let (z, y, x) = dims.coords(i);
            for &(dz, dy, dx) in &offsets {
                let (nz, ny, nx) = (z as i64 + dz as i64, y as i64 + dy as i64, x as i64 + dx as i64);
                if nz < 0 || ny < 0 || nx < 0 || nz >= dims.nz as i64 || ny >= dims.ny as i64 || nx >= dims.nx as i64 {
                    continue;
                }
                let j = dims.index(nz as usize, ny as usize, nx as usize);
                if m[j] && labels[j] == 0 {
                    labels[j] = count;
                    queue.push(j);
                }
            }
        }
    }
    Labels { grid: Grid::from_vec(dims, labels).expect("length matches dims"), count }
}

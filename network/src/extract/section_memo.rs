//! Refined section solves remembered across the solves that share a
//! [`SectionWorkspaces`](super::SectionWorkspaces): one memo per worker thread, beside its
//! leaf memo ([`super::leaf_memo`]).
//!
//! The value of one refined solve (∫ w dA at m × m fine cells per voxel, see
//! [`super::section`]) is a function of m and of the voxel section up to translation: its
//! cells on their bounding rectangle, each cell's wall edges, and whether the section is
//! walled all round. That is the key; an equal key gets the value the solve computes, to the
//! bit, whichever solve computed it first. Small sections repeat across an image: on blobs
//! 128³ (one thread) 12 % of the refined solves (11 % of their fine cells) are served here,
//! on blobs 256³ 6 %.

use std::collections::HashMap;

/// Bytes of keys and values one memo remembers, at most (a key is about one byte per voxel
/// of the section's bounding rectangle); the sections that repeat come early in any image.
const BUDGET_BYTES: usize = 8 << 20;

/// The remembered values, by key, and the key of the section at hand.
#[derive(Default)]
pub(super) struct SectionMemo {
    /// A fast fixed-seed hash: the keys are our own bytes (see [`super::leaf_memo`]).
    values: HashMap<Box<[u8]>, f64, foldhash::fast::FixedState>,
    bytes: usize,
    key: Vec<u8>,
}

impl SectionMemo {
    /// Makes the key of a solve at refinement `m` of a section on an `nu` × `nv` voxel
    /// rectangle (`walled`: walled all round), with `cells` one code per voxel of the
    /// rectangle row by row (0: not in the section).
    pub fn set_key(&mut self, m: usize, walled: bool, (nu, nv): (usize, usize), cells: impl Iterator<Item = u8>) {
        let key = &mut self.key;
        key.clear();
        key.extend_from_slice(&(m as u32).to_le_bytes());
        key.push(walled as u8);
        key.extend_from_slice(&(nu as u32).to_le_bytes());
        key.extend_from_slice(&(nv as u32).to_le_bytes());
        key.extend(cells);
    }

    /// The value remembered for the key last set.
    pub fn get(&self) -> Option<f64> {
        self.values.get(self.key.as_slice()).copied()
    }

    /// Remembers `value` for the key last set, while there is room.
    pub fn insert(&mut self, value: f64) {
        let bytes = self.key.len() + 8;
        if self.bytes + bytes <= BUDGET_BYTES {
            self.bytes += bytes;
            self.values.insert(self.key.as_slice().into(), value);
        }
    }

    /// The remembered values, to tamper with in tests.
    #[cfg(test)]
    pub fn values_mut(&mut self) -> impl Iterator<Item = &mut f64> {
        self.values.values_mut()
    }
}

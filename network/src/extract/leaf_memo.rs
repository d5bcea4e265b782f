//! Leaf eliminations of the section solve ([`super::section_solve`]), remembered across the
//! solves that share a [`SectionWorkspaces`]: one memo per worker thread, owned by the caller
//! (the pipeline makes one for the extraction and the layer stage together).
//!
//! A leaf of the dissection tree eliminates its own cells from a front that holds only them
//! and its boundary: what it hands its parent (the Schur complement on the boundary, the
//! boundary's right-hand side and Σ y² of its own cells) is a function of the leaf's local
//! problem alone: its rectangle, the diagonal of A on each of its cells (0 = absent) and its
//! boundary cells' positions in front order. The couplings are all −1 between present
//! neighbours and the right-hand side is 1 on every own cell, so these determine the front.
//! Most leaves of a section repeat a few such problems (the fully interior blocks above
//! all: on blobs 256³, 518 052 leaves hold 43 179 distinct problems, the 1000 most frequent of
//! them 76 % of the leaves), so the update is computed once and copied after. The values are
//! those the elimination computes, bit for bit, whichever solve computed them first.

use super::section_solve::SolveSpace;
use std::collections::HashMap;
use std::sync::{Mutex, PoisonError};

/// Bytes of updates (values and keys) one memo remembers, at most: 8 MiB holds about 5000
/// leaf problems (a leaf with 16 boundary cells hands over 136 + 16 values). The frequent problems
/// come early in any solve, so they are the ones kept. On blobs 256³ (one thread) the memo
/// serves 86 % of the leaves at 4 MiB, 94 % at 16 MiB and 96 % (every repeat) at 64 MiB.
const BUDGET_BYTES: usize = 8 << 20;

/// What a leaf hands its parent: the Schur complement on its boundary (lower triangle packed
/// by columns), the boundary's right-hand side, and Σ y² over its own cells.
pub(super) struct LeafUpdate {
    pub schur: Box<[f64]>,
    pub rhs: Box<[f64]>,
    pub sum: f64,
}

/// The remembered updates, their index by leaf problem, and the key of the leaf at hand.
#[derive(Default)]
pub(super) struct LeafMemo {
    /// Keyed by a fast fixed-seed hash: the keys are our own bytes, so hash flooding is no
    /// concern, and SipHash over them cost more than the lookups it serves.
    index: HashMap<Box<[u8]>, u32, foldhash::fast::FixedState>,
    /// In the order remembered; an index, once given out, names its update for good (nothing
    /// is removed), so an elimination may hold it instead of a copy of the values.
    updates: Vec<LeafUpdate>,
    bytes: usize,
    key: Vec<u8>,
}

/// Workspaces of the section solves: one leaf memo and one section memo
/// ([`super::section_memo`]) per worker thread of the rayon pool it was made in (and one for
/// callers outside a pool), each at most 8 MiB once full. Pass the
/// same value to every solve that should share the remembered leaves
/// ([`Section::stokes_conductance_in`](super::section::Section::stokes_conductance_in) and
/// the other `_in` methods, [`extract_with`](super::extract_with),
/// [`add_layer_resistances`](super::add_layer_resistances)); the values do not depend on it
/// (a remembered update or value equals the fresh computation to the bit), only the time does.
pub struct SectionWorkspaces {
    slots: Box<[Mutex<SolveSpace>]>,
}

impl SectionWorkspaces {
    /// Empty memos, one per thread of the current rayon pool plus one.
    pub fn new() -> Self {
        SectionWorkspaces { slots: (0..=rayon::current_num_threads()).map(|_| Mutex::default()).collect() }
    }

    /// Runs `f` with the calling thread's memo and buffers. A thread of another pool than the one this
    /// was made in may share a slot with another thread; it then waits for it, nothing else.
    pub(super) fn with<R>(&self, f: impl FnOnce(&mut SolveSpace) -> R) -> R {
        let slot = rayon::current_thread_index().map_or(0, |i| i + 1) % self.slots.len();
        // A panic inside an elimination leaves a memo whose entries are all complete (and
        // buffers the next solve resets).
        f(&mut self.slots[slot].lock().unwrap_or_else(PoisonError::into_inner))
    }
}

impl Default for SectionWorkspaces {
    fn default() -> Self {
        Self::new()
    }
}

impl LeafMemo {
    /// Makes the key of a leaf: its rectangle's `rows` × `cols`, the diagonal of each of its
    /// cells row by row (`diag`), and its boundary cells' positions relative to the
    /// rectangle's first cell, in front order. False (no key) when a diagonal is not an
    /// integer in 0…255, as the sections' always are (1 per neighbour, 2 per wall edge), or a
    /// side of the rectangle is 2¹⁴ cells or longer.
    ///
    /// A boundary cell lies just outside one side of the rectangle, beside a cell inside (never
    /// at a corner): it is keyed as two bytes, its side (2 bits) and its offset along that side
    /// (14 bits), which given `rows` and `cols` name one position each.
    pub(super) fn set_key(
        &mut self,
        rows: usize,
        cols: usize,
        diag: impl Iterator<Item = f64>,
        boundary: impl Iterator<Item = (isize, isize)>,
    ) -> bool {
        if rows >= 1 << 14 || cols >= 1 << 14 {
            return false;
        }
        let key = &mut self.key;
        key.clear();
        key.extend_from_slice(&(rows as u32).to_le_bytes());
        key.extend_from_slice(&(cols as u32).to_le_bytes());
        for d in diag {
            // `as u8` saturates (NaN to 0): the round trip is exact only for 0, 1, …, 255.
            let byte = d as u8;
            if f64::from(byte) != d {
                return false;
            }
            key.push(byte);
        }
        for (du, dv) in boundary {
            let (side, offset) = match (du, dv) {
                (..0, _) => (0, dv),
                (_, ..0) => (1, du),
                _ if du >= rows as isize => (2, dv),
                _ => (3, du),
            };
            debug_assert!((0..1 << 14).contains(&offset), "a boundary cell is beside a side: ({du}, {dv})");
            key.extend_from_slice(&((offset as u16) << 2 | side).to_le_bytes());
        }
        true
    }

    /// The index of the update remembered for the key last set ([`LeafMemo::update`]).
    pub(super) fn get(&self) -> Option<u32> {
        self.index.get(self.key.as_slice()).copied()
    }

    /// The update of index `i` from [`LeafMemo::get`].
    pub(super) fn update(&self, i: u32) -> &LeafUpdate {
        &self.updates[i as usize]
    }

    /// The remembered updates, to tamper with in tests.
    #[cfg(test)]
    pub(super) fn updates_mut(&mut self) -> impl Iterator<Item = &mut LeafUpdate> {
        self.updates.iter_mut()
    }

    /// Remembers `update` for the key last set, while there is room.
    pub(super) fn insert(&mut self, update: LeafUpdate) {
        let bytes = self.key.len() + 8 * (update.schur.len() + update.rhs.len() + 1);
        if self.bytes + bytes <= BUDGET_BYTES {
            self.bytes += bytes;
            self.index.insert(self.key.as_slice().into(), self.updates.len() as u32);
            self.updates.push(update);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_cells_on_different_sides_or_offsets_get_different_keys() {
        // A 3 × 4 leaf: one boundary cell at offset 1 beside each side, then at offset 2
        // beside the first; every key distinct, and the same cell gives the same key.
        let key = |cell: (isize, isize)| {
            let mut memo = LeafMemo::default();
            assert!(memo.set_key(3, 4, [4.0; 12].into_iter(), [cell].into_iter()));
            memo.key
        };
        let cells = [(-1, 1), (1, -1), (3, 1), (1, 4), (-1, 2)];
        let keys: Vec<Vec<u8>> = cells.iter().map(|&c| key(c)).collect();
        for (i, a) in keys.iter().enumerate() {
            assert!(keys[i + 1..].iter().all(|b| b != a), "{:?} shares its key", cells[i]);
        }
        assert_eq!(key((3, 1)), key((3, 1)));
        // No key for a diagonal that is no byte, or a side too long for the offsets.
        let mut memo = LeafMemo::default();
        assert!(!memo.set_key(1, 1, [2.5].into_iter(), std::iter::empty()));
        assert!(!memo.set_key(1 << 14, 1, std::iter::empty(), std::iter::empty()));
    }
}

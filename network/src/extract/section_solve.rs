//! Exact quadratic form 1ᵀ A⁻¹ 1 of the 5-point operator on a refined section, by a
//! multifrontal Cholesky in geometric nested-dissection order that keeps no factor.
//!
//! Input: a [`FineGrid`], the refined section on its bounding rectangle with the diagonal of
//! A per fine cell; every two 4-adjacent cells of the section are coupled by −1. Output:
//! 1ᵀ A⁻¹ 1, from which the section's ∫ w dA follows (see [`super::section`]).
//!
//! For SPD A = L Lᵀ, bᵀ A⁻¹ b = ‖L⁻¹ b‖²: the forward substitution alone gives the value, so
//! no factor is stored and no back substitution is run. The result is exact up to round-off
//! (no tolerance, no iteration count).
//!
//! Order (George 1973, "Nested dissection of a regular finite element mesh"): a rectangle,
//! shrunk to the bounding box of its cells, is split along its longer side at the middle line;
//! the two halves are eliminated first (recursively), the line last: no 5-point coupling
//! crosses it, so it separates them. Each node of that tree eliminates its own cells (its
//! separator line, or every cell of a leaf of at most [`LEAF`] cells) from a dense frontal
//! matrix over its own cells and its *boundary*, the cells just outside its rectangle that
//! touch a cell inside (they lie on ancestors' separators, or the rectangle is the root and
//! has none). The front is assembled from A's rows of the own cells plus the children's Schur
//! complements (extend-add); after the partial Cholesky of the own cells, the Schur
//! complement on the boundary and the updated right-hand side go to the parent (Duff & Reid
//! 1983, the multifrontal method). A grid of n cells costs O(n^1.5) flops, with no symbolic
//! analysis, sorting or sparse-matrix assembly, which dominated a general sparse Cholesky on
//! these small systems (n ≈ 10²…10⁴).

use std::mem::MaybeUninit;

use faer::dyn_stack::MemStack;
use faer::linalg::cholesky::llt;
use faer::linalg::matmul::triangular::{matmul, BlockStructure};
use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::prelude::{Reborrow, ReborrowMut};
use faer::{Accum, MatMut, Par};

use super::leaf_memo::{LeafMemo, LeafUpdate};

/// Largest number of cells a node eliminates without splitting further: a leaf's front is
/// dense, so small leaves keep its zeros few, large ones its nodes few. With the blocked
/// kernel ([`blocked_partial_cholesky`]) 16 is 5–10 % faster than 8 on square grids of 16² … 64²
/// cells, and 32 slower than both.
const LEAF: usize = 16;

/// Position marker of a cell that is not in the current front.
const NONE: u32 = u32::MAX;

/// Columns a block of the blocked partial Cholesky holds ([`blocked_partial_cholesky`]).
const BLOCK: usize = 4;

/// Own cells from which a front is eliminated by faer's dense kernels rather than the blocked
/// loop ([`partial_cholesky`]). Timed on this project's EPYC guest (AVX2, FMA), dense random
/// SPD fronts of n = 2…4 × own cells: at 16 own cells faer is as fast as the loop at
/// n = 2 × own and 15–25 % faster at n = 3–4 × own, at 12 it loses at n = 2 × own, at 8 and
/// below it loses at every n (its per-call set-up); from 32 on it is 1.6–1.9 × faster.
const DENSE_FROM: usize = 16;

/// The refined section on its bounding rectangle, row-major (`u * nv + v`).
pub(super) struct FineGrid {
    /// Rows of the rectangle (fine cells along u).
    pub nu: usize,
    /// Columns of the rectangle (fine cells along v).
    pub nv: usize,
    /// Diagonal of A per cell; `0.0` marks a cell outside the section. (A cell of the section
    /// has a nonzero diagonal unless it has no neighbour and no wall, a wall-free piece that
    /// [`super::section`] never solves.)
    pub diag: Vec<f64>,
}

impl FineGrid {
    /// 1ᵀ A⁻¹ 1 for the operator described in the module docs, reading and filling the memo
    /// of `space` ([`super::leaf_memo`]) and reusing its buffers. Requires A to be SPD, which
    /// holds when every 4-connected piece of the section has a Dirichlet (wall) edge.
    pub fn quadratic_form_of_ones(&self, space: &mut SolveSpace) -> f64 {
        debug_assert_eq!(self.diag.len(), self.nu * self.nv);
        let b = &mut space.buffers;
        b.pos.clear();
        b.pos.resize(self.diag.len(), NONE);
        b.depth.clear();
        b.depth.resize(self.diag.len(), 0);
        // Left empty by a finished solve, but not by one that panicked.
        b.pending.clear();
        b.pending_idx.clear();
        b.pending_schur.clear();
        b.pending_rhs.clear();
        let mut f = Frontal { grid: self, memo: &mut space.memo, b, sum: 0.0 };
        f.node(Rect { u0: 0, u1: self.nu, v0: 0, v1: self.nv }, 0);
        debug_assert!(f.b.pending.iter().all(|&(nb, _)| nb == 0), "the root has no boundary");
        f.sum
    }

    fn present(&self, u: usize, v: usize) -> bool {
        self.diag[u * self.nv + v] != 0.0
    }
}

/// A half-open rectangle `[u0, u1) × [v0, v1)` of the fine grid.
#[derive(Clone, Copy)]
struct Rect {
    u0: usize,
    u1: usize,
    v0: usize,
    v1: usize,
}

/// Elimination state: the grid, the memo, the running Σ y² and the buffers.
struct Frontal<'g> {
    grid: &'g FineGrid,
    /// Leaf updates remembered from earlier leaves ([`super::leaf_memo`]).
    memo: &'g mut LeafMemo,
    b: &'g mut Buffers,
    /// Σ y² over the cells eliminated so far.
    sum: f64,
}

/// The buffers of an elimination, kept from solve to solve by the caller ([`SolveSpace`]):
/// what they hold at the start of a solve is never read (each solve sizes and fills them).
/// Nodes finish in post-order, so the updates a node hands its parent (the Schur complement
/// on its boundary cells, its lower triangle packed by columns, and the boundary part of the
/// partially forward-substituted right-hand side) are kept on stacks: a parent pops its
/// children's, which are on top. A leaf served by the memo pushes its boundary cells and the
/// index of its remembered update, not a copy of the values. Everything else is scratch of
/// the node being eliminated, reused from node to node.
#[derive(Default)]
pub(super) struct Buffers {
    /// Position of each grid cell in the current front; [`NONE`] for cells outside it.
    pos: Vec<u32>,
    /// Depth in the dissection tree of the node that eliminates each separator cell (set
    /// when the node splits, before its children run; the root is 0).
    depth: Vec<u32>,
    /// Cells of the current front: own cells first, then boundary cells.
    idx: Vec<u32>,
    /// The current front, n × n column-major (only the lower triangle is kept), and its
    /// right-hand side.
    front: Vec<f64>,
    rhs: Vec<f64>,
    /// Front positions of a child's boundary cells during its extend-add.
    at: Vec<usize>,
    /// Boundary sizes of the pending updates, each with the memo index of its values if they
    /// are remembered ([`LeafMemo::update`]), and their cells, and the Schur complements and
    /// right-hand sides of those not remembered, stacked in that order.
    pending: Vec<(usize, Option<u32>)>,
    pending_idx: Vec<u32>,
    pending_schur: Vec<f64>,
    pending_rhs: Vec<f64>,
    /// faer's scratch for a dense own block's Cholesky ([`dense_partial_cholesky`]).
    scratch: Vec<MaybeUninit<u8>>,
}

/// What one thread's section solves reuse: the remembered leaves and whole refined solves
/// ([`super::section_memo`]), the elimination's buffers and a grid's diagonal.
#[derive(Default)]
pub(super) struct SolveSpace {
    pub memo: LeafMemo,
    pub sections: super::section_memo::SectionMemo,
    buffers: Buffers,
    diag: Vec<f64>,
}

impl SolveSpace {
    /// An `nu` × `nv` grid with no cell of the section yet (diagonal 0 everywhere), on the
    /// diagonal buffer the last [`SolveSpace::solve`] gave back.
    pub fn empty_grid(&mut self, nu: usize, nv: usize) -> FineGrid {
        let mut diag = std::mem::take(&mut self.diag);
        diag.clear();
        diag.resize(nu * nv, 0.0);
        FineGrid { nu, nv, diag }
    }

    /// [`FineGrid::quadratic_form_of_ones`] of `grid` in this space, keeping its diagonal's
    /// buffer for the next [`SolveSpace::empty_grid`].
    pub fn solve(&mut self, grid: FineGrid) -> f64 {
        let q = grid.quadratic_form_of_ones(self);
        self.diag = grid.diag;
        q
    }
}

impl Frontal<'_> {
    /// Eliminates every cell of `r`, a node at `depth` of the tree (children first, then its
    /// own cells), and pushes the update for its parent; returns false (nothing pushed) when
    /// `r` holds no cell.
    ///
    /// Front order: own cells by index, then boundary cells by the depth of the node that
    /// eliminates them (deepest, i.e. soonest, first), then by index. Every front is then
    /// sorted by one key, the own cells (this node's depth) before any boundary cell (an
    /// ancestor's), so a child's boundary cells keep their order in the parent's front
    /// and its Schur complement's lower triangle lands in the parent's lower triangle.
    fn node(&mut self, r: Rect, depth: u32) -> bool {
        let Some((r, count)) = self.shrink(r) else {
            return false;
        };
        let (own_rect, children) = if count <= LEAF {
            (r, 0)
        } else {
            let (lo, sep, hi) = split(r);
            for u in sep.u0..sep.u1 {
                self.b.depth[u * self.grid.nv + sep.v0..u * self.grid.nv + sep.v1].fill(depth);
            }
            (sep, self.node(lo, depth + 1) as usize + self.node(hi, depth + 1) as usize)
        };
        let g = self.grid;
        self.b.idx.clear();
        for u in own_rect.u0..own_rect.u1 {
            for v in own_rect.v0..own_rect.v1 {
                if g.present(u, v) {
                    self.b.idx.push((u * g.nv + v) as u32);
                }
            }
        }
        let own = self.b.idx.len();
        self.push_boundary(r);
        let n = self.b.idx.len();
        let keyed = children == 0 && {
            let (u0, v0, nv) = (r.u0 as isize, r.v0 as isize, g.nv);
            let diag = (r.u0..r.u1).flat_map(|u| g.diag[u * nv + r.v0..u * nv + r.v1].iter().copied());
            let boundary =
                self.b.idx[own..].iter().map(|&c| ((c as usize / nv) as isize - u0, (c as usize % nv) as isize - v0));
            self.memo.set_key(r.u1 - r.u0, r.v1 - r.v0, diag, boundary)
        };
        if let Some(hit) = if keyed { self.memo.get() } else { None } {
            self.sum += self.memo.update(hit).sum;
            self.b.pending.push((n - own, Some(hit)));
            self.b.pending_idx.extend_from_slice(&self.b.idx[own..]);
            return true;
        }
        for (k, &c) in self.b.idx.iter().enumerate() {
            self.b.pos[c as usize] = k as u32;
        }
        // Only the lower triangle is read: zero just that. (The buffer only grows: shrinking
        // it would make the next larger front's resize write zeros over the whole first.)
        if self.b.front.len() < n * n {
            self.b.front.resize(n * n, 0.0);
        }
        for j in 0..n {
            self.b.front[j * n + j..(j + 1) * n].fill(0.0);
        }
        self.b.rhs.clear();
        self.b.rhs.resize(n, 0.0);
        self.assemble_own_rows(own);
        for _ in 0..children {
            self.extend_add_pending();
        }
        let sum = partial_cholesky(&mut self.b.front, &mut self.b.rhs, n, own, &mut self.b.scratch);
        self.sum += sum;
        for &c in &self.b.idx {
            self.b.pos[c as usize] = NONE;
        }
        // Push the Schur complement on the boundary (front positions own..n).
        let nb = n - own;
        self.b.pending.push((nb, None));
        self.b.pending_idx.extend_from_slice(&self.b.idx[own..]);
        for j in own..n {
            self.b.pending_schur.extend_from_slice(&self.b.front[j * n + j..(j + 1) * n]);
        }
        self.b.pending_rhs.extend_from_slice(&self.b.rhs[own..]);
        if keyed {
            let schur = &self.b.pending_schur[self.b.pending_schur.len() - nb * (nb + 1) / 2..];
            self.memo.insert(LeafUpdate { schur: schur.into(), rhs: self.b.rhs[own..].into(), sum });
        }
        true
    }

    /// `r` shrunk to the bounding box of its cells, and their number; `None` if it has none.
    fn shrink(&self, r: Rect) -> Option<(Rect, usize)> {
        let g = self.grid;
        let mut b = Rect { u0: usize::MAX, u1: 0, v0: usize::MAX, v1: 0 };
        let mut count = 0;
        for u in r.u0..r.u1 {
            let row = &g.diag[u * g.nv + r.v0..u * g.nv + r.v1];
            let Some(first) = row.iter().position(|&d| d != 0.0) else { continue };
            let last = row.iter().rposition(|&d| d != 0.0).unwrap_or(first);
            count += row[first..=last].iter().filter(|&&d| d != 0.0).count();
            b.u0 = b.u0.min(u);
            b.u1 = u + 1;
            b.v0 = b.v0.min(r.v0 + first);
            b.v1 = b.v1.max(r.v0 + last + 1);
        }
        (count > 0).then_some((b, count))
    }

    /// Appends the boundary of `r` to `idx` in front order (see [`Frontal::node`]): cells
    /// just outside it that are 4-adjacent to a cell inside. (A cell outside touches at most
    /// one cell inside, so none is pushed twice.) Each side of `r` lies on one ancestor's
    /// separator, so its cells share a depth and come in index order: ordering the four
    /// sides by depth orders the boundary.
    fn push_boundary(&mut self, r: Rect) {
        let g = self.grid;
        // (first outside cell, step to the next, step to the cell inside, count) per side; the
        // steps inwards from the high sides are −nv and −1, as wrapping adds.
        let (nv, nu) = (g.nv, g.nu);
        let mut sides: [Option<(usize, usize, usize, usize)>; 4] = [
            (r.u0 > 0).then(|| ((r.u0 - 1) * nv + r.v0, 1, nv, r.v1 - r.v0)),
            (r.u1 < nu).then(|| (r.u1 * nv + r.v0, 1, nv.wrapping_neg(), r.v1 - r.v0)),
            (r.v0 > 0).then(|| (r.u0 * nv + r.v0 - 1, nv, 1, r.u1 - r.u0)),
            (r.v1 < nv).then(|| (r.u0 * nv + r.v1, nv, usize::MAX, r.u1 - r.u0)),
        ];
        let depth = |side: &Option<(usize, usize, usize, usize)>| side.map(|(c, ..)| self.b.depth[c]);
        sides.sort_by_key(|side| std::cmp::Reverse(depth(side)));
        for (first, step, inward, count) in sides.into_iter().flatten() {
            for k in 0..count {
                let c = first + k * step;
                if g.diag[c] != 0.0 && g.diag[c.wrapping_add(inward)] != 0.0 {
                    self.b.idx.push(c as u32);
                }
            }
        }
    }

    /// Adds A's rows of the `own` first cells of the front to its lower triangle, and their
    /// right-hand side 1. A coupling to a cell already eliminated (not in the front) was
    /// added in that cell's front; one between two own cells is added once, from the earlier.
    fn assemble_own_rows(&mut self, own: usize) {
        let g = self.grid;
        let n = self.b.rhs.len();
        for k in 0..own {
            let c = self.b.idx[k] as usize;
            self.b.front[k * n + k] += g.diag[c];
            self.b.rhs[k] += 1.0;
            let (u, v) = (c / g.nv, c % g.nv);
            let neighbours = [
                (u > 0).then(|| c - g.nv),
                (u + 1 < g.nu).then(|| c + g.nv),
                (v > 0).then(|| c - 1),
                (v + 1 < g.nv).then(|| c + 1),
            ];
            for nb in neighbours.into_iter().flatten() {
                let p = self.b.pos[nb];
                if p != NONE && p as usize > k {
                    self.b.front[k * n + p as usize] -= 1.0;
                }
            }
        }
    }

    /// Pops the update on top of the stack and adds it into the front (extend-add). Every
    /// boundary cell of a child is an own or a boundary cell of its parent.
    fn extend_add_pending(&mut self) {
        let Frontal { memo, b, .. } = self;
        let n = b.rhs.len();
        let (nb, remembered) = b.pending.pop().expect("a child pushed an update");
        let idx_base = b.pending_idx.len() - nb;
        let at = &mut b.at;
        at.clear();
        at.extend(b.pending_idx[idx_base..].iter().map(|&c| b.pos[c as usize] as usize));
        debug_assert!(at.iter().all(|&q| q < n), "child boundary inside the parent's front");
        debug_assert!(at.windows(2).all(|w| w[0] < w[1]), "fronts share one order (see `node`)");
        // The update's values and where they start on the stacks (at their ends if remembered).
        let (schur, rhs, schur_base, rhs_base) = match remembered {
            Some(i) => (&memo.update(i).schur[..], &memo.update(i).rhs[..], b.pending_schur.len(), b.pending_rhs.len()),
            None => {
                let (s, r) = (b.pending_schur.len() - nb * (nb + 1) / 2, b.pending_rhs.len() - nb);
                (&b.pending_schur[s..], &b.pending_rhs[r..], s, r)
            }
        };
        let mut schur = schur.iter();
        for (j, &pj) in at.iter().enumerate() {
            b.rhs[pj] += rhs[j];
            let col = &mut b.front[pj * n..(pj + 1) * n];
            for (&pi, &s) in at[j..].iter().zip(schur.by_ref()) {
                col[pi] += s;
            }
        }
        b.pending_idx.truncate(idx_base);
        b.pending_rhs.truncate(rhs_base);
        b.pending_schur.truncate(schur_base);
    }
}

/// Partial Cholesky of `front` (n × n, column-major, lower triangle) over its first `own`
/// columns, with the forward substitution of `rhs` alongside; returns Σ y² over the own rows
/// of y = L⁻¹ b and leaves the Schur complement in the trailing block. From [`DENSE_FROM`]
/// own cells on, faer's dense kernels ([`dense_partial_cholesky`]), below it the blocked loop
/// ([`blocked_partial_cholesky`]). The two round differently in the last bits; either is
/// deterministic for a given front on a given machine.
fn partial_cholesky(
    front: &mut [f64],
    rhs: &mut [f64],
    n: usize,
    own: usize,
    scratch: &mut Vec<MaybeUninit<u8>>,
) -> f64 {
    if own >= DENSE_FROM {
        dense_partial_cholesky(front, rhs, n, own, scratch)
    } else {
        blocked_partial_cholesky(front, rhs, n, own)
    }
}

/// [`partial_cholesky`] by faer, whose kernels use the widest vector instructions of the
/// machine (AVX2 and FMA where present, chosen at run time): the own block's Cholesky
/// L₁₁ L₁₁ᵀ = A₁₁, L₂₁ = A₂₁ L₁₁⁻ᵀ by a triangular solve, the Schur update
/// A₂₂ −= L₂₁ L₂₁ᵀ on the lower triangle only, y₁ = L₁₁⁻¹ b₁ and b₂ −= L₂₁ y₁. `scratch`
/// grows to what the Cholesky needs. A pivot that is not positive (A not SPD, which
/// [`FineGrid::quadratic_form_of_ones`] requires) gives NaN, as in the blocked loop.
fn dense_partial_cholesky(
    front: &mut [f64],
    rhs: &mut [f64],
    n: usize,
    own: usize,
    scratch: &mut Vec<MaybeUninit<u8>>,
) -> f64 {
    let need =
        llt::factor::cholesky_in_place_scratch::<f64>(own, Par::Seq, Default::default()).unaligned_bytes_required();
    if scratch.len() < need {
        scratch.resize(need, MaybeUninit::uninit());
    }
    let a = MatMut::from_column_major_slice_mut(&mut front[..n * n], n, n);
    let (mut a11, _, mut a21, a22) = a.split_at_mut(own, own);
    let factored = llt::factor::cholesky_in_place(
        a11.rb_mut(),
        Default::default(),
        Par::Seq,
        MemStack::new(scratch),
        Default::default(),
    );
    debug_assert!(factored.is_ok(), "A is SPD: {factored:?}");
    if factored.is_err() {
        return f64::NAN;
    }
    let a11 = a11.rb();
    // L₂₁ = A₂₁ L₁₁⁻ᵀ, i.e. L₁₁ L₂₁ᵀ = A₂₁ᵀ.
    solve_lower_triangular_in_place(a11, a21.rb_mut().transpose_mut(), Par::Seq);
    let l21 = a21.rb();
    matmul(
        a22,
        BlockStructure::TriangularLower,
        Accum::Add,
        l21,
        BlockStructure::Rectangular,
        l21.transpose(),
        BlockStructure::Rectangular,
        -1.0,
        Par::Seq,
    );
    let (b1, b2) = rhs[..n].split_at_mut(own);
    let mut y = MatMut::from_column_major_slice_mut(b1, own, 1);
    solve_lower_triangular_in_place(a11, y.rb_mut(), Par::Seq);
    let b2 = MatMut::from_column_major_slice_mut(b2, n - own, 1);
    matmul(
        b2,
        BlockStructure::Rectangular,
        Accum::Add,
        l21,
        BlockStructure::Rectangular,
        y.rb(),
        BlockStructure::Rectangular,
        -1.0,
        Par::Seq,
    );
    b1.iter().map(|y| y * y).sum()
}

/// [`partial_cholesky`] for small fronts, right-looking in blocks of [`BLOCK`] columns: a
/// block is factored, then every later column j gets the block's whole update
/// A[j.., j] −= L[j.., block] L[j, block]ᵀ in one pass, so it is loaded and stored once per
/// block, not once per pivot.
fn blocked_partial_cholesky(front: &mut [f64], rhs: &mut [f64], n: usize, own: usize) -> f64 {
    let mut sum = 0.0;
    for kb in (0..own).step_by(BLOCK) {
        let ke = (kb + BLOCK).min(own);
        for k in kb..ke {
            let (done, rest) = front.split_at_mut((k + 1) * n);
            let col = &mut done[k * n + k..];
            let d = col[0];
            debug_assert!(d > 0.0, "A is SPD: pivot {d}");
            let inv = 1.0 / d.sqrt();
            let col = &mut col[1..];
            for x in col.iter_mut() {
                *x *= inv;
            }
            let y = rhs[k] * inv;
            sum += y * y;
            for (r, &x) in rhs[k + 1..].iter_mut().zip(col.iter()) {
                *r -= x * y;
            }
            // The block's own later columns, one pivot at a time.
            for j in k + 1..ke {
                let a = col[j - k - 1];
                let target = &mut rest[(j - k - 1) * n + j..(j - k) * n];
                for (t, &x) in target.iter_mut().zip(&col[j - k - 1..]) {
                    *t -= a * x;
                }
            }
        }
        let (block, later) = front.split_at_mut(ke * n);
        for j in ke..n {
            let target = &mut later[(j - ke) * n + j..(j - ke + 1) * n];
            let len = target.len();
            // A short last block is padded with copies of its first column at weight 0.
            let col = |k: usize| &block[k.min(ke - 1) * n + j..k.min(ke - 1) * n + j + len];
            let weight = |k: usize, c: &[f64]| if k < ke { c[0] } else { 0.0 };
            let (c0, c1, c2, c3) = (col(kb), col(kb + 1), col(kb + 2), col(kb + 3));
            let (a0, a1, a2, a3) = (c0[0], weight(kb + 1, c1), weight(kb + 2, c2), weight(kb + 3, c3));
            for i in 0..len {
                target[i] -= a0 * c0[i] + a1 * c1[i] + a2 * c2[i] + a3 * c3[i];
            }
        }
    }
    sum
}

/// Splits `r` along its longer side at the middle line: (low part, the line, high part).
fn split(r: Rect) -> (Rect, Rect, Rect) {
    if r.u1 - r.u0 >= r.v1 - r.v0 {
        let m = (r.u0 + r.u1) / 2;
        (Rect { u1: m, ..r }, Rect { u0: m, u1: m + 1, ..r }, Rect { u0: m + 1, ..r })
    } else {
        let m = (r.v0 + r.v1) / 2;
        (Rect { v1: m, ..r }, Rect { v0: m, v1: m + 1, ..r }, Rect { v0: m + 1, ..r })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// 1ᵀ A⁻¹ 1 by a dense Cholesky of the whole matrix in row-major cell order.
    fn dense(g: &FineGrid) -> f64 {
        let cells: Vec<usize> = (0..g.diag.len()).filter(|&c| g.diag[c] != 0.0).collect();
        let n = cells.len();
        let at = |c: usize| cells.iter().position(|&x| x == c);
        let mut a = vec![vec![0.0; n]; n];
        for (k, &c) in cells.iter().enumerate() {
            a[k][k] = g.diag[c];
            let (u, v) = (c / g.nv, c % g.nv);
            let nbs = [
                (u > 0).then(|| c - g.nv),
                (u + 1 < g.nu).then(|| c + g.nv),
                (v > 0).then(|| c - 1),
                (v + 1 < g.nv).then(|| c + 1),
            ];
            for j in nbs.into_iter().flatten().filter_map(at) {
                a[k][j] = -1.0;
            }
        }
        // In-place Cholesky, then ‖L⁻¹ 1‖².
        for k in 0..n {
            a[k][k] = a[k][k].sqrt();
            for i in k + 1..n {
                a[i][k] /= a[k][k];
            }
            for j in k + 1..n {
                for i in j..n {
                    a[i][j] -= a[i][k] * a[j][k];
                }
            }
        }
        let mut y = vec![1.0; n];
        for i in 0..n {
            for k in 0..i {
                y[i] -= a[i][k] * y[k];
            }
            y[i] /= a[i][i];
        }
        y.iter().map(|v| v * v).sum()
    }

    /// A random section on an nu × nv rectangle: cells present with probability 2/3, the
    /// diagonal = present neighbours + 2 per missing one (every missing neighbour a wall).
    fn random_grid(nu: usize, nv: usize, seed: u64) -> FineGrid {
        let mut s = seed | 1;
        walled(
            nu,
            nv,
            (0..nu * nv)
                .map(|_| {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    !s.is_multiple_of(3)
                })
                .collect(),
        )
    }

    /// The section of the `present` cells of an nu × nv rectangle, walled all round.
    fn walled(nu: usize, nv: usize, present: Vec<bool>) -> FineGrid {
        let diag = (0..nu * nv)
            .map(|c| {
                if !present[c] {
                    return 0.0;
                }
                let (u, v) = (c / nv, c % nv);
                let nbs = [
                    (u > 0).then(|| c - nv),
                    (u + 1 < nu).then(|| c + nv),
                    (v > 0).then(|| c - 1),
                    (v + 1 < nv).then(|| c + 1),
                ];
                nbs.iter().map(|nb| if nb.is_some_and(|j| present[j]) { 1.0 } else { 2.0 }).sum()
            })
            .collect();
        FineGrid { nu, nv, diag }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(60))]
        #[test]
        fn matches_a_dense_cholesky(nu in 1usize..24, nv in 1usize..24, seed in any::<u64>()) {
            // Up to 576 cells: several levels of dissection, disconnected pieces, empty lines.
            let g = random_grid(nu, nv, seed);
            let (got, want) = (g.quadratic_form_of_ones(&mut SolveSpace::default()), dense(&g));
            // Round-off only: both are backward-stable Choleskys of a well-conditioned matrix.
            prop_assert!((got - want).abs() <= 1e-12 * want.abs().max(1e-300), "{got} vs {want}");
        }
    }

    #[test]
    fn remembered_leaves_give_the_values_of_fresh_eliminations_to_the_bit() {
        // Full rectangles (their interior leaves repeat) and random sections, through one
        // memo, each against an elimination with an empty memo.
        let grids: Vec<FineGrid> = (0..30)
            .map(|k| {
                if k % 2 == 0 {
                    walled(8 + k, 12 + k / 2, vec![true; (8 + k) * (12 + k / 2)])
                } else {
                    random_grid(10 + k, 9 + k, k as u64)
                }
            })
            .collect();
        let mut warm = SolveSpace::default();
        for g in &grids {
            let cold = g.quadratic_form_of_ones(&mut SolveSpace::default());
            assert_eq!(g.quadratic_form_of_ones(&mut warm).to_bits(), cold.to_bits());
        }
        // The solve does read the memo: with every remembered Σ y² raised by 1, a second
        // solve of the same square comes out higher by its number of leaves (each leaf's
        // problem is remembered by then).
        let (square, mut space) = (walled(32, 32, vec![true; 32 * 32]), SolveSpace::default());
        let first = square.quadratic_form_of_ones(&mut space);
        space.memo.updates_mut().for_each(|u| u.sum += 1.0);
        let raised = square.quadratic_form_of_ones(&mut space) - first;
        assert!(raised >= 32.0 && raised.fract() < 1e-9, "raised by {raised}");
    }

    #[test]
    fn faer_kernels_and_the_blocked_loop_agree_on_a_front() {
        // A diagonally dominant front (condition number < 3) of 20 own and 50 boundary cells,
        // eliminated by both kernels: the Schur complement's lower triangle, the updated
        // right-hand side and Σ y² agree to round-off (both are backward-stable; 1e-12 is
        // 10⁴ ulps, well above what 70-term sums of well-scaled terms accumulate).
        let (n, own) = (70, 20);
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        let mut noise = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut front = vec![0.0; n * n];
        for j in 0..n {
            front[j * n + j] = n as f64;
            for i in j + 1..n {
                front[j * n + i] = noise();
            }
        }
        let rhs: Vec<f64> = (0..n).map(|_| 1.0 + noise()).collect();
        let (mut fb, mut rb) = (front.clone(), rhs.clone());
        let blocked = blocked_partial_cholesky(&mut fb, &mut rb, n, own);
        let (mut fd, mut rd) = (front, rhs);
        let dense = dense_partial_cholesky(&mut fd, &mut rd, n, own, &mut Vec::new());
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
        assert!(close(blocked, dense), "Σ y² {blocked} vs {dense}");
        for j in own..n {
            assert!(close(rb[j], rd[j]), "rhs {j}: {} vs {}", rb[j], rd[j]);
            for i in j..n {
                assert!(
                    close(fb[j * n + i], fd[j * n + i]),
                    "Schur ({i}, {j}): {} vs {}",
                    fb[j * n + i],
                    fd[j * n + i]
                );
            }
        }
    }

    #[test]
    fn one_cell_and_an_empty_grid() {
        let one = FineGrid { nu: 1, nv: 1, diag: vec![4.0] };
        assert_eq!(one.quadratic_form_of_ones(&mut SolveSpace::default()), 0.25);
        let empty = FineGrid { nu: 2, nv: 3, diag: vec![0.0; 6] };
        assert_eq!(empty.quadratic_form_of_ones(&mut SolveSpace::default()), 0.0);
    }
}

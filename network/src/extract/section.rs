//! Exact Stokes conductance of a voxelised duct cross-section.
//!
//! A section is a set of unit squares (voxel faces) in a plane. Fully developed flow through
//! it solves ∇²w = −G/μ with w = 0 on walls; the flow rate is Q = (G/μ) ∫ w dA, so
//! ∫ w dA (voxel⁴) is the section's hydraulic conductance per unit length, the quantity a
//! conduit segment of length L turns into g = ∫w dA /(μ L).
//!
//! Each edge of the section's outline is either a wall (the voxel across it is solid: w = 0
//! on the voxel face) or open (the voxel across is pore of another region or lies outside the
//! image: zero normal gradient, the symmetry condition of a section cut out of wider pore
//! space). Open edges make Q unbounded as the walls get few, so Q is capped by
//! [`Section::open_edge_bound`]. A 4-connected piece without any wall (an interface patch cut
//! through open pore space) has an unbounded ∫ w dA: it is reported as +∞ before the bound,
//! which is then the value; so is a section with no wall at all, unless it spans the image
//! between two opposite faces (no finite bound), where every outline edge is treated as a wall.
//!
//! Discretisation: cell-centred 5-point Laplacian on the voxel squares subdivided m × m, walls
//! by the mirror ghost (second order for voxel-aligned walls), solved exactly (a multifrontal
//! Cholesky in geometric nested-dissection order, [`super::section_solve`]: a 2-D grid of n
//! cells costs O(n^1.5), and Q carries no solver tolerance, so it does not depend on a
//! preconditioner or an iteration count), at m and 2m,
//! then Richardson-extrapolated assuming second order: Q = (4 Q_2m − Q_m)/3, with
//! m = ⌈12/√A⌉ clamped to 1…8, so the finer level spans ≳ 24 cells across (a one-voxel throat
//! gets 16 × 16) and sections above 144 voxel² cost no more than 5 solves at voxel resolution;
//! above 1024 voxel² (≥ 32 voxels across) one voxel-resolution solve is used, whose staircase
//! error is ≲ 0.5 %. The staircase's re-entrant corners leave an error from above that falls
//! like m^−1.7 after the extrapolation; measured on staircase discs against m = 8: R = 7
//! (A = 149, m = 1) +1.5 %, R = 6 (A = 113, m = 2) +0.5 %, R = 13 (A = 529, m = 1) +0.7 %.
//! (⌈16/√A⌉ is ≲ 1 % everywhere, but costs the extraction of blobs 256³ 1.5 s instead of
//! 1.0 s, and moves its k by 0.3–0.4 %.)
//! The layers of an open conduit ([`Section::layer_conductance_converged`]), thousands per
//! image, take m = ⌈8/√A⌉: +1.6 % on discs of R = 5 and 6 (against +0.5 % at ⌈12/√A⌉), the
//! same above A = 144; on blobs 256³ that saves 0.4 s of the layer stage's 2 s and moves k
//! by +0.02 %, by at most +0.24 % on every sample measured
//! (bench/archive/2026-12-18-layer-stage-cost.md).
//! The staircase outline is the geometry: this is the Stokes flow through the voxelised
//! section, not through a smooth shape it approximates.

use super::leaf_memo::SectionWorkspaces;

/// Fine cells a layer solve puts across the layer's narrowest width, see
/// [`Section::layer_conductance`].
const LAYER_CELLS_ACROSS: f64 = 8.0;

/// Fine cells across a section (√A m) that the coarser of the two extrapolated levels
/// spans for a throat ([`Section::stokes_conductance`]) and for a layer of an open conduit
/// ([`Section::layer_conductance_converged`]); see the module docs.
const THROAT_CELLS_ACROSS: f64 = 12.0;
const CONVERGED_LAYER_CELLS_ACROSS: f64 = 8.0;

/// A planar voxel section: cells `(u, v)` and, per cell, which of its four edges are walls.
#[derive(Clone, Debug, Default)]
pub struct Section {
    /// Cell coordinates in the section plane (voxels).
    pub cells: Vec<(i32, i32)>,
    /// Wall flags per cell, edges in order −u, +u, −v, +v (`true` = solid across the edge).
    pub walls: Vec<[bool; 4]>,
    /// Image faces the section lies on, bits −u, +u, −v, +v (bit 0 … 3): the section was cut
    /// there by the image box, whose faces are no-flow mirror planes (see
    /// [`Section::open_edge_bound`]).
    pub image_sides: u8,
}

impl Section {
    /// Area in voxel².
    pub fn area(&self) -> f64 {
        self.cells.len() as f64
    }

    /// Second moments of area about the centroid, `[I_uu, I_vv, I_uv]` (voxel⁴): Σ over the
    /// cells of (u − ū)², (v − v̄)², (u − ū)(v − v̄), each cell a unit square (its own 1/12 on
    /// the diagonal, by the parallel-axis theorem; positive definite). Zero for an empty section.
    pub fn second_moments(&self) -> [f64; 3] {
        let n = self.cells.len() as f64;
        if n == 0.0 {
            return [0.0; 3];
        }
        let (su, sv) = self.cells.iter().fold((0.0, 0.0), |(a, b), &(u, v)| (a + u as f64, b + v as f64));
        let (mu, mv) = (su / n, sv / n);
        let mut m = [n / 12.0, n / 12.0, 0.0];
        for &(u, v) in &self.cells {
            let (du, dv) = (u as f64 - mu, v as f64 - mv);
            m[0] += du * du;
            m[1] += dv * dv;
            m[2] += du * dv;
        }
        m
    }

    /// Wetted perimeter (wall edges) in voxels; the whole outline if no edge is a wall.
    pub fn perimeter(&self) -> f64 {
        let walls = self.wall_edges();
        if walls > 0 {
            walls as f64
        } else {
            self.outline_edges(&CellMap::new(&self.cells)) as f64
        }
    }

    fn wall_edges(&self) -> usize {
        self.walls.iter().map(|w| w.iter().filter(|&&b| b).count()).sum()
    }

    /// Edges of the outline (no cell across), `map` the section's [`CellMap`].
    fn outline_edges(&self, map: &CellMap) -> usize {
        self.cells
            .iter()
            .map(|&(u, v)| {
                [(u - 1, v), (u + 1, v), (u, v - 1), (u, v + 1)]
                    .iter()
                    .filter(|&&(a, b)| map.get(a, b).is_none())
                    .count()
            })
            .sum()
    }

    /// Hydraulic conductance per unit length ∫ w dA for ∇²w = −1 (voxel⁴), see module docs.
    /// One call with its own workspace; [`Section::stokes_conductance_in`] shares one.
    pub fn stokes_conductance(&self) -> f64 {
        self.stokes_conductance_in(&SectionWorkspaces::new())
    }

    /// [`Section::stokes_conductance`] with the caller's workspaces (the same value).
    pub fn stokes_conductance_in(&self, ws: &SectionWorkspaces) -> f64 {
        if self.cells.is_empty() {
            return 0.0;
        }
        let bound = self.open_edge_bound();
        if self.wall_edges() == 0 && bound.is_finite() {
            // No wall: the open-edge solve has no finite Q, the bound is the value.
            return bound;
        }
        let map = CellMap::new(&self.cells);
        let q = self.stokes_unbounded_at(&map, THROAT_CELLS_ACROSS, ws);
        if self.outline_edges(&map) == self.wall_edges() {
            return q;
        }
        let v = q.min(bound);
        if v.is_finite() {
            v
        } else {
            // A wall-free piece in a section spanning the image: no mirror bound exists, fall
            // back to the plain circle bound so no conduit is infinitely conductive.
            self.area() * self.area() / (8.0 * std::f64::consts::PI)
        }
    }

    /// Upper bound on Q for a section with open edges. An interface cut through open pore
    /// space, walled on only a few edges, would otherwise get an unbounded Q; it is bounded by
    /// the all-wall duct of the same area that carries the most flow, the circle
    /// (Saint-Venant), Q ≤ A²/(8π), applied to the section *completed by its mirror images*
    /// across the image faces it lies on: those faces are no-flow symmetry planes, so a
    /// section cut in half by one carries half of the whole's Q, and its bound must be half
    /// of the whole's, (2A)²/(8π)/2 = 2·A²/(8π), not A²/(8π). With m mirror copies (2 per
    /// image face touched, 4 in a corner) the bound is m·A²/(8π); a section spanning the image
    /// between two opposite faces mirrors into an unbounded strip and gets no bound.
    pub fn open_edge_bound(&self) -> f64 {
        let copies = |lo: u8, hi: u8| match (self.image_sides & lo != 0, self.image_sides & hi != 0) {
            (true, true) => f64::INFINITY,
            (false, false) => 1.0,
            _ => 2.0,
        };
        let m = copies(1, 2) * copies(4, 8);
        m * self.area() * self.area() / (8.0 * std::f64::consts::PI)
    }

    /// ∫ w dA with open edges free-slip ([`Section::extrapolated`]); +∞ when a piece has no
    /// wall. `map` is the section's [`CellMap`].
    fn stokes_unbounded_at(&self, map: &CellMap, across: f64, ws: &SectionWorkspaces) -> f64 {
        if self.has_wall_free_piece(map) {
            // Pure-Neumann piece: w is unbounded, so is Q (the caller's circle bound applies).
            return f64::INFINITY;
        }
        self.extrapolated(map, across, ws)
    }

    /// ∫ w dA with open edges free-slip of a section whose every piece has a wall: two
    /// levels, the coarser m = ⌈`across`/√A⌉ (1 … 8), Richardson-extrapolated; one
    /// voxel-resolution solve above 1024 voxel². `map` is the section's [`CellMap`].
    fn extrapolated(&self, map: &CellMap, across: f64, ws: &SectionWorkspaces) -> f64 {
        let a = self.cells.len();
        if a > 1024 {
            // ≥ 32 voxels across: the voxel-resolution solve is within ~0.5 % already.
            return self.solve_refined(map, 1, ws);
        }
        let m = ((across / (a as f64).sqrt()).ceil() as usize).clamp(1, 8);
        let q1 = self.solve_refined(map, m, ws);
        let q2 = self.solve_refined(map, 2 * m, ws);
        ((4.0 * q2 - q1) / 3.0).max(0.0)
    }

    /// [`Section::layer_conductance`] converged instead of bounded: open edges free-slip and
    /// unbounded, +∞ when the section has no wall or a piece without one, otherwise the value
    /// Richardson-extrapolated over two refinement levels as for the throats
    /// ([`Section::stokes_conductance`]), the coarser at ⌈8/√A⌉ (module docs). The value of an open conduit's layers
    /// ([`layers`](super::layers)), where it is the conduit's resistance, not a bound on it.
    pub fn layer_conductance_converged(&self) -> f64 {
        self.layer_conductance_converged_in(&SectionWorkspaces::new())
    }

    /// [`Section::layer_conductance_converged`] with the caller's workspaces (the same value).
    pub fn layer_conductance_converged_in(&self, ws: &SectionWorkspaces) -> f64 {
        let map = CellMap::new(&self.cells);
        if self.steps_to_walls(&map).is_none() {
            return f64::INFINITY;
        }
        self.extrapolated(&map, CONVERGED_LAYER_CELLS_ACROSS, ws)
    }

    /// ∫ w dA (voxel⁴) of the section as one slice of a lubrication bound
    /// ([`layers`](super::layers)): open edges free-slip and unbounded (no
    /// [`Section::open_edge_bound`]: the bound must not be tightened by a guess), +∞ when the
    /// section has no wall or a 4-connected piece without one (that slice resists nothing).
    /// One refinement level with at least 8 fine cells across the
    /// section's width, taken as the lesser of √A and 2 (d + 1) voxels (d the most steps any
    /// cell lies from a walled one), m ≤ 8. The cell-centred scheme converges to the exact
    /// value from above (tests), so the one-level value errs on the bound's weak side:
    /// +5.9 % on a one-voxel square, +2 / n² on a slit n fine cells across (3 % at 8).
    pub fn layer_conductance(&self) -> f64 {
        self.layer_conductance_in(&SectionWorkspaces::new())
    }

    /// [`Section::layer_conductance`] with the caller's workspaces (the same value).
    pub fn layer_conductance_in(&self, ws: &SectionWorkspaces) -> f64 {
        let map = CellMap::new(&self.cells);
        let Some(d) = self.steps_to_walls(&map) else {
            return f64::INFINITY;
        };
        let across = 2.0 * (d as f64 + 1.0);
        let m = (LAYER_CELLS_ACROSS / across.min(self.area().sqrt())).ceil() as usize;
        self.solve_refined(&map, m.clamp(1, 8), ws)
    }

    /// A lower bound on the exact ∫ w dA of the section with free-slip open edges (the value
    /// [`Section::layer_conductance`] approximates from above), in O(A) without a solve; +∞
    /// when there is no wall. By the minimum principle of ∇²w = −1 (w = 0 on walls, zero
    /// normal gradient elsewhere), every trial field v vanishing on the walls gives
    /// ∫ w dA ≥ (∫ v dA)² / ∫ |∇v|² dA. Two trials, bilinear on each voxel from values at its
    /// corners (integrals exact): the distance d to the walls (chamfer, on the corner lattice)
    /// and d (2D − d), D the largest d, which is the exact field for a slit and a circle.
    /// Measured 0.85–0.96 of the layer solve on discs, squares ≥ 3 voxels and a slab (tests).
    pub fn layer_conductance_lower_bound(&self) -> f64 {
        if self.wall_edges() == 0 {
            return f64::INFINITY;
        }
        let map = CellMap::new(&self.cells);
        let (nu, nv) = (map.nu + 1, map.nv + 1);
        // Corner (i, j) is the lattice point (u0 + i, v0 + j); cell (u, v) spans [u, u+1] × [v, v+1].
        let corner = |u: i32, v: i32| (u - map.u0) as usize * nv + (v - map.v0) as usize;
        let mut d = vec![f64::INFINITY; nu * nv];
        for (&(u, v), w) in self.cells.iter().zip(&self.walls) {
            let ends = [
                [(u, v), (u, v + 1)],
                [(u + 1, v), (u + 1, v + 1)],
                [(u, v), (u + 1, v)],
                [(u, v + 1), (u + 1, v + 1)],
            ];
            for (side, pair) in ends.iter().enumerate() {
                if w[side] {
                    for &(a, b) in pair {
                        d[corner(a, b)] = 0.0;
                    }
                }
            }
        }
        chamfer(&mut d, nu, nv);
        let corners =
            |u: i32, v: i32| [corner(u, v), corner(u + 1, v), corner(u + 1, v + 1), corner(u, v + 1)].map(|k| d[k]);
        let far = self.cells.iter().map(|&(u, v)| corners(u, v).into_iter().fold(0.0, f64::max)).fold(0.0, f64::max);
        // (∫v, ∫|∇v|²) of both trials.
        let (mut plain, mut shaped) = ([0.0; 2], [0.0; 2]);
        for &(u, v) in &self.cells {
            let c = corners(u, v);
            let s = c.map(|x| x * (2.0 * far - x));
            plain[0] += (c[0] + c[1] + c[2] + c[3]) / 4.0;
            plain[1] += bilinear_energy(c);
            shaped[0] += (s[0] + s[1] + s[2] + s[3]) / 4.0;
            shaped[1] += bilinear_energy(s);
        }
        let bound = |[mean, energy]: [f64; 2]| match (mean > 0.0, energy > 0.0) {
            (true, true) => mean * mean / energy,
            (true, false) => f64::INFINITY,
            _ => 0.0,
        };
        bound(plain).max(bound(shaped))
    }

    /// The most 4-connected steps any cell lies from a cell with a wall edge; `None` when
    /// the section is empty, has no wall, or has a piece without one. `map` is the section's
    /// [`CellMap`].
    fn steps_to_walls(&self, map: &CellMap) -> Option<u32> {
        let mut dist = vec![u32::MAX; self.cells.len()];
        let mut queue: Vec<usize> = (0..self.cells.len()).filter(|&k| self.walls[k].iter().any(|&w| w)).collect();
        for &k in &queue {
            dist[k] = 0;
        }
        let mut head = 0;
        while head < queue.len() {
            let k = queue[head];
            head += 1;
            let (u, v) = self.cells[k];
            for (a, b) in [(u - 1, v), (u + 1, v), (u, v - 1), (u, v + 1)] {
                if let Some(j) = map.get(a, b) {
                    if dist[j] == u32::MAX {
                        dist[j] = dist[k] + 1;
                        queue.push(j);
                    }
                }
            }
        }
        (!queue.is_empty() && queue.len() == self.cells.len()).then(|| dist[queue[queue.len() - 1]])
    }

    /// True when some 4-connected piece of the section has no wall edge (and the section has
    /// walls at all: a section without any is walled all round, see the module docs). `map`
    /// is the section's [`CellMap`].
    fn has_wall_free_piece(&self, map: &CellMap) -> bool {
        self.walls.iter().any(|w| w.iter().any(|&b| b)) && self.steps_to_walls(map).is_none()
    }

    /// ∫ w dA on the m × m refined grid: A w = h² (h = 1/m) with A the positive 5-point
    /// operator, so ∫ w dA = h² Σ w = h⁴ 1ᵀ A⁻¹ 1, computed exactly (up to round-off, so Q
    /// does not depend on a solver tolerance) by [`super::section_solve`]. Requires every
    /// 4-connected piece to carry a wall (Dirichlet edge): then A is irreducibly diagonally
    /// dominant, hence SPD. `map` is the section's [`CellMap`].
    fn solve_refined(&self, map: &CellMap, m: usize, ws: &SectionWorkspaces) -> f64 {
        let walls_everywhere = !self.walls.iter().any(|w| w.iter().any(|&b| b));
        let (nu, nv) = (map.nu * m, map.nv * m);
        let h2 = 1.0 / (m * m) as f64;
        let q = ws.with(|space| {
            // Per voxel of the bounding rectangle: 0 outside, else 16 + its wall bits.
            let code = |&k: &u32| match self.walls.get(k as usize) {
                None => 0,
                Some(w) => (0..4).fold(16u8, |bits, side| bits | (w[side] as u8) << side),
            };
            space.sections.set_key(m, walls_everywhere, (map.nu, map.nv), map.at.iter().map(code));
            if let Some(q) = space.sections.get() {
                return q;
            }
            let mut grid = space.empty_grid(nu, nv);
            // Diagonal of A per fine cell: 1 per fine neighbour, 2 per wall edge (mirror ghost),
            // nothing across an open edge (zero normal gradient). A fine cell's missing
            // neighbour is always across its voxel's edge (a voxel's m × m cells are all present).
            for (c, &(u, v)) in self.cells.iter().enumerate() {
                let across = [(u - 1, v), (u + 1, v), (u, v - 1), (u, v + 1)].map(|(a, b)| map.get(a, b).is_some());
                let edge = |side: usize| -> f64 {
                    if across[side] {
                        1.0
                    } else if walls_everywhere || self.walls[c][side] {
                        2.0
                    } else {
                        0.0
                    }
                };
                let (bu, bv) = ((u - map.u0) as usize * m, (v - map.v0) as usize * m);
                for a in 0..m {
                    for b in 0..m {
                        let interior = |inside: bool, side: usize| if inside { 1.0 } else { edge(side) };
                        grid.diag[(bu + a) * nv + bv + b] =
                            interior(a > 0, 0) + interior(a + 1 < m, 1) + interior(b > 0, 2) + interior(b + 1 < m, 3);
                    }
                }
            }
            let q = space.solve(grid);
            space.sections.insert(q);
            q
        });
        q * h2 * h2
    }
}

/// Two-pass chamfer distance (steps 1 and √2) on an `nu` × `nv` lattice, row-major, from the
/// points holding 0 (the rest +∞ on entry).
fn chamfer(d: &mut [f64], nu: usize, nv: usize) {
    let diag = std::f64::consts::SQRT_2;
    for i in 0..nu {
        for j in 0..nv {
            let k = i * nv + j;
            let mut best = d[k];
            if j > 0 {
                best = best.min(d[k - 1] + 1.0);
            }
            if i > 0 {
                best = best.min(d[k - nv] + 1.0);
                if j > 0 {
                    best = best.min(d[k - nv - 1] + diag);
                }
                if j + 1 < nv {
                    best = best.min(d[k - nv + 1] + diag);
                }
            }
            d[k] = best;
        }
    }
    for i in (0..nu).rev() {
        for j in (0..nv).rev() {
            let k = i * nv + j;
            let mut best = d[k];
            if j + 1 < nv {
                best = best.min(d[k + 1] + 1.0);
            }
            if i + 1 < nu {
                best = best.min(d[k + nv] + 1.0);
                if j + 1 < nv {
                    best = best.min(d[k + nv + 1] + diag);
                }
                if j > 0 {
                    best = best.min(d[k + nv - 1] + diag);
                }
            }
            d[k] = best;
        }
    }
}

/// ∫ |∇v|² over a unit square of the bilinear v with corner values `c` counter-clockwise
/// from (0, 0): the Q1 element stiffness, (1/6) cᵀ K c.
fn bilinear_energy(c: [f64; 4]) -> f64 {
    // K = [[4, −1, −2, −1], [−1, 4, −1, −2], [−2, −1, 4, −1], [−1, −2, −1, 4]].
    let [a, b, e, f] = c;
    (4.0 * (a * a + b * b + e * e + f * f) - 2.0 * (a * b + b * e + e * f + f * a) - 4.0 * (a * e + b * f)) / 6.0
}

/// The section's cells on their bounding rectangle, for O(1) neighbour look-ups.
struct CellMap {
    u0: i32,
    v0: i32,
    nu: usize,
    nv: usize,
    /// Cell index per position, row-major (`(u − u0) · nv + (v − v0)`); `u32::MAX` = none.
    at: Vec<u32>,
}

impl CellMap {
    fn new(cells: &[(i32, i32)]) -> Self {
        let (u0, v0) = cells.iter().fold((i32::MAX, i32::MAX), |(a, b), &(u, v)| (a.min(u), b.min(v)));
        let (u1, v1) = cells.iter().fold((i32::MIN, i32::MIN), |(a, b), &(u, v)| (a.max(u), b.max(v)));
        let (nu, nv) = if cells.is_empty() { (0, 0) } else { ((u1 - u0 + 1) as usize, (v1 - v0 + 1) as usize) };
        let mut at = vec![u32::MAX; nu * nv];
        for (k, &(u, v)) in cells.iter().enumerate() {
            at[(u - u0) as usize * nv + (v - v0) as usize] = k as u32;
        }
        CellMap { u0, v0, nu, nv, at }
    }

    /// Index of the cell at `(u, v)`, if any.
    fn get(&self, u: i32, v: i32) -> Option<usize> {
        let (a, b) = (u.wrapping_sub(self.u0) as u32 as usize, v.wrapping_sub(self.v0) as u32 as usize);
        if a >= self.nu || b >= self.nv {
            return None;
        }
        let k = self.at[a * self.nv + b];
        (k != u32::MAX).then_some(k as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Section {
        /// The throat solve without the open-edge bound.
        fn unbounded(&self) -> f64 {
            self.stokes_unbounded_at(&CellMap::new(&self.cells), THROAT_CELLS_ACROSS, &SectionWorkspaces::new())
        }
    }

    fn square(s: i32) -> Section {
        let mut sec = Section::default();
        for u in 0..s {
            for v in 0..s {
                sec.cells.push((u, v));
                sec.walls.push([u == 0, u == s - 1, v == 0, v == s - 1]);
            }
        }
        sec
    }

    /// Staircase disc of the voxels whose centres lie within `r` of the origin, walled all round.
    fn disc(r: i32) -> Section {
        let mut sec = Section::default();
        let inside = |u: i32, v: i32| u * u + v * v <= r * r;
        for u in -r..=r {
            for v in -r..=r {
                if inside(u, v) {
                    sec.cells.push((u, v));
                    sec.walls.push([!inside(u - 1, v), !inside(u + 1, v), !inside(u, v - 1), !inside(u, v + 1)]);
                }
            }
        }
        sec
    }

    /// A 5 × 6 slab walled at v = 0 and v = 5 only (open, free-slip, at both u ends).
    fn open_slab() -> Section {
        let mut slab = Section::default();
        for u in 0..5 {
            for v in 0..6 {
                slab.cells.push((u, v));
                slab.walls.push([false, false, v == 0, v == 5]);
            }
        }
        slab
    }

    #[test]
    fn square_duct_matches_series_solution() {
        // Q = 0.0351442537 s⁴ (ground-truth.md §3, V2). Voxel-aligned walls: the extrapolated
        // second-order FD is accurate to ≪ 0.1 % already at s = 4.
        // s = 1 (a one-voxel throat) is resolved by 8·8 and 16·16 cells: < 0.1 % too.
        for s in [1, 4, 16] {
            let q = square(s).stokes_conductance();
            let exact = 0.0351442537 * (s as f64).powi(4);
            assert!((q / exact - 1.0).abs() < 1e-3, "s = {s}: {q} vs {exact}");
        }
    }

    #[test]
    fn layer_conductance_lies_above_the_extrapolated_value() {
        // The one-level slice value must not undercut the throat's extrapolated one, or a
        // uniform channel would be capped below its own sections. Square ducts against the
        // series solution (measured +5.9 % at s = 1 and 2, +3.8…4.7 % at 3…9: the 6 % is the
        // weakest the floor is allowed to be on a square), and a staircase disc R = 6 at
        // m = 1 against the two-level value (+8.6 %, the mirror ghosts on a staircase).
        for s in [1, 2, 3, 5, 9] {
            let q = square(s).layer_conductance();
            let exact = 0.0351442537 * (s as f64).powi(4);
            assert!(q >= exact && q < 1.06 * exact, "s = {s}: {q} vs {exact}");
        }
        let disc = disc(6);
        let (one, two) = (disc.layer_conductance(), disc.stokes_conductance());
        assert!(one >= two && one < 1.10 * two, "disc: {one} vs {two}");
        // An open slab is plane Poiseuille (no circle bound) up to the one level's error,
        // +2/n² for n = 12 fine cells across (m = 2), and a wall-free piece resists nothing.
        let mut slab = open_slab();
        let plane = 5.0 * 216.0 / 12.0;
        assert!(slab.layer_conductance() >= plane && slab.layer_conductance() < (1.0 + 2.0 / 144.0 + 1e-9) * plane);
        slab.walls.iter_mut().for_each(|w| *w = [false; 4]);
        assert_eq!(slab.layer_conductance(), f64::INFINITY);
    }

    #[test]
    fn lower_bound_lies_below_the_layer_solve() {
        // The bound must never exceed the exact ∫ w dA (it is a minimum-principle bound), nor
        // the layer solve, which lies above the exact value. Squares (all walls), a staircase
        // disc, a slab with open sides, and pseudo-random blobs with walls on a random subset
        // of their outline (the rest open), against the layer solve; measured ratios printed.
        let mut cases: Vec<(String, Section)> =
            [1, 2, 3, 5, 9].iter().map(|&s| (format!("square {s}"), square(s))).collect();
        cases.push(("disc 6".into(), disc(6)));
        cases.push(("disc 15".into(), disc(15)));
        cases.push(("open slab".into(), open_slab()));
        let mut seed = 12345u64;
        let mut next = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as u32
        };
        for b in 0..12 {
            let n = 6 + (b % 4) * 5;
            let inside: Vec<bool> = (0..n * n).map(|_| next() % 100 < 70).collect();
            let at = |u: i32, v: i32| (0..n).contains(&u) && (0..n).contains(&v) && inside[(u * n + v) as usize];
            let mut sec = Section::default();
            for u in 0..n {
                for v in 0..n {
                    if at(u, v) {
                        sec.cells.push((u, v));
                        // Outside the blob: solid (wall) or, for one neighbour in four, open.
                        let wall =
                            [(u - 1, v), (u + 1, v), (u, v - 1), (u, v + 1)].map(|(a, c)| !at(a, c) && next() % 4 != 0);
                        sec.walls.push(wall);
                    }
                }
            }
            cases.push((format!("blob {b} ({n}²)"), sec));
        }
        for (name, sec) in &cases {
            let (lb, q) = (sec.layer_conductance_lower_bound(), sec.layer_conductance());
            eprintln!("{name}: bound / layer solve = {:.3}", lb / q);
            assert!(lb <= q, "{name}: {lb} > {q}");
        }
        // Against the exact square-duct value, and a section without walls has none.
        for s in [2, 9] {
            assert!(square(s).layer_conductance_lower_bound() < 0.0351442537 * (s as f64).powi(4));
        }
        let open = Section { cells: vec![(0, 0), (0, 1)], walls: vec![[false; 4]; 2], image_sides: 0 };
        assert_eq!(open.layer_conductance_lower_bound(), f64::INFINITY);
    }

    #[test]
    fn a_translated_section_is_served_the_value_of_a_fresh_solve_to_the_bit() {
        // A staircase disc and its copy shifted by (17, −5): the copy, solved through the
        // workspaces that solved the disc, gets its own fresh value to the bit; a copy with one
        // wall edge opened is a different section and is solved afresh.
        let ws = SectionWorkspaces::new();
        let shifted =
            |sec: &Section| Section { cells: sec.cells.iter().map(|&(u, v)| (u + 17, v - 5)).collect(), ..sec.clone() };
        let (disc, copy) = (disc(6), shifted(&disc(6)));
        disc.layer_conductance_converged_in(&ws);
        let fresh = copy.layer_conductance_converged();
        assert_eq!(copy.layer_conductance_converged_in(&ws).to_bits(), fresh.to_bits());
        let mut opened = copy.clone();
        opened.walls[0][0] = false;
        let fresh_opened = opened.layer_conductance_converged();
        assert_ne!(fresh_opened, fresh);
        assert_eq!(opened.layer_conductance_converged_in(&ws).to_bits(), fresh_opened.to_bits());
        // The memo is read: with every remembered value doubled, both levels of the copy's
        // solve come back doubled, and so does its extrapolated value (exactly: ×2 is exact).
        ws.with(|space| space.sections.values_mut().for_each(|q| *q *= 2.0));
        assert_eq!(copy.layer_conductance_converged_in(&ws), 2.0 * fresh);
    }

    #[test]
    fn wall_free_piece_gets_the_circle_bound() {
        // A walled 3 × 3 duct plus a detached 2 × 2 patch with only open edges: the patch's
        // ∫ w dA is unbounded (pure Neumann), so the section gets the bound A²/(8π), A = 13.
        let mut sec = square(3);
        for (u, v) in [(5, 0), (5, 1), (6, 0), (6, 1)] {
            sec.cells.push((u, v));
            sec.walls.push([false; 4]);
        }
        assert!(sec.unbounded().is_infinite());
        assert_eq!(sec.stokes_conductance(), 13.0 * 13.0 / (8.0 * std::f64::consts::PI));
    }

    #[test]
    fn slab_with_open_sides_is_plane_poiseuille() {
        // Gap H = 6 between walls at v = 0 and v = 6, open (symmetry) at u = 0 and u = W:
        // per unit width q = H³/12, so Q = W H³/12 exactly (FD exact for a parabola).
        let (w, h) = (5, 6);
        let mut sec = Section::default();
        for u in 0..w {
            for v in 0..h {
                sec.cells.push((u, v));
                sec.walls.push([false, false, v == 0, v == h - 1]);
            }
        }
        let q = sec.unbounded();
        let exact = (w * h * h * h) as f64 / 12.0;
        assert!((q / exact - 1.0).abs() < 1e-8, "{q} vs {exact}");
        // The network value is bounded by the circle of equal area (open edges present).
        let bound = (w * h * w * h) as f64 / (8.0 * std::f64::consts::PI);
        assert_eq!(sec.stokes_conductance(), bound);
    }

    #[test]
    fn a_section_halved_by_an_image_face_gets_half_the_whole() {
        // A 12 × 12 window with solid only in its four corner cells (open edges elsewhere),
        // and its half u < 6, cut there by an image face (bit +u). Unbounded, the half's Q is
        // half the whole's by symmetry; the bound must keep that ratio where it bites.
        let window = |uhi: i32, sides: u8| {
            let mut sec = Section { image_sides: sides, ..Section::default() };
            for u in 0..uhi {
                for v in 0..12 {
                    let corner = (u == 0 || u == 11) && (v == 0 || v == 11);
                    if !corner {
                        sec.cells.push((u, v));
                        let near = |a: i32, b: i32| (a == 0 || a == 11) && (b == 0 || b == 11);
                        sec.walls.push([near(u - 1, v), near(u + 1, v), near(u, v - 1), near(u, v + 1)]);
                    }
                }
            }
            sec
        };
        let (whole, half) = (window(12, 0), window(6, 2));
        assert!((half.unbounded() / whole.unbounded() - 0.5).abs() < 1e-6);
        assert!(whole.stokes_conductance() < whole.unbounded(), "the bound must bite in this test");
        assert!((half.stokes_conductance() / whole.stokes_conductance() - 0.5).abs() < 1e-6);
        // Spanning the image between two opposite faces: no bound.
        assert_eq!(window(12, 1 | 2).open_edge_bound(), f64::INFINITY);
        // Without any wall the bound is the value: A²/(8π), twice that on one image face.
        let open = |sides: u8| Section {
            cells: vec![(0, 0), (0, 1), (1, 0), (1, 1)],
            walls: vec![[false; 4]; 4],
            image_sides: sides,
        };
        let circle = 16.0 / (8.0 * std::f64::consts::PI);
        assert!((open(0).stokes_conductance() / circle - 1.0).abs() < 1e-15);
        assert!((open(4).stokes_conductance() / circle - 2.0).abs() < 1e-15);
        // Spanning the image with a wall-free piece (cells 0..2) next to a walled one (5..7):
        // finite, the plain circle bound.
        let cells: Vec<(i32, i32)> = (0..8).filter(|u| !(3..5).contains(u)).map(|u| (u, 0)).collect();
        let walls = cells.iter().map(|&(u, _)| [false, false, u >= 5, false]).collect();
        let spanning = Section { cells, walls, image_sides: 1 | 2 };
        assert_eq!(spanning.stokes_conductance(), 36.0 / (8.0 * std::f64::consts::PI));
    }
}

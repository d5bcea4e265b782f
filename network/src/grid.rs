//! Dense 3-D voxel grids in C order (`[nz, ny, nx]`, x varies fastest) and the axis type.
//!
//! Every image in poresph, from the raw CT intensities to the pore labels, is a [`Grid`].
//! The linear index of voxel `(z, y, x)` is `(z * ny + y) * nx + x`, the same order as the
//! `.raw` files and TIFF stacks (page = z, row = y, column = x).

use serde::{Deserialize, Serialize};
use std::fmt;

/// A flow or image axis. Serialised as `"x"`, `"y"`, `"z"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Column direction, varies fastest in memory.
    X,
    /// Row direction.
    Y,
    /// Page (slice) direction, varies slowest in memory.
    Z,
}

impl Axis {
    /// The three axes in the order x, y, z.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// Position of this axis in a `[z, y, x]` dims array.
    pub fn dims_index(self) -> usize {
        match self {
            Axis::Z => 0,
            Axis::Y => 1,
            Axis::X => 2,
        }
    }

    /// Position of this axis in an `[x, y, z]` array (coordinates, lattice velocities).
    pub fn xyz_index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// Lower-case name, `"x"`, `"y"` or `"z"`.
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Axis {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "x" => Ok(Axis::X),
            "y" => Ok(Axis::Y),
            "z" => Ok(Axis::Z),
            other => Err(format!("unknown axis '{other}' (expected x, y or z)")),
        }
    }
}

/// Grid shape `[nz, ny, nx]` in voxels. Invariant: when built by [`Dims::new`], every extent is ≥ 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Dims {
    /// Number of slices (pages).
    pub nz: usize,
    /// Number of rows per slice.
    pub ny: usize,
    /// Number of columns per row.
    pub nx: usize,
}

impl Dims {
    /// Shape from `[nz, ny, nx]`; `None` if any extent is zero or the voxel count overflows.
    pub fn new(nz: usize, ny: usize, nx: usize) -> Option<Self> {
        if nz == 0 || ny == 0 || nx == 0 {
            return None;
        }
        nz.checked_mul(ny)?.checked_mul(nx)?;
        Some(Dims { nz, ny, nx })
    }

    /// As [`Dims::new`], with the reason for a refusal, for messages.
    pub fn checked(nz: usize, ny: usize, nx: usize) -> Result<Self, &'static str> {
        if nz == 0 || ny == 0 || nx == 0 {
            return Err("every extent must be ≥ 1");
        }
        Dims::new(nz, ny, nx).ok_or("the voxel count overflows a 64-bit integer")
    }

    /// Total number of voxels.
    pub fn len(&self) -> usize {
        self.nz * self.ny * self.nx
    }

    /// Always false for a valid shape; present for API symmetry with `len`.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `[nz, ny, nx]`.
    pub fn zyx(&self) -> [usize; 3] {
        [self.nz, self.ny, self.nx]
    }

    /// Extent along `axis` in voxels.
    pub fn extent(&self, axis: Axis) -> usize {
        self.zyx()[axis.dims_index()]
    }

    /// Linear index of voxel `(z, y, x)`. Caller guarantees the coordinates are in range.
    #[inline]
    pub fn index(&self, z: usize, y: usize, x: usize) -> usize {
        debug_assert!(z < self.nz && y < self.ny && x < self.nx);
        (z * self.ny + y) * self.nx + x
    }

    /// Coordinates `(z, y, x)` of a linear index.
    #[inline]
    pub fn coords(&self, i: usize) -> (usize, usize, usize) {
        let x = i % self.nx;
        let yz = i / self.nx;
        (yz / self.ny, yz % self.ny, x)
    }

    /// Number of voxels in one slice `ny * nx`.
    pub fn slice_len(&self) -> usize {
        self.ny * self.nx
    }
}

impl fmt::Display for Dims {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}x{}x{} (z,y,x)", self.nz, self.ny, self.nx)
    }
}

/// A dense voxel grid. Invariant: `data.len() == dims.len()`.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid<T> {
    dims: Dims,
    data: Vec<T>,
}

impl<T> Grid<T> {
    /// Wraps `data` (C order, x fastest); `None` if its length is not `dims.len()`.
    pub fn from_vec(dims: Dims, data: Vec<T>) -> Option<Self> {
        (data.len() == dims.len()).then_some(Grid { dims, data })
    }

    /// Grid of `dims` filled with `value`.
    pub fn filled(dims: Dims, value: T) -> Self
    where
        T: Clone,
    {
        Grid { dims, data: vec![value; dims.len()] }
    }

    /// As [`Grid::filled`], but `None` instead of aborting the process when the memory cannot
    /// be reserved: for shapes read from a file or typed by a user, which can ask for terabytes.
    /// The reservation is a probe released at once; the grid itself is then built by `vec!`,
    /// which for a zero `value` maps zeroed pages lazily, so a large shape that a short or
    /// corrupt file fails to fill costs no more than the data actually read.
    pub fn try_filled(dims: Dims, value: T) -> Option<Self>
    where
        T: Clone,
    {
        Vec::<T>::new().try_reserve_exact(dims.len()).ok()?;
        Some(Grid::filled(dims, value))
    }

    /// Grid whose voxel `(z, y, x)` is `f(z, y, x)`.
    pub fn from_fn(dims: Dims, mut f: impl FnMut(usize, usize, usize) -> T) -> Self {
        let mut data = Vec::with_capacity(dims.len());
        for z in 0..dims.nz {
            for y in 0..dims.ny {
                for x in 0..dims.nx {
                    data.push(f(z, y, x));
                }
            }
        }
        Grid { dims, data }
    }

    /// Shape of the grid.
    pub fn dims(&self) -> Dims {
        self.dims
    }

    /// Voxels in C order.
    pub fn as_slice(&self) -> &[T] {
        &self.data
    }

    /// Mutable voxels in C order.
    pub fn as_mut_slice(&mut self) -> &mut [T] {
        &mut self.data
    }

    /// Consumes the grid, returning its voxels.
    pub fn into_vec(self) -> Vec<T> {
        self.data
    }

    /// Voxel `(z, y, x)`.
    #[inline]
    pub fn get(&self, z: usize, y: usize, x: usize) -> &T {
        &self.data[self.dims.index(z, y, x)]
    }

    /// Mutable voxel `(z, y, x)`.
    #[inline]
    pub fn get_mut(&mut self, z: usize, y: usize, x: usize) -> &mut T {
        let i = self.dims.index(z, y, x);
        &mut self.data[i]
    }

    /// The grid with every voxel split into `n`³ voxels of its value (edge 1/`n` of the old),
    /// for solving on a finer lattice the same staircase geometry. `None` when `n` is 0, the
    /// refined shape overflows, or its memory cannot be reserved (`n`³ × the voxels).
    pub fn refined(&self, n: usize) -> Option<Grid<T>>
    where
        T: Clone,
    {
        let d = self.dims;
        let fine = Dims::new(d.nz.checked_mul(n)?, d.ny.checked_mul(n)?, d.nx.checked_mul(n)?)?;
        Vec::<T>::new().try_reserve_exact(fine.len()).ok()?;
        Some(Grid::from_fn(fine, |z, y, x| self.get(z / n, y / n, x / n).clone()))
    }

    /// New grid of the same shape with `f` applied to every voxel.
    pub fn map<U>(&self, f: impl Fn(&T) -> U + Sync + Send) -> Grid<U>
    where
        T: Sync,
        U: Send,
    {
        use rayon::prelude::*;
        Grid { dims: self.dims, data: self.data.par_iter().map(f).collect() }
    }
}

impl Grid<bool> {
    /// Number of `true` (pore) voxels.
    pub fn count_true(&self) -> usize {
        use rayon::prelude::*;
        self.data.par_iter().filter(|&&b| b).count()
    }

    /// Fraction of `true` voxels, in [0, 1].
    pub fn fraction_true(&self) -> f64 {
        self.count_true() as f64 / self.dims.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refined_grid_repeats_each_voxel_n_cubed_times() {
        let d = Dims::new(2, 3, 4).unwrap();
        let g = Grid::from_fn(d, |z, y, x| 100 * z + 10 * y + x);
        let f = g.refined(3).unwrap();
        assert_eq!(f.dims().zyx(), [6, 9, 12]);
        for i in 0..f.dims().len() {
            let (z, y, x) = f.dims().coords(i);
            assert_eq!(f.as_slice()[i], *g.get(z / 3, y / 3, x / 3));
        }
        assert_eq!(g.refined(1).unwrap().as_slice(), g.as_slice());
        assert!(g.refined(0).is_none());
        assert!(g.refined(usize::MAX / 2).is_none());
    }

    #[test]
    fn index_and_coords_round_trip() {
        let d = Dims::new(3, 4, 5).unwrap();
        for i in 0..d.len() {
            let (z, y, x) = d.coords(i);
            assert_eq!(d.index(z, y, x), i);
        }
        assert_eq!(d.index(1, 2, 3), (4 + 2) * 5 + 3);
    }

    #[test]
    fn zero_extent_is_rejected() {
        assert!(Dims::new(0, 4, 5).is_none());
        assert!(Dims::new(usize::MAX, 4, 5).is_none());
    }

    #[test]
    fn from_vec_checks_length() {
        let d = Dims::new(2, 2, 2).unwrap();
        assert!(Grid::from_vec(d, vec![0u8; 7]).is_none());
        assert!(Grid::from_vec(d, vec![0u8; 8]).is_some());
    }
}

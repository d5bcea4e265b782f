//! The simulation space: which axes are periodic, and minimum-image distances on them.

/// Periodic wrapping and minimum-image separation vectors in D dimensions.
///
/// Invariant: on a periodic axis the length L exceeds twice the kernel support, so the minimum
/// image is the only image within reach (checked in [`crate::Simulation::new`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Space<const D: usize> {
    /// Lower box corner (m); used on periodic axes only.
    pub min: [f64; D],
    /// Box length per axis (m); used on periodic axes only.
    pub len: [f64; D],
    /// Which axes wrap.
    pub periodic: [bool; D],
}

impl<const D: usize> Space<D> {
    /// A space with no periodic axis.
    pub fn open() -> Self {
        Space { min: [0.0; D], len: [0.0; D], periodic: [false; D] }
    }

    /// Separation a − b (m), minimum image on periodic axes. Loops should build
    /// [`Space::min_image`] once instead (this divides by L on every call).
    #[inline(always)]
    pub fn delta(&self, a: &[f64; D], b: &[f64; D]) -> [f64; D] {
        self.min_image().delta(a, b)
    }

    /// The branch-free minimum-image operator of this space, for hot pair loops (build it once
    /// per pass).
    #[inline(always)]
    pub fn min_image(&self) -> MinImage<D> {
        let mut len = [0.0; D];
        let mut inv_len = [0.0; D];
        let mut lo = [f64::NEG_INFINITY; D];
        let mut hi = [f64::INFINITY; D];
        for k in 0..D {
            if self.periodic[k] {
                len[k] = self.len[k];
                inv_len[k] = 1.0 / self.len[k];
                lo[k] = self.min[k];
                hi[k] = self.min[k] + self.len[k];
            }
        }
        MinImage { len, inv_len, lo, hi }
    }

    /// Maps a position into [min, min + L) on periodic axes.
    #[inline]
    pub fn wrap(&self, x: &mut [f64; D]) {
        for k in 0..D {
            if self.periodic[k] {
                let l = self.len[k];
                let mut u = x[k] - self.min[k];
                if !(0.0..l).contains(&u) {
                    u -= l * (u / l).floor();
                    // floor can round u up to exactly l for tiny negative u.
                    if u >= l {
                        u -= l;
                    }
                }
                x[k] = self.min[k] + u;
            }
        }
    }
}

/// Minimum-image separations without a branch per pair and axis (a compare on loaded data
/// becomes a branch on x86-64, mispredicted for the pairs across the box edge): x − L·n with
/// n = round(x/L) ∈ {−1, 0, 1}, rounded by the 1.5·2⁵² trick (SSE2 has no rounding
/// instruction). Open axes carry 1/L = 0, so n = 0 and x is returned unchanged. For |x| < L/2,
/// the only separations that matter (L ≥ 2 supports), this is bitwise the textbook
/// `if x > L/2 { x − L } else if x < −L/2 { x + L }`.
///
/// Most particles sit farther than the kernel support from every periodic face; for them
/// ([`MinImage::interior`]) the plain difference is already the minimum image of every pair
/// within the support, and the pair loops skip the wrap ([`MinImage::delta_if`]).
#[derive(Clone, Copy, Debug)]
pub struct MinImage<const D: usize> {
    len: [f64; D],
    inv_len: [f64; D],
    /// Periodic box faces (m); ∓∞ on open axes.
    lo: [f64; D],
    hi: [f64; D],
}

/// 1.5·2⁵²: for |y| < 2⁵¹, (y + ROUND) − ROUND is y rounded to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

impl<const D: usize> MinImage<D> {
    /// Separation a − b (m), minimum image on periodic axes.
    #[inline(always)]
    pub fn delta(&self, a: &[f64; D], b: &[f64; D]) -> [f64; D] {
        let mut d = [0.0; D];
        for k in 0..D {
            let x = a[k] - b[k];
            let n = (x * self.inv_len[k] + ROUND) - ROUND;
            d[k] = x - n * self.len[k];
        }
        d
    }

    /// True when the (wrapped) point x is at least `reach` (m) from every periodic face: then
    /// every particle within `reach` of x lies inside the box at its true position, so
    /// a − b needs no wrap for those pairs.
    #[inline(always)]
    pub fn interior(&self, x: &[f64; D], reach: f64) -> bool {
        (0..D).all(|k| x[k] - self.lo[k] >= reach && self.hi[k] - x[k] >= reach)
    }

    /// True when the (wrapped) point x is closer than `reach` (m) to a periodic face of `axis`
    /// (never on an open axis). Only then can a pair within `reach` of x straddle that face.
    #[inline(always)]
    pub fn near_face(&self, x: &[f64; D], axis: usize, reach: f64) -> bool {
        x[axis] - self.lo[axis] < reach || self.hi[axis] - x[axis] < reach
    }

    /// [`MinImage::delta`] when `WRAP`, else the plain difference a − b, which equals it for
    /// pairs within `reach` of an [`interior`](MinImage::interior) point a. Pairs farther
    /// apart get a wrong separation, so callers use this only where such pairs contribute
    /// exactly nothing (beyond the kernel support).
    #[inline(always)]
    pub fn delta_if<const WRAP: bool>(&self, a: &[f64; D], b: &[f64; D]) -> [f64; D] {
        if WRAP {
            self.delta(a, b)
        } else {
            let mut d = [0.0; D];
            for k in 0..D {
                d[k] = a[k] - b[k];
            }
            d
        }
    }
}

/// |d|² for a separation vector.
#[inline(always)]
pub fn norm2<const D: usize>(d: &[f64; D]) -> f64 {
    d.iter().map(|x| x * x).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_image_and_wrap() {
        let s = Space::<2> { min: [0.0, -1.0], len: [1.0, 2.0], periodic: [true, false] };
        let d = s.delta(&[0.95, 0.0], &[0.05, 0.5]);
        assert!((d[0] + 0.1).abs() < 1e-12 && (d[1] + 0.5).abs() < 1e-12);
        let mut x = [-0.25, 5.0];
        s.wrap(&mut x);
        assert!((x[0] - 0.75).abs() < 1e-12 && x[1] == 5.0);
        let mut x = [2.0, 0.0];
        s.wrap(&mut x);
        assert!(x[0].abs() < 1e-12);
        let mut x = [-1e-18, 0.0];
        s.wrap(&mut x);
        assert!((0.0..1.0).contains(&x[0]));
    }
}

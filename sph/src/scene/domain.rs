//! The simulation box: an axis-aligned cell `[0, size_i)` per axis, each axis either periodic
//! or closed by solid outside the box ("walled").

/// Axis-aligned box `[0, size[i])` in metres; periodic axes wrap, walled axes are solid outside.
///
/// Invariant (checked by [`Domain::new`]): every size is finite and positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain<const D: usize> {
    /// Edge lengths in metres.
    pub size: [f64; D],
    /// `true` where the axis is periodic; `false` where solid lies outside the box.
    pub periodic: [bool; D],
}

impl<const D: usize> Domain<D> {
    /// A box; `None` when a size is not a finite positive length.
    pub fn new(size: [f64; D], periodic: [bool; D]) -> Option<Self> {
        size.iter().all(|s| s.is_finite() && *s > 0.0).then_some(Domain { size, periodic })
    }

    /// Volume (area in 2-D) of the box in m^D, solid included.
    pub fn volume(&self) -> f64 {
        self.size.iter().product()
    }

    /// Cross-section normal to `axis` in m^(D-1), solid included (`A_box` of ground-truth.md §3).
    pub fn cross_section(&self, axis: usize) -> f64 {
        self.volume() / self.size[axis]
    }

    /// Maps `p` into the box along periodic axes; walled axes are left unchanged.
    pub fn wrap(&self, mut p: [f64; D]) -> [f64; D] {
        for i in 0..D {
            if self.periodic[i] {
                p[i] = p[i].rem_euclid(self.size[i]);
            }
        }
        p
    }

    /// Whether `p` lies outside the box along a walled axis (that region is solid).
    pub fn beyond_walls(&self, p: [f64; D]) -> bool {
        (0..D).any(|i| !self.periodic[i] && (p[i] < 0.0 || p[i] > self.size[i]))
    }

    /// Centre of the box.
    pub fn centre(&self) -> [f64; D] {
        self.size.map(|s| 0.5 * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_only_periodic_axes() {
        let d = Domain::new([1.0, 2.0], [true, false]).unwrap();
        assert_eq!(d.wrap([-0.25, -0.5]), [0.75, -0.5]);
        assert!(d.beyond_walls([0.5, -0.1]));
        assert!(!d.beyond_walls([7.0, 1.0]));
        assert!(Domain::new([1.0, f64::NAN], [true, true]).is_none());
        assert_eq!(d.cross_section(0), 2.0);
    }
}

//! Straight channels along one axis: a slit between parallel plates, a circular tube and a
//! rectangular duct. Each is solid outside its cross-section and uniform along `axis`.

use super::Occupancy;

/// Slit of width `gap` between two plates normal to `normal` (solid outside `[lo, hi]`).
#[derive(Clone, Copy, Debug)]
pub struct Plates {
    /// Axis normal to the plates.
    pub normal: usize,
    /// Lower fluid bound along `normal` in metres.
    pub lo: f64,
    /// Upper fluid bound along `normal` in metres.
    pub hi: f64,
}

impl Plates {
    /// Slit of width `gap` (m) centred at `centre` (m) along `normal`.
    pub fn centred(normal: usize, centre: f64, gap: f64) -> Self {
        Plates { normal, lo: centre - 0.5 * gap, hi: centre + 0.5 * gap }
    }
}

impl<const D: usize> Occupancy<D> for Plates {
    fn is_solid(&self, p: [f64; D]) -> bool {
        p[self.normal] < self.lo || p[self.normal] > self.hi
    }
}

/// Circular tube of `radius` (m) along `axis` through `centre`: solid where the distance to the
/// axis line exceeds the radius.
#[derive(Clone, Copy, Debug)]
pub struct Tube<const D: usize> {
    /// Flow axis.
    pub axis: usize,
    /// A point on the tube axis (m).
    pub centre: [f64; D],
    /// Radius (m).
    pub radius: f64,
}

impl<const D: usize> Occupancy<D> for Tube<D> {
    fn is_solid(&self, p: [f64; D]) -> bool {
        let r2: f64 = (0..D).filter(|&i| i != self.axis).map(|i| (p[i] - self.centre[i]).powi(2)).sum();
        r2 > self.radius * self.radius
    }
}

/// Rectangular duct along `axis`: fluid where `|p_i - centre_i| <= half_width_i` on every
/// transverse axis (the entry for `axis` is ignored).
#[derive(Clone, Copy, Debug)]
pub struct Duct<const D: usize> {
    /// Flow axis.
    pub axis: usize,
    /// Centre of the cross-section (m).
    pub centre: [f64; D],
    /// Half side lengths (m).
    pub half_width: [f64; D],
}

impl<const D: usize> Occupancy<D> for Duct<D> {
    fn is_solid(&self, p: [f64; D]) -> bool {
        (0..D).any(|i| i != self.axis && (p[i] - self.centre[i]).abs() > self.half_width[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channels_classify_points() {
        let p = Plates::centred(1, 0.5, 0.5);
        assert!(!Occupancy::<2>::is_solid(&p, [9.0, 0.5]));
        assert!(Occupancy::<2>::is_solid(&p, [0.0, 0.8]));
        let t = Tube { axis: 0, centre: [0.0, 1.0, 1.0], radius: 0.5 };
        assert!(!t.is_solid([3.0, 1.3, 1.3]));
        assert!(t.is_solid([3.0, 1.4, 1.4]));
        let d = Duct { axis: 0, centre: [0.0, 1.0, 1.0], half_width: [0.0, 0.5, 0.25] };
        assert!(!d.is_solid([5.0, 1.45, 1.2]));
        assert!(d.is_solid([5.0, 1.45, 1.3]));
    }
}

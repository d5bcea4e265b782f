//! The simulation box: an axis-aligned box `[min, max)` per axis, each axis either periodic or
//! closed by solid outside the box ("walled").
//!
//! One type for the solver ([`SimConfig::domain`](crate::SimConfig::domain)) and the scenes
//! ([`PoreSpace`](crate::scene::PoreSpace)). Its corners are `Vec`s so a config deserialises
//! from TOML/JSON without knowing the dimension; the position methods take `[f64; D]` and read
//! the first D axes, so a domain must have D entries per field ([`Domain::validate`]).

use serde::{Deserialize, Serialize};

use crate::error::SphError;
use crate::problem::{finite_vector, ConfigProblem};

/// The box: lower and upper corners (m) and which axes wrap.
///
/// Its volume (solid included) defines the superficial velocity q = Σ_f V_f v_f / V_box, so for
/// a porous sample give the whole sample box. On periodic axes the particles live in
/// [min, max); on walled axes solid lies outside the box.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Domain {
    /// Lower corner (m), length D.
    pub min: Vec<f64>,
    /// Upper corner (m), length D.
    pub max: Vec<f64>,
    /// Which axes are periodic, length D.
    pub periodic: Vec<bool>,
}

impl Domain {
    /// The box `[0, size)`; `None` when a size is not a finite positive length.
    pub fn new<const D: usize>(size: [f64; D], periodic: [bool; D]) -> Option<Self> {
        size.iter().all(|s| s.is_finite() && *s > 0.0).then(|| Domain {
            min: vec![0.0; D],
            max: size.to_vec(),
            periodic: periodic.to_vec(),
        })
    }

    /// Number of axes.
    pub fn dim(&self) -> usize {
        self.min.len()
    }

    /// Edge length along `axis` (m).
    pub fn size(&self, axis: usize) -> f64 {
        self.max[axis] - self.min[axis]
    }

    /// Volume (area in 2-D) of the box in m^D, solid included.
    pub fn volume(&self) -> f64 {
        (0..self.dim()).map(|i| self.size(i)).product()
    }

    /// Cross-section normal to `axis` in m^(D-1), solid included (`A_box` of ground-truth.md §3).
    pub fn cross_section(&self, axis: usize) -> f64 {
        self.volume() / self.size(axis)
    }

    /// Maps `p` into `[min, max)` along periodic axes; walled axes are left unchanged.
    pub fn wrap<const D: usize>(&self, mut p: [f64; D]) -> [f64; D] {
        for i in 0..D {
            if self.periodic[i] {
                p[i] = self.min[i] + (p[i] - self.min[i]).rem_euclid(self.size(i));
            }
        }
        p
    }

    /// Whether `p` lies outside the box along a walled axis (that region is solid).
    pub fn beyond_walls<const D: usize>(&self, p: [f64; D]) -> bool {
        (0..D).any(|i| !self.periodic[i] && (p[i] < self.min[i] || p[i] > self.max[i]))
    }

    /// Centre of the box.
    pub fn centre<const D: usize>(&self) -> [f64; D] {
        std::array::from_fn(|i| 0.5 * (self.min[i] + self.max[i]))
    }

    /// Checks a `dim`-dimensional box: `dim` finite corners and flags, max > min on every axis.
    pub fn validate(&self, dim: usize) -> Result<(), SphError> {
        finite_vector("domain.min", &self.min, dim)?;
        finite_vector("domain.max", &self.max, dim)?;
        if self.periodic.len() != dim {
            let problem = ConfigProblem::Components { expected: dim, got: self.periodic.len() };
            return Err(SphError::config("domain.periodic", problem));
        }
        if self.min.iter().zip(&self.max).any(|(a, b)| b <= a) {
            return Err(SphError::config("domain", ConfigProblem::EmptyBox));
        }
        Ok(())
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
        assert_eq!(d.centre(), [0.5, 1.0]);
    }

    #[test]
    fn a_shifted_box_wraps_into_its_own_corners() {
        let d = Domain { min: vec![-1.0, 2.0], max: vec![1.0, 3.0], periodic: vec![true, true] };
        assert_eq!(d.wrap([1.5, 1.75]), [-0.5, 2.75]);
        assert_eq!(d.volume(), 2.0);
        d.validate(2).unwrap();
        assert!(matches!(
            d.validate(3),
            Err(SphError::Config(crate::problem::ConfigError { field: "domain.min", .. }))
        ));
    }
}

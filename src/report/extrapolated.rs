//! A Richardson-extrapolated permeability as the reports write it (m² and mD).

use poresph_lbm::convergence::Extrapolation;
use poresph_network::permeability::millidarcy;
use serde::Serialize;

/// k∞ of a convergence study in SI, with its observed order and uncertainty.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Extrapolated {
    /// Observed order p of k(N) = k∞ + C N^(−p).
    pub order: f64,
    /// k∞ (m²).
    pub m2: f64,
    /// k∞ (mD).
    #[serde(rename = "mD")]
    pub md: f64,
    /// Roache's grid convergence index of the finest level: the relative uncertainty of its k.
    pub gci: f64,
}

impl From<&Extrapolation> for Extrapolated {
    /// From an extrapolation whose `limit` is in m².
    fn from(e: &Extrapolation) -> Self {
        Extrapolated { order: e.order, m2: e.limit, md: millidarcy(e.limit), gci: e.gci }
    }
}

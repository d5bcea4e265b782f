//! The best reference permeability available for an axis: an analytic or tabulated value
//! where the sample has one (the sidecar's `analytic.per_axis_m2`, written by
//! `poresph generate`, valid for the whole image only), else a direct solve extrapolated in its
//! resolution (lattice Boltzmann first), else the finest direct solve.

use crate::io::sidecar::Sidecar;
use poresph_network::grid::Axis;
use serde::Serialize;
use std::collections::BTreeMap;

/// Where a reference comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReferenceSource {
    /// Exact or published value of the generated geometry (sidecar).
    Analytic,
    /// Lattice Boltzmann, Richardson-extrapolated from its three finest lattices.
    LbmExtrapolated,
    /// SPH, Richardson-extrapolated from its three finest resolutions.
    SphExtrapolated,
    /// The finest lattice Boltzmann solve (not shown converged).
    LbmFinest,
    /// The finest SPH run (not shown converged).
    SphFinest,
}

impl std::fmt::Display for ReferenceSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ReferenceSource::Analytic => "analytic",
            ReferenceSource::LbmExtrapolated => "lattice Boltzmann, extrapolated",
            ReferenceSource::SphExtrapolated => "SPH, extrapolated",
            ReferenceSource::LbmFinest => "finest lattice Boltzmann",
            ReferenceSource::SphFinest => "finest SPH",
        })
    }
}

/// A reference permeability.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reference {
    /// k (m²).
    pub m2: f64,
    /// k (mD).
    #[serde(rename = "mD")]
    pub md: f64,
    /// Which kind of value it is.
    pub source: ReferenceSource,
    /// What exactly (formula, or the levels it comes from).
    pub detail: String,
    /// Relative uncertainty, where known (the GCI of an extrapolation).
    pub uncertainty: Option<f64>,
}

/// A candidate for the reference, with its rank order given by its source.
pub struct Candidate {
    /// k (m²).
    pub m2: f64,
    /// Its kind.
    pub source: ReferenceSource,
    /// Its detail.
    pub detail: String,
    /// Its uncertainty.
    pub uncertainty: Option<f64>,
}

/// The best of `candidates`: analytic before extrapolated (lattice Boltzmann before SPH) before
/// finest; positive finite values only.
pub fn best(candidates: Vec<Candidate>) -> Option<Reference> {
    let rank = |s: ReferenceSource| match s {
        ReferenceSource::Analytic => 0,
        ReferenceSource::LbmExtrapolated => 1,
        ReferenceSource::SphExtrapolated => 2,
        ReferenceSource::LbmFinest => 3,
        ReferenceSource::SphFinest => 4,
    };
    candidates.into_iter().filter(|c| c.m2.is_finite() && c.m2 > 0.0).min_by_key(|c| rank(c.source)).map(|c| {
        Reference {
            m2: c.m2,
            md: poresph_network::permeability::millidarcy(c.m2),
            source: c.source,
            detail: c.detail,
            uncertainty: c.uncertainty,
        }
    })
}

/// The exact k (m²) per axis and its formula from a sidecar's `analytic` record
/// (`per_axis_m2`, `formula`), as `poresph generate` writes it; empty without one.
pub fn analytic_per_axis(sidecar: &Sidecar) -> BTreeMap<Axis, (f64, String)> {
    let Some(a) = sidecar.extra.get("analytic").filter(|a| !a.is_null()) else { return BTreeMap::new() };
    let formula = a["formula"].as_str().unwrap_or("analytic").to_string();
    Axis::ALL
        .iter()
        .filter_map(|&axis| a["per_axis_m2"][axis.name()].as_f64().map(|k| (axis, (k, formula.clone()))))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_beats_extrapolated_beats_finest() {
        let c = |m2: f64, source| Candidate { m2, source, detail: String::new(), uncertainty: None };
        let r = best(vec![c(3.0, ReferenceSource::LbmFinest), c(2.0, ReferenceSource::SphExtrapolated)]).unwrap();
        assert_eq!((r.m2, r.source), (2.0, ReferenceSource::SphExtrapolated));
        let r = best(vec![c(f64::NAN, ReferenceSource::Analytic), c(3.0, ReferenceSource::LbmFinest)]).unwrap();
        assert_eq!(r.source, ReferenceSource::LbmFinest);
        assert!(best(vec![]).is_none());
    }
}

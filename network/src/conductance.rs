//! Conduit conductances: pore₁ half – throat – pore₂ half in series, g = 1 / Σ Lᵢ/gᵢ′,
//! where gᵢ′ is a segment's conductance per unit length (voxel⁴, viscosity 1) given by the
//! chosen [`ConductanceModel`]. Boundary conduits (pore centre → image face) have one segment.
//!
//! Segment sections. The throat segment is the interface section itself (area A_t, wetted
//! perimeter P_t, exact Stokes ∫w dA from [`section`](crate::extract::section)). A pore
//! segment is that same section magnified to the pore's mean cross-section
//! A_p = max(V / extent along the throat axis, A_t): the pore is at least as open as its
//! throat, and a uniform channel cut into several regions gets A_p = A_t in every segment, so
//! its resistances add up to exactly L / g′_section whatever the cut. Magnifying by
//! s = √(A_p/A_t) scales A by s², P by s and ∫w dA by s⁴.
//!
//! Electrical (formation factor) conductance per unit length is the segment area A
//! (unit fluid conductivity).

use crate::extract::{FaceContact, Network};

/// How a segment's hydraulic conductance per unit length follows from its section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConductanceModel {
    /// Default. ∫w dA of ∇²w = −1 solved on the voxel section itself (walls where the voxel
    /// across is solid): the exact Stokes conductance of the voxelised cross-section.
    VoxelStokes,
    /// Hagen–Poiseuille on the cylinder of equal area: g′ = π r⁴/8 = A²/(8π).
    HagenPoiseuille,
    /// Patzek & Silin 2001 / Valvatne & Blunt 2004: g′ = κ A² G with G = A/P² and
    /// κ = 0.6 (triangle, G ≤ √3/36), 0.5623 (square, G ≤ 0.07), 0.5 (circle).
    ShapeFactor,
    /// The seed's form g′ = Γ = 4 α π r_eff² r_h², r_eff² = A/π, r_h = A/P. With α = 1 this is
    /// 8× Hagen–Poiseuille for a circle (Γ = π r⁴); α is the user's calibration.
    Seed {
        /// Prefactor α (1 by default).
        alpha: f64,
    },
}

impl std::str::FromStr for ConductanceModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "voxel-stokes" => Ok(ConductanceModel::VoxelStokes),
            "hagen-poiseuille" => Ok(ConductanceModel::HagenPoiseuille),
            "shape-factor" => Ok(ConductanceModel::ShapeFactor),
            "seed" => Ok(ConductanceModel::Seed { alpha: 1.0 }),
            other => match other.strip_prefix("seed:").map(str::parse::<f64>) {
                Some(Ok(a)) if a.is_finite() && a > 0.0 => Ok(ConductanceModel::Seed { alpha: a }),
                _ => Err(format!(
                    "unknown conductance model '{other}' (expected voxel-stokes, hagen-poiseuille, shape-factor, seed or seed:ALPHA)"
                )),
            },
        }
    }
}

impl ConductanceModel {
    /// Name as accepted by `FromStr`.
    pub fn name(&self) -> String {
        match self {
            ConductanceModel::VoxelStokes => "voxel-stokes".into(),
            ConductanceModel::HagenPoiseuille => "hagen-poiseuille".into(),
            ConductanceModel::ShapeFactor => "shape-factor".into(),
            ConductanceModel::Seed { alpha } => format!("seed:{alpha}"),
        }
    }

    /// g′ (voxel⁴) of a section with area `a`, wetted perimeter `p` and Stokes integral `stokes`.
    pub fn per_length(&self, a: f64, p: f64, stokes: f64) -> f64 {
        use std::f64::consts::PI;
        if a <= 0.0 {
            return 0.0;
        }
        match *self {
            ConductanceModel::VoxelStokes => stokes,
            ConductanceModel::HagenPoiseuille => a * a / (8.0 * PI),
            ConductanceModel::ShapeFactor => {
                let g = a / (p * p);
                let kappa = if g <= 3f64.sqrt() / 36.0 {
                    0.6
                } else if g <= 0.07 {
                    0.5623
                } else {
                    0.5
                };
                kappa * a * a * g
            }
            ConductanceModel::Seed { alpha } => {
                let rh = a / p;
                4.0 * alpha * PI * (a / PI) * rh * rh
            }
        }
    }
}

/// What a conductance is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    /// Viscous flow (the chosen model), voxel³ for μ = 1.
    Hydraulic,
    /// Ionic conduction, σ_fluid = 1: g′ = A, voxel units.
    Electrical,
}

/// Series sum of segments `(length, a, p, stokes)`; zero-length segments add nothing.
fn series(model: &ConductanceModel, kind: Transport, segs: &[(f64, f64, f64, f64)]) -> f64 {
    let mut r = 0.0;
    for &(l, a, p, s) in segs {
        if l <= 0.0 {
            continue;
        }
        let g = match kind {
            Transport::Hydraulic => model.per_length(a, p, s),
            Transport::Electrical => a,
        };
        if g <= 0.0 {
            return 0.0;
        }
        r += l / g;
    }
    if r > 0.0 {
        1.0 / r
    } else {
        0.0
    }
}

/// A section magnified to area `ap` (≥ a): `(area, perimeter, stokes)`.
fn magnified(a: f64, p: f64, stokes: f64, ap: f64) -> (f64, f64, f64) {
    let s2 = ap.max(a) / a;
    (a * s2, p * s2.sqrt(), stokes * s2 * s2)
}

/// Conductance of every throat conduit (voxel units: voxel³ hydraulic for μ = 1, voxel electrical).
pub fn throat_conductances(net: &Network, model: &ConductanceModel, kind: Transport) -> Vec<f64> {
    let t = &net.throats;
    (0..t.len())
        .map(|i| {
            let [p1, p2] = t.conns[i];
            let (a, p, s) = (t.area[i], t.perimeter[i], t.stokes[i]);
            let [l1, lt, l2] = t.conduit_lengths[i];
            let (a1, pp1, s1) = magnified(a, p, s, net.pores.mean_section(p1 as usize, t.axis[i]));
            let (a2, pp2, s2) = magnified(a, p, s, net.pores.mean_section(p2 as usize, t.axis[i]));
            series(model, kind, &[(l1, a1, pp1, s1), (lt, a, p, s), (l2, a2, pp2, s2)])
        })
        .collect()
}

/// Conductance of the boundary conduit of a face contact (same units as [`throat_conductances`]).
pub fn contact_conductance(net: &Network, c: &FaceContact, model: &ConductanceModel, kind: Transport) -> f64 {
    let ap = net.pores.mean_section(c.pore as usize, c.face.axis);
    let (a, p, s) = magnified(c.area, c.perimeter, c.stokes, ap);
    // A pore whose centroid sits on the face plane still has the half-voxel layer to cross.
    series(model, kind, &[(c.length.max(0.5), a, p, s)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn models_agree_on_a_circle_where_they_should() {
        use std::f64::consts::PI;
        let r: f64 = 3.0;
        let (a, p) = (PI * r * r, 2.0 * PI * r);
        let hp = PI * r.powi(4) / 8.0;
        assert!((ConductanceModel::HagenPoiseuille.per_length(a, p, 0.0) / hp - 1.0).abs() < 1e-12);
        // Shape factor of a circle is 1/(4π) > 0.07 → κ = 1/2, which is Hagen–Poiseuille.
        assert!((ConductanceModel::ShapeFactor.per_length(a, p, 0.0) / hp - 1.0).abs() < 1e-12);
        // Seed with α = 1 is 8× HP on a circle (documented).
        assert!((ConductanceModel::Seed { alpha: 1.0 }.per_length(a, p, 0.0) / hp - 8.0).abs() < 1e-12);
    }

    #[test]
    fn series_of_equal_segments_is_length_over_g() {
        let g = series(&ConductanceModel::VoxelStokes, Transport::Hydraulic, &[(2.0, 4.0, 8.0, 3.0), (1.0, 4.0, 8.0, 3.0), (5.0, 4.0, 8.0, 3.0)]);
        assert!((g - 3.0 / 8.0).abs() < 1e-15);
    }

    #[test]
    fn parses_names() {
        assert_eq!("seed:0.125".parse::<ConductanceModel>().unwrap(), ConductanceModel::Seed { alpha: 0.125 });
        assert!("poiseuille".parse::<ConductanceModel>().is_err());
    }
}

//! Exact and tabulated permeabilities of ideal porous geometries, shared by the voxel
//! generators (`poresph generate`), the pore-network tests and the SPH scenes, so every check
//! in the project compares against one transcription of the published values.
//!
//! Pure geometry math, no units of their own: lengths in any unit ℓ give permeability in ℓ²
//! (voxel units in, voxel² out; metres in, m² out). "Box" means the periodic cell cross-section,
//! solid included, so every value is a Darcy (superficial-velocity) permeability.
//! Formulas and tables: `../shared/reference/ground-truth.md` (sections 1–3), whose values are
//! embedded below with their provenance; nothing here reads files. Solute transport
//! (Ogata–Banks, the network chain, closed-vessel moments, Taylor–Aris) is in [`ade`];
//! elastic-solid references (cantilever plate, Lamé cylinder, Hooke, Turek–Hron) in [`elastic`].
#![warn(missing_docs)]

pub mod ade;
pub mod elastic;
pub mod voxel_section;

/// Hagen–Poiseuille tube of radius `r` in a periodic box of cross-section `box_area`:
/// k = π r⁴ / (8 A_box) along the tube axis (Q = π r⁴ G / (8 μ); k = Q μ / (G A_box)). Exact.
pub fn tube(r: f64, box_area: f64) -> f64 {
    std::f64::consts::PI * r.powi(4) / (8.0 * box_area)
}

/// Flow rate coefficient of a square duct, Q = C s⁴ G / μ (ground-truth.md §3, V2: series and
/// Richardson-extrapolated finite differences agree to 1.4e-8).
pub const SQUARE_DUCT_Q_COEFF: f64 = 0.035_144_253_7;

/// Square duct of side `s` in a periodic box of cross-section `box_area`:
/// k = 0.0351442537 s⁴ / A_box along the duct axis. Exact (series solution).
pub fn square_duct(s: f64, box_area: f64) -> f64 {
    SQUARE_DUCT_Q_COEFF * s.powi(4) / box_area
}

/// Q μ / G of a `w` × `h` rectangular duct (ℓ⁴), the series of ground-truth.md §3 [EX]:
/// (H³ W / 12) [1 − (192 H / (π⁵ W)) Σ_{n odd} tanh(nπW / (2H)) / n⁵] with W ≥ H.
/// Terms up to n = 199 (remainder below 1e-11 relative). For a square this is
/// [`SQUARE_DUCT_Q_COEFF`] s⁴.
pub fn rectangular_duct_flux(w: f64, h: f64) -> f64 {
    use std::f64::consts::PI;
    let (w, h) = if w >= h { (w, h) } else { (h, w) };
    let sum: f64 = (1..200)
        .step_by(2)
        .map(|n| {
            let n = n as f64;
            (n * PI * w / (2.0 * h)).tanh() / n.powi(5)
        })
        .sum();
    h.powi(3) * w / 12.0 * (1.0 - 192.0 * h / (PI.powi(5) * w) * sum)
}

/// Rectangular duct `w` × `h` in a periodic box of cross-section `box_area`:
/// k = Q μ / (G A_box) along the duct axis. Exact (series solution).
pub fn rectangular_duct(w: f64, h: f64, box_area: f64) -> f64 {
    rectangular_duct_flux(w, h) / box_area
}

/// Stack of parallel plates, gap `h`, period `period` (gap plus solid layer):
/// k = h³ / (12 P) along the plates, 0 across. Exact (plane Poiseuille flow).
pub fn parallel_plates(h: f64, period: f64) -> f64 {
    h.powi(3) / (12.0 * period)
}

/// Start-up plane Couette flow (Morris, Fox & Zhu 1997 eq. 22): fluid at rest in the gap
/// `0 ≤ y ≤ gap` when, at t = 0, the plate at y = gap starts sliding at `u_wall` (the plate at
/// y = 0 stays at rest). Velocity along the plates at height `y` and time `t`:
/// u = U y/H + Σ_{n≥1} 2U(−1)ⁿ/(nπ) sin(nπy/H) exp(−ν n²π² t/H²). Exact; summed to n = 1999,
/// so for νt/H² ≥ 1e-5 the omitted terms are below exp(−390) U. `t = f64::INFINITY` gives the
/// steady profile U y/H.
pub fn couette_velocity(y: f64, t: f64, u_wall: f64, nu: f64, gap: f64) -> f64 {
    use std::f64::consts::PI;
    let mut u = u_wall * y / gap;
    if t.is_infinite() {
        return u;
    }
    for n in 1..2000 {
        let m = n as f64;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        u +=
            2.0 * u_wall * sign / (m * PI) * (m * PI * y / gap).sin() * (-nu * m * m * PI * PI * t / (gap * gap)).exp();
    }
    u
}

/// Monotone piecewise-cubic Hermite interpolation (PCHIP, Fritsch & Carlson 1980, with the
/// Fritsch–Butland harmonic-mean slopes) through `(xs[i], ys[i])`, `xs` strictly increasing;
/// `None` outside `[xs[0], xs[n−1]]`. Shape preserving: no overshoot between table values.
fn pchip(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let n = xs.len();
    if n < 2 || !(x >= xs[0] && x <= xs[n - 1]) {
        return None;
    }
    let h = |i: usize| xs[i + 1] - xs[i];
    let d = |i: usize| (ys[i + 1] - ys[i]) / h(i);
    let slope = |i: usize| {
        if i == 0 {
            d(0)
        } else if i == n - 1 {
            d(n - 2)
        } else if d(i - 1) * d(i) <= 0.0 {
            0.0
        } else {
            let (w1, w2) = (2.0 * h(i) + h(i - 1), h(i) + 2.0 * h(i - 1));
            (w1 + w2) / (w1 / d(i - 1) + w2 / d(i))
        }
    };
    let i = xs.partition_point(|&xi| xi <= x).clamp(1, n - 1) - 1;
    let s = (x - xs[i]) / h(i);
    let (s2, s3) = (s * s, s * s * s);
    Some(
        (2.0 * s3 - 3.0 * s2 + 1.0) * ys[i]
            + (s3 - 2.0 * s2 + s) * h(i) * slope(i)
            + (-2.0 * s3 + 3.0 * s2) * ys[i + 1]
            + (s3 - s2) * h(i) * slope(i + 1),
    )
}

/// Interpolates `table` of `(c, k/L²)` after mapping each point to `(X(c), Y(c, k))`, where the
/// curve is smooth and close to linear; `unmap` turns the interpolated `Y` back into k/L².
fn interpolate(
    table: &[(f64, f64)],
    c: f64,
    x_of: impl Fn(f64) -> f64,
    y_of: impl Fn(f64, f64) -> f64,
    unmap: impl Fn(f64, f64) -> f64,
) -> Option<f64> {
    let xs: Vec<f64> = table.iter().map(|&(c, _)| x_of(c)).collect();
    let ys: Vec<f64> = table.iter().map(|&(c, k)| y_of(c, k)).collect();
    pchip(&xs, &ys, x_of(c)).map(|y| unmap(c, y))
}

/// Cubic Bravais lattices of equal spheres, in units of the cubic cell side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CubicLattice {
    /// Simple cubic: one sphere per cell.
    Sc,
    /// Body-centred cubic: two per cell (corner and body centre).
    Bcc,
    /// Face-centred cubic: four per cell (corner and the three face centres).
    Fcc,
}

impl CubicLattice {
    /// Sphere centres of the conventional cell, one at the origin, as fractions of the side:
    /// SC (0,0,0); BCC adds (½,½,½); FCC adds (0,½,½), (½,0,½), (½,½,0).
    pub fn basis(self) -> &'static [[f64; 3]] {
        match self {
            CubicLattice::Sc => &[[0.0, 0.0, 0.0]],
            CubicLattice::Bcc => &[[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]],
            CubicLattice::Fcc => &[[0.0, 0.0, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5], [0.5, 0.5, 0.0]],
        }
    }

    /// The [`basis`](Self::basis) translated by `origin` (fractions of the side) and wrapped
    /// into [0, 1) on every axis: where the centres sit when the lattice point at the origin
    /// is placed at `origin` in the cell. Order as in `basis`.
    pub fn sites(self, origin: [f64; 3]) -> impl Iterator<Item = [f64; 3]> {
        self.basis().iter().map(move |b| std::array::from_fn(|i| (b[i] + origin[i]).rem_euclid(1.0)))
    }

    /// Spheres per cubic cell: 1, 2, 4.
    pub fn spheres_per_cell(self) -> u32 {
        self.basis().len() as u32
    }

    /// Solid fraction at which neighbouring spheres touch: π/6, √3π/8, √2π/6.
    pub fn touching_fraction(self) -> f64 {
        use std::f64::consts::PI;
        match self {
            CubicLattice::Sc => PI / 6.0,
            CubicLattice::Bcc => 3f64.sqrt() * PI / 8.0,
            CubicLattice::Fcc => 2f64.sqrt() * PI / 6.0,
        }
    }
}

/// Radius over cell side of `n` spheres per cubic cell at solid fraction `c`: (3c/(4πn))^{1/3}.
pub fn sphere_radius_over_cell(c: f64, spheres_per_cell: u32) -> f64 {
    (3.0 * c / (4.0 * std::f64::consts::PI * spheres_per_cell as f64)).cbrt()
}

/// Sangani & Acrivos 1982 (IJMF 8:343, eq. 60) coefficients q_s of K = Σ q_s χ^s,
/// χ = (c / (π/6))^{1/3}, as transcribed in ground-truth.md §1.2 (from waLBerla's
/// `DragForceSphereMEM.cpp`).
const SA_SC_SERIES: [f64; 31] = [
    1.000000, 1.418649, 2.012564, 2.331523, 2.564809, 2.584787, 2.873609, 3.340163, 3.536763, 3.504092, 3.253622,
    2.689757, 2.037769, 1.809341, 1.877347, 1.534685, 0.9034708, 0.2857896, -0.5512626, -1.278724, 1.013350, 5.492491,
    4.615388, -0.5736023, -2.865924, -4.709215, -6.870076, 0.1455304, 12.51891, 9.742811, -5.566269,
];

/// Dimensionless drag K = F/(6π μ a U) of a simple cubic sphere array at solid fraction `c`,
/// evaluated from the Sangani & Acrivos 31-term series (agrees with Zick & Homsy Table 2 to
/// ≤ 0.02 % for c ≤ 0.216, 0.9 % at 0.343; not converged near touching). Use it where a test
/// needs K at an arbitrary (e.g. voxelised) c without interpolation error.
pub fn sc_spheres_drag_series(c: f64) -> f64 {
    let chi = (c / (std::f64::consts::PI / 6.0)).cbrt();
    SA_SC_SERIES.iter().rev().fold(0.0, |acc, q| acc * chi + q)
}

/// k/L² of a simple cubic array from its drag K: 1/(6π (a/L) K), a/L = (3c/4π)^{1/3}
/// (ground-truth.md §1.1).
pub fn sc_k_over_l2_from_drag(c: f64, drag: f64) -> f64 {
    1.0 / (6.0 * std::f64::consts::PI * sphere_radius_over_cell(c, 1) * drag)
}

/// SC arrays: k/L² = 1/(6π (a/L) K) (ground-truth.md §1.1), so 1/K = 6π (a/L) k/L².
fn sc_inverse_drag(c: f64, k_over_l2: f64) -> f64 {
    6.0 * std::f64::consts::PI * sphere_radius_over_cell(c, 1) * k_over_l2
}

/// Simple cubic sphere array, k/L² against solid fraction c (L = cell side).
///
/// c ≤ 0.3: Sangani & Acrivos 1982 (IJMF 8:343) 31-term series, column `k_over_L2` of
/// `truth/spheres_sc_sangani_acrivos_series.csv` (agrees with Zick & Homsy 1982 Table 2 to
/// ≤ 0.02 % for c ≤ 0.216). c ≥ 0.343: Zick & Homsy 1982 (JFM 115:13) Table 2, k/L² = 1/(6π (a/L) K)
/// from `truth/spheres_sc_zick_homsy.csv` (series not converged there). Status V2 for c ≤ 0.343,
/// S1 above (use ≥ 1 % tolerance there).
const SC_SPHERES_K_OVER_L2: [(f64, f64); 17] = [
    (0.001, 0.705_518_9),
    (0.005, 0.352_076_3),
    (0.01, 0.250_334_5),
    (0.02, 0.170_670_2),
    (0.027, 0.141_981_4),
    (0.05, 0.092_592_59),
    (0.064, 0.076_079),
    (0.1, 0.050_582_66),
    (0.125, 0.039_854_11),
    (0.15, 0.032_068_55),
    (0.2, 0.021_579_71),
    (0.216, 0.019_149_11),
    (0.25, 0.014_970_75),
    (0.3, 0.010_558_54),
    (0.343, 0.007_933_101),
    (0.45, 0.003_971_47),
    // Touching spheres, c = π/6 (tabulated as 0.5236).
    (std::f64::consts::FRAC_PI_6, 0.002_520_266),
];

/// Permeability over L² of a simple cubic array of spheres at solid fraction `c`
/// (0.001 ≤ c ≤ π/6, touching), isotropic; `None` outside the table.
///
/// Interpolated by PCHIP in (c^{1/3}, ln 1/K), the variables of the Hasimoto expansion
/// 1/K = 1 − 1.7601 c^{1/3} + c + …, in which the curve is nearly linear. Interpolation error,
/// estimated by leaving each interior node out (doubled spacing, so pessimistic): ≤ 0.4 % for
/// c ≤ 0.3, 0.7 % at 0.343, 1.8 % at 0.45 (test `interpolation_error_by_leave_one_out`).
pub fn sc_spheres_k_over_l2(c: f64) -> Option<f64> {
    sc_interpolate(&SC_SPHERES_K_OVER_L2, c)
}

fn sc_interpolate(table: &[(f64, f64)], c: f64) -> Option<f64> {
    interpolate(table, c, f64::cbrt, |c, k| sc_inverse_drag(c, k).ln(), |c, y| y.exp() / sc_inverse_drag(c, 1.0))
}

/// Square array of parallel cylinders, flow across the axes: k/L² against solid fraction c.
/// Sangani & Acrivos 1982 (IJMF 8:193) Table 1, checked by our collocation (≤ 2e-4) in
/// `truth/cylinders_square_transverse.csv` (column `k_over_L2`, collocation values). V2 for
/// c ≤ 0.7; the c = 0.75 row is uncertain to ±1 %.
const SQUARE_CYLINDERS_TRANSVERSE_K_OVER_L2: [(f64, f64); 9] = [
    (0.05, 0.064_276_35),
    (0.1, 0.040_271_15),
    (0.2, 0.019_407_32),
    (0.3, 0.009_719_939),
    (0.4, 0.004_589_381),
    (0.5, 0.001_877_765),
    (0.6, 0.000_567_030_6),
    (0.7, 0.000_073_969_15),
    (0.75, 0.000_007_845_183),
];

/// Square array of parallel cylinders, flow along the axes: k/L² against solid fraction c.
/// Sparrow–Loeffler-type collocation (C1, 6+ digits; dilute constants V2 against Drummond &
/// Tahir 1984), `truth/cylinders_square_parallel.csv` column `k_over_L2`.
const SQUARE_CYLINDERS_PARALLEL_K_OVER_L2: [(f64, f64); 11] = [
    (0.01, 0.250_572_29),
    (0.05, 0.128_767_97),
    (0.1, 0.081_268_018),
    (0.2, 0.040_824_881),
    (0.3, 0.022_459_07),
    (0.4, 0.012_628_855),
    (0.5, 0.007_074_680_5),
    (0.6, 0.003_897_406_4),
    (0.7, 0.002_098_713_9),
    (0.75, 0.001_526_140_1),
    (0.78, 0.001_256_349_3),
];

/// Permeability over L² (L = cell side) of a square array of cylinders at solid fraction `c`,
/// flow perpendicular to the axes (0.05 ≤ c ≤ 0.75); `None` outside the table.
///
/// PCHIP in (c, ln k); leave-one-out error (doubled spacing) ≤ 1 % for 0.2 ≤ c ≤ 0.5, 6 % at
/// c = 0.1 and 0.6, and 50 % at 0.7 where k falls steeply towards touching (c = π/4): treat
/// values between nodes above c = 0.6 as rough.
pub fn square_cylinders_transverse_k_over_l2(c: f64) -> Option<f64> {
    transverse_interpolate(&SQUARE_CYLINDERS_TRANSVERSE_K_OVER_L2, c)
}

fn transverse_interpolate(table: &[(f64, f64)], c: f64) -> Option<f64> {
    interpolate(table, c, |c| c, |_, k| k.ln(), |_, y| y.exp())
}

/// Permeability over L² (L = cell side) of a square array of cylinders at solid fraction `c`,
/// flow parallel to the axes (0.01 ≤ c ≤ 0.78); `None` outside the table.
///
/// PCHIP in (ln c, ln k); leave-one-out error (doubled spacing) ≤ 3 % (5 % at c = 0.05).
pub fn square_cylinders_parallel_k_over_l2(c: f64) -> Option<f64> {
    parallel_interpolate(&SQUARE_CYLINDERS_PARALLEL_K_OVER_L2, c)
}

fn parallel_interpolate(table: &[(f64, f64)], c: f64) -> Option<f64> {
    interpolate(table, c, f64::ln, |_, k| k.ln(), |_, y| y.exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// ground-truth.md §3 "duct embedded in a box" table (EX).
    #[test]
    #[allow(clippy::approx_constant)] // the tube value 1.5707963 equals π/2 for R = 8, L = 32
    fn embedded_duct_examples() {
        assert!(rel(tube(8.0, 32.0 * 32.0), 1.570_796_3) < 1e-7);
        assert!(rel(square_duct(16.0, 32.0 * 32.0), 2.249_232_2) < 1e-7);
        assert!(rel(parallel_plates(8.0, 10.0), 4.266_666_7) < 1e-7);
    }

    /// Couette start-up: steady limit exact, the series reaches it (slowest mode e^{−π²νt/H²}),
    /// and at mid-gap, τ = νt/H² = 0.1, it equals its first two modes, worked by hand.
    #[test]
    fn couette_start_up() {
        assert_eq!(couette_velocity(0.25, f64::INFINITY, 2.0, 0.5, 1.0), 0.5);
        assert!((couette_velocity(0.3, 40.0, 1.0, 1.0, 1.0) - 0.3).abs() < 1e-15);
        let one_mode = 0.5 - 2.0 / std::f64::consts::PI * (-std::f64::consts::PI.powi(2) * 0.1).exp();
        // At y = H/2 even n vanish; n = 3 adds +2/(3π) e^{−9π²τ}, n = 5 is e^{−25π²τ} ≈ 2e-11.
        let n3 = 2.0 / (3.0 * std::f64::consts::PI) * (-9.0 * std::f64::consts::PI.powi(2) * 0.1).exp();
        assert!((couette_velocity(0.5, 0.1, 1.0, 1.0, 1.0) - one_mode - n3).abs() < 1e-10);
        assert!(couette_velocity(0.0, 1e-3, 1.0, 1.0, 1.0).abs() < 1e-12);
    }

    /// Touching fraction = spheres per cell × sphere volume at half the nearest-neighbour
    /// distance (SC 1, BCC √3/2, FCC 1/√2 of the side), measured over the basis itself with
    /// periodic images; the shifted sites are the basis moved and wrapped.
    #[test]
    fn cubic_lattices_touch_at_half_the_nearest_distance() {
        for lattice in [CubicLattice::Sc, CubicLattice::Bcc, CubicLattice::Fcc] {
            let sites: Vec<[f64; 3]> = lattice.sites([0.0; 3]).collect();
            assert_eq!(sites, lattice.basis());
            let mut nearest = f64::INFINITY;
            for a in &sites {
                for b in &sites {
                    for image in 0..27 {
                        let shift = [image % 3, image / 3 % 3, image / 9].map(|k| k as f64 - 1.0);
                        let d2: f64 = (0..3).map(|i| (a[i] - b[i] - shift[i]).powi(2)).sum();
                        if d2 > 0.0 {
                            nearest = nearest.min(d2.sqrt());
                        }
                    }
                }
            }
            let packed = lattice.spheres_per_cell() as f64 * 4.0 / 3.0 * std::f64::consts::PI * (0.5 * nearest).powi(3);
            assert!(rel(packed, lattice.touching_fraction()) < 1e-14, "{lattice:?}");
            assert!(
                rel(sphere_radius_over_cell(lattice.touching_fraction(), lattice.spheres_per_cell()), 0.5 * nearest)
                    < 1e-14
            );
        }
        let moved: Vec<[f64; 3]> = CubicLattice::Fcc.sites([0.5; 3]).collect();
        assert_eq!(moved, [[0.5, 0.5, 0.5], [0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]]);
    }

    /// ground-truth.md §3: square duct Q = 0.0351442537 s⁴ G/μ [V2]; W ≫ H tends to plates,
    /// H³W/12 (1 − 0.630247 H/W).
    #[test]
    fn rectangular_duct_series() {
        // The constant has 9 significant digits (0.0351442537): agreement to 3e-9 is all it can show.
        assert!(rel(rectangular_duct_flux(1.0, 1.0), SQUARE_DUCT_Q_COEFF) < 3e-9);
        assert!(rel(rectangular_duct(16.0, 16.0, 32.0 * 32.0), 2.249_232_2) < 1e-7);
        let q = rectangular_duct_flux(100.0, 1.0);
        assert!((q / (100.0 / 12.0) - (1.0 - 0.630_247 / 100.0)).abs() < 1e-5);
    }

    /// The series reproduces Zick & Homsy Table 2 (K = 4.292 at c = 0.125, 7.442 at 0.216;
    /// ground-truth.md §1.2, relative differences ≤ 1.7e-4) and the tabulated k/L².
    #[test]
    fn sa_series_matches_zick_homsy() {
        assert!(rel(sc_spheres_drag_series(0.125), 4.292) < 2e-4);
        assert!(rel(sc_spheres_drag_series(0.216), 7.442) < 2e-4);
        let c = 0.2;
        let k = sc_k_over_l2_from_drag(c, sc_spheres_drag_series(c));
        assert!(rel(k, sc_spheres_k_over_l2(c).unwrap()) < 1e-6);
    }

    /// Table nodes are returned exactly; ground-truth.md §7 values #1, #2, #4, #5.
    #[test]
    fn table_nodes_reproduce_reference_values() {
        assert!(rel(sc_spheres_k_over_l2(0.125).unwrap(), 0.039_850_3) < 2e-4); // ZH K = 4.292 vs SA series node
        assert!(rel(sc_spheres_k_over_l2(0.216).unwrap(), 0.019_152_3) < 2e-4);
        assert!(rel(square_cylinders_transverse_k_over_l2(0.4).unwrap(), 0.004_589_38) < 1e-6);
        assert!(rel(square_cylinders_parallel_k_over_l2(0.4).unwrap(), 0.012_628_86) < 1e-6);
        assert!(sc_spheres_k_over_l2(std::f64::consts::PI / 6.0).is_some());
        assert!(sc_spheres_k_over_l2(0.6).is_none());
        assert!(square_cylinders_transverse_k_over_l2(0.01).is_none());
    }

    /// Interpolation error estimated by leaving each interior node out of the table and
    /// predicting it from the rest (pessimistic: the local spacing doubles). The bounds are the
    /// ones stated in the function docs.
    #[test]
    fn interpolation_error_by_leave_one_out() {
        type Table<'a> = &'a [(f64, f64)];
        type Interp = fn(&[(f64, f64)], f64) -> Option<f64>;
        // (table, interpolator, [(c up to, error bound)])
        let cases: [(Table, Interp, Table); 3] = [
            (&SC_SPHERES_K_OVER_L2, sc_interpolate, &[(0.3, 0.004), (0.343, 0.008), (0.45, 0.02)]),
            (
                &SQUARE_CYLINDERS_TRANSVERSE_K_OVER_L2,
                transverse_interpolate,
                &[(0.1, 0.07), (0.5, 0.01), (0.6, 0.07), (0.7, 0.55)],
            ),
            (&SQUARE_CYLINDERS_PARALLEL_K_OVER_L2, parallel_interpolate, &[(0.05, 0.05), (0.1, 0.02), (0.75, 0.03)]),
        ];
        for (table, f, bounds) in cases {
            for i in 1..table.len() - 1 {
                let c = table[i].0;
                let Some(&(_, bound)) = bounds.iter().find(|&&(upto, _)| c <= upto) else { continue };
                let reduced: Vec<(f64, f64)> =
                    table.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, &v)| v).collect();
                let e = rel(f(&reduced, c).unwrap(), table[i].1);
                assert!(e < bound, "leave-one-out error {e:.2e} at c = {c} (bound {bound})");
            }
        }
    }

    #[test]
    fn pchip_is_exact_on_nodes_and_monotone() {
        let xs = [0.0, 1.0, 2.0, 4.0];
        let ys = [0.0, 1.0, 1.5, 1.6];
        for (x, y) in xs.iter().zip(&ys) {
            assert_eq!(pchip(&xs, &ys, *x), Some(*y));
        }
        let mut last = -1.0;
        for k in 0..=400 {
            let v = pchip(&xs, &ys, k as f64 / 100.0).unwrap();
            assert!(v >= last);
            last = v;
        }
        assert_eq!(pchip(&xs, &ys, 4.1), None);
    }

    /// Dilute limits: Drummond & Tahir (1984) forms, within 0.1 % of the tables for c ≤ 0.1
    /// (ground-truth.md §2.2–2.3), an independent check of the transcribed values.
    #[test]
    fn cylinder_tables_match_dilute_series() {
        let c: f64 = 0.05;
        let a2_over_l2 = c / std::f64::consts::PI;
        let perp = (1.0 / (8.0 * c)) * (-c.ln() - 1.476_336 + 2.0 * c - 1.774 * c * c + 4.076 * c.powi(3)) * a2_over_l2;
        let par = (1.0 / (4.0 * c)) * (-c.ln() - 1.476_336 + 2.0 * c - c * c / 2.0) * a2_over_l2;
        assert!(rel(square_cylinders_transverse_k_over_l2(c).unwrap(), perp) < 1e-3);
        assert!(rel(square_cylinders_parallel_k_over_l2(c).unwrap(), par) < 1e-3);
    }

    /// Hasimoto (1959) dilute limit for SC spheres: 1/K = 1 − 1.7601189 c^{1/3} + c, within
    /// 0.2 % of the table at c = 0.001 (the O(c²) remainder is ~1e-6 there).
    #[test]
    fn sc_table_matches_hasimoto_limit() {
        let c: f64 = 0.001;
        let k_drag = 1.0 / (1.0 - 1.760_118_9 * c.cbrt() + c);
        let a_over_l = (3.0 * c / (4.0 * std::f64::consts::PI)).cbrt();
        let k_over_l2 = 1.0 / (6.0 * std::f64::consts::PI * a_over_l * k_drag);
        assert!(rel(sc_spheres_k_over_l2(c).unwrap(), k_over_l2) < 2e-3);
    }
}

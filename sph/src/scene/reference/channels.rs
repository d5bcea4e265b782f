//! Hagen–Poiseuille channels embedded in a box: k = Q μ / (G A_box) (ground-truth.md §3, [EX]).

use std::f64::consts::PI;

/// Slit of gap `gap` in a box of extent `period` normal to the plates (both m):
/// k = H³ / (12 P) (m²); with P = H this is the slit permeability H²/12.
pub fn plates_box(gap: f64, period: f64) -> f64 {
    gap.powi(3) / (12.0 * period)
}

/// Circular tube of `radius` (m) in a box of cross-section `box_area` (m²): k = π R⁴ / (8 A_box).
pub fn tube_box(radius: f64, box_area: f64) -> f64 {
    PI * radius.powi(4) / (8.0 * box_area)
}

/// Q μ / G of a `w` × `h` rectangular duct (m⁴), the series of ground-truth.md §3:
/// (H³ W / 12) [1 − (192 H / (π⁵ W)) Σ_{n odd} tanh(nπW / (2H)) / n⁵] with W ≥ H.
/// Terms up to n = 199 (remainder below 1e-11 relative).
pub fn rectangular_duct_flux(w: f64, h: f64) -> f64 {
    let (w, h) = if w >= h { (w, h) } else { (h, w) };
    let sum: f64 = (1..200).step_by(2).map(|n| {
        let n = n as f64;
        (n * PI * w / (2.0 * h)).tanh() / n.powi(5)
    }).sum();
    h.powi(3) * w / 12.0 * (1.0 - 192.0 * h / (PI.powi(5) * w) * sum)
}

/// Rectangular duct in a box of cross-section `box_area` (m²): k = Q μ / (G A_box).
pub fn duct_box(w: f64, h: f64, box_area: f64) -> f64 {
    rectangular_duct_flux(w, h) / box_area
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_duct_table() {
        // ground-truth.md §3 "Duct embedded in a box" (voxel units).
        assert!((tube_box(8.0, 32.0 * 32.0) - 1.5707963).abs() < 1e-7);
        assert!((duct_box(16.0, 16.0, 32.0 * 32.0) - 2.2492322).abs() < 1e-7);
        assert!((plates_box(8.0, 10.0) - 4.2666667).abs() < 1e-7);
        // Square duct: Q = 0.0351442537 s⁴ G/μ [V2].
        assert!((rectangular_duct_flux(1.0, 1.0) - 0.0351442537).abs() < 1e-10);
        // W ≫ H tends to the plates: H³ W / 12 (1 − 0.630 H/W).
        let q = rectangular_duct_flux(100.0, 1.0);
        assert!((q / (100.0 / 12.0) - (1.0 - 0.630_247 / 100.0)).abs() < 1e-5);
    }
}

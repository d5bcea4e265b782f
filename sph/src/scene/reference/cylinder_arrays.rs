//! Square arrays of parallel cylinders, flow transverse to the axes: Sangani & Acrivos (1982)
//! Table 1, checked by collocation (ground-truth.md §2.2, [V2] for c ≤ 0.7).

/// (c, F/μU) from truth/cylinders_square_transverse.csv, collocation column (agrees with SA
/// 1982 Table 1 to ≤ 2e-4); k/L² = 1/(F/μU).
const SQUARE_TRANSVERSE: [(f64, f64); 8] = [
    (0.05, 15.5578),
    (0.10, 24.8317),
    (0.20, 51.5269),
    (0.30, 102.881),
    (0.40, 217.894),
    (0.50, 532.548),
    (0.60, 1763.57),
    (0.70, 13519.1),
];

/// Dilute series F/μU = 4π / (−½ ln c − 0.738168 + c − 0.887 c² + 2.038 c³) (SA 1982;
/// within 0.1 % of the table for c ≤ 0.1).
fn dilute(c: f64) -> f64 {
    4.0 * std::f64::consts::PI / (-0.5 * c.ln() - 0.738168 + c - 0.887 * c * c + 2.038 * c * c * c)
}

/// k / L² of a square array (cell side L) of cylinders at solid fraction c, flow perpendicular
/// to the axes. Exact table values at the rows; between rows a cubic Lagrange interpolant of
/// ln(F/μU) in c through the four nearest rows (≈ 0.1–1 % between rows, worst near c = 0.7);
/// the dilute series below c = 0.05. `None` outside (0, 0.7].
pub fn square_cylinders_k_over_l2(c: f64) -> Option<f64> {
    if !(c > 0.0 && c <= 0.7 + 1e-12) {
        return None;
    }
    if c < SQUARE_TRANSVERSE[0].0 {
        return Some(1.0 / dilute(c));
    }
    if let Some(&(_, f)) = SQUARE_TRANSVERSE.iter().find(|(ci, _)| (ci - c).abs() < 1e-12) {
        return Some(1.0 / f);
    }
    let n = SQUARE_TRANSVERSE.len();
    let j = SQUARE_TRANSVERSE.iter().position(|&(ci, _)| ci > c).unwrap_or(n - 1);
    let start = j.saturating_sub(2).min(n - 4);
    let rows = &SQUARE_TRANSVERSE[start..start + 4];
    let ln_f: f64 = rows
        .iter()
        .enumerate()
        .map(|(i, &(ci, fi))| {
            let w: f64 = rows.iter().enumerate().filter(|&(m, _)| m != i).map(|(_, &(cm, _))| (c - cm) / (ci - cm)).product();
            w * fi.ln()
        })
        .sum();
    Some((-ln_f).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_rows_and_interpolation() {
        // ground-truth.md §7 #4: c = 0.4, k/L² = 0.00458938.
        assert!((square_cylinders_k_over_l2(0.4).unwrap() / 0.00458938 - 1.0).abs() < 2e-6);
        assert!((square_cylinders_k_over_l2(0.2).unwrap() / 0.01940732 - 1.0).abs() < 2e-6);
        // Between rows the interpolant stays inside the bracket of its neighbours.
        let mid = square_cylinders_k_over_l2(0.25).unwrap();
        assert!(mid < 1.0 / 51.5269 && mid > 1.0 / 102.881);
        // Series and table agree to 0.1 % at c = 0.05; continuity across the switch.
        assert!((square_cylinders_k_over_l2(0.0499999).unwrap() * 15.5578 - 1.0).abs() < 1e-3);
        assert!(square_cylinders_k_over_l2(0.75).is_none());
    }
}

//! Otsu's automatic threshold (N. Otsu 1979, "A threshold selection method from gray-level
//! histograms", IEEE Trans. SMC 9(1):62–66).
//!
//! For every split of the histogram after bin k into class 0 (bins ≤ k) and class 1, the
//! between-class variance is σ_B²(k) = ω₀ ω₁ (μ₀ − μ₁)² (Otsu eq. 18, with ω the class weights
//! and μ the class means of the bin values). The threshold maximises σ_B². Where σ_B² is flat
//! over a run of empty bins between the classes, the middle of the run is taken, so the
//! threshold sits between the modes rather than on the edge of one.

use super::histogram::Histogram;
use super::SegmentError;

/// σ_B²(k) for every split `k` in `0..bins-1` (intensity units squared). Empty splits give 0.
pub fn between_class_variance(hist: &Histogram) -> Vec<f64> {
    let total = hist.total() as f64;
    let mu_t: f64 = hist.counts.iter().enumerate().map(|(i, &c)| c as f64 * hist.value(i)).sum::<f64>() / total;
    let (mut w0, mut m0) = (0.0, 0.0);
    let n = hist.counts.len();
    (0..n.saturating_sub(1))
        .map(|k| {
            w0 += hist.counts[k] as f64 / total;
            m0 += hist.counts[k] as f64 * hist.value(k) / total;
            let w1 = 1.0 - w0;
            if w0 <= 0.0 || w1 <= 1e-15 {
                return 0.0;
            }
            // σ_B² = (μ_T ω₀ − μ(k))² / (ω₀ ω₁), Otsu eq. 18 in the cumulative form.
            (mu_t * w0 - m0).powi(2) / (w0 * w1)
        })
        .collect()
}

/// Otsu threshold of `hist`: class 0 is `value ≤ threshold` (see [`Histogram::upper`]).
/// Fails on a histogram with a single occupied bin (constant image).
pub fn otsu_threshold(hist: &Histogram) -> Result<f64, SegmentError> {
    let occupied = hist.counts.iter().filter(|&&c| c > 0).count();
    if occupied < 2 {
        let i = hist.counts.iter().position(|&c| c > 0).unwrap_or(0);
        return Err(SegmentError::Constant { value: hist.value(i) });
    }
    let var = between_class_variance(hist);
    let best = var.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let tol = best * 1e-12;
    let first = var.iter().position(|&v| v >= best - tol).unwrap_or(0);
    let run = var[first..].iter().take_while(|&&v| v >= best - tol).count();
    Ok(hist.upper(first + (run - 1) / 2))
}

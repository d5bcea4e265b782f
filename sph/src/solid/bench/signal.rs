//! Period, mean, amplitude and decay of a sampled oscillation (a probe's displacement).
//!
//! The level is the midpoint of the record's range; crossings of it are found with a hysteresis
//! of 20 % of the half-range (ripple from elastic waves cannot add crossings) and interpolated
//! linearly; each half-cycle's extremum is refined by the parabola through its three samples.
//! Periods come from crossings in the same direction; mean and amplitude from the last full
//! cycle, ½(max + min) and ½(max − min), as Turek & Hron 2006 report theirs.

use serde::Serialize;

/// What [`analyse`] found (units of t and y).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Oscillation {
    /// Mean period over the record.
    pub period: f64,
    /// ½(max + min) of the last full cycle.
    pub mean: f64,
    /// ½(max − min) of the last full cycle.
    pub amplitude: f64,
    /// Full periods measured.
    pub periods: usize,
    /// Extrema (t, y), alternating maxima and minima.
    pub extrema: Vec<(f64, f64)>,
    /// Geometric-mean ratio of successive peak-to-peak heights per period (1 = no decay).
    pub decay_per_period: Option<f64>,
}

/// Analyses the record (t ascending). `None` with fewer than three level crossings (one period).
pub fn analyse(t: &[f64], y: &[f64]) -> Option<Oscillation> {
    let (lo, hi) = y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
    let level = 0.5 * (lo + hi);
    let band = 0.2 * 0.5 * (hi - lo);
    if band.is_nan() || band <= 0.0 {
        return None;
    }
    // Crossings (time, upward) with hysteresis: armed once the signal is beyond the band.
    let mut crossings: Vec<(f64, bool)> = Vec::new();
    let mut state = if y[0] > level + band {
        1
    } else if y[0] < level - band {
        -1
    } else {
        0
    };
    let mut last_side = (y[0] - level).signum();
    let mut last_cross = None;
    for k in 1..y.len() {
        let side = (y[k] - level).signum();
        if side != last_side && side != 0.0 {
            let s = (level - y[k - 1]) / (y[k] - y[k - 1]);
            last_cross = Some((t[k - 1] + s * (t[k] - t[k - 1]), side > 0.0));
            last_side = side;
        }
        let now = if y[k] > level + band {
            1
        } else if y[k] < level - band {
            -1
        } else {
            state
        };
        if now != state && state != 0 {
            if let Some(c) = last_cross {
                crossings.push(c);
            }
        }
        state = now;
    }
    if crossings.len() < 3 {
        return None;
    }
    let mut extrema = Vec::new();
    for w in crossings.windows(2) {
        let (t0, t1) = (w[0].0, w[1].0);
        let upward = w[0].1;
        let idx: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= t0 && t[k] <= t1).collect();
        let best = idx.iter().copied().max_by(|&a, &b| {
            let (ya, yb) = if upward { (y[a], y[b]) } else { (-y[a], -y[b]) };
            ya.total_cmp(&yb)
        })?;
        extrema.push(refine(t, y, best));
    }
    let same: Vec<f64> = crossings.iter().filter(|c| c.1 == crossings[0].1).map(|c| c.0).collect();
    let (span, periods) = if same.len() >= 2 {
        (same[same.len() - 1] - same[0], same.len() - 1)
    } else {
        (2.0 * (crossings[2].0 - crossings[1].0), 1)
    };
    let period = span / periods as f64;
    let n = extrema.len();
    let (a, b) = (extrema[n - 1].1, if n >= 2 { extrema[n - 2].1 } else { level });
    let (mx, mn) = (a.max(b), a.min(b));
    let heights: Vec<f64> = extrema.windows(2).map(|w| (w[1].1 - w[0].1).abs()).collect();
    let decay_per_period = (heights.len() >= 3).then(|| {
        let half_periods = (heights.len() - 1) as f64;
        (heights[heights.len() - 1] / heights[0]).powf(2.0 / half_periods)
    });
    Some(Oscillation { period, mean: 0.5 * (mx + mn), amplitude: 0.5 * (mx - mn), periods, extrema, decay_per_period })
}

/// The vertex of the parabola through samples k − 1, k, k + 1 (the sample itself at an end).
fn refine(t: &[f64], y: &[f64], k: usize) -> (f64, f64) {
    if k == 0 || k + 1 >= y.len() {
        return (t[k], y[k]);
    }
    let (t0, t1, t2) = (t[k - 1], t[k], t[k + 1]);
    let (y0, y1, y2) = (y[k - 1], y[k], y[k + 1]);
    let d1 = (y1 - y0) / (t1 - t0);
    let d2 = (y2 - y1) / (t2 - t1);
    let c = (d2 - d1) / (t2 - t0);
    if c == 0.0 {
        return (t1, y1);
    }
    let b = d1 - c * (t0 + t1);
    let tv = -b / (2.0 * c);
    let a = y1 - b * t1 - c * t1 * t1;
    (tv, a + b * tv + c * tv * tv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cosine_about_a_mean_and_a_damped_one() {
        // y = m + A e^{−δt} cos(ωt + φ) with ripple at 37ω: period, mean and amplitude of the
        // undamped signal; the decay per period of the damped one.
        let (m, amp, w) = (-0.06, 0.065, 2.0 * std::f64::consts::PI * 1.1);
        let t: Vec<f64> = (0..40_000).map(|k| k as f64 * 1e-4).collect();
        let signal = |delta: f64| -> Vec<f64> {
            t.iter()
                .map(|&t| m + amp * (-delta * t).exp() * (w * t + 0.3).cos() + 1e-4 * (w * 37.0 * t).sin())
                .collect()
        };
        let o = analyse(&t, &signal(0.0)).unwrap();
        assert!((o.period * 1.1 - 1.0).abs() < 1e-3, "{}", o.period);
        assert!((o.mean - m).abs() < 2e-4, "{}", o.mean);
        assert!((o.amplitude / amp - 1.0).abs() < 0.005, "{}", o.amplitude);
        assert!((o.decay_per_period.unwrap() - 1.0).abs() < 2e-3);
        let delta = 0.05;
        let o = analyse(&t, &signal(delta)).unwrap();
        let expected = (-delta * o.period).exp();
        assert!((o.decay_per_period.unwrap() - expected).abs() < 2e-3, "{:?} vs {expected}", o.decay_per_period);
        assert!(analyse(&t[..2000], &signal(0.0)[..2000]).is_none());
    }
}

//! Deriche's recursive smoothing and derivative filters and the 3-D gradient built from them.
//!
//! R. Deriche 1987, "Using Canny's criteria to derive a recursively implemented optimal edge
//! detector", Int. J. Computer Vision 1:167–187. With r = e^(−α):
//!
//! * smoothing f(n) = k (α|n| + 1) r^|n|, k = (1 − r)² / (1 + 2αr − r²) (unit DC gain);
//! * derivative h(n) = c n r^(|n|−1), c = −(1 − r)³ / (2(1 + r)), normalised here so that a unit
//!   ramp gives derivative exactly 1 (gradients are in intensity units per voxel).
//!
//! Each is a causal plus an anti-causal second-order recursion (Deriche 1987 §4; the
//! coefficients a₁…a₄, b₁, b₂ below), 8 multiply-adds per sample whatever α. Both ends are
//! extended by the end sample, with the recursions started in their steady state, so a constant
//! signal is smoothed to itself and has derivative exactly 0. Larger α = less smoothing (α ≈ 1–2
//! typical; the filter width is ~2/α voxels).
//!
//! The 3-D gradient is separable: ∂I/∂x = D_x S_y S_z I, and cyclic.

use super::lines::{along, along_1d, LineFilter};
use super::SegmentError;
use crate::range::Range;
use poresph_network::grid::{Axis, Grid};

/// Which Deriche filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Smoothing f(n).
    Smooth,
    /// First derivative h(n).
    Derivative,
}

/// Coefficients of one causal + anti-causal second-order recursion.
#[derive(Clone, Copy, Debug)]
struct Recursive {
    /// a₁, a₂ (causal: x[n], x[n−1]); a₃, a₄ (anti-causal: x[n+1], x[n+2]).
    a: [f32; 4],
    /// b₁, b₂ (feedback of both halves).
    b: [f32; 2],
    /// Output scale.
    scale: f32,
}

impl Recursive {
    fn new(kernel: Kernel, alpha: f64) -> Recursive {
        let r = (-alpha).exp();
        let b = [(2.0 * r) as f32, (-r * r) as f32];
        match kernel {
            Kernel::Smooth => {
                let k = (1.0 - r).powi(2) / (1.0 + 2.0 * alpha * r - r * r);
                let a = [k, k * r * (alpha - 1.0), k * r * (alpha + 1.0), -k * r * r];
                Recursive { a: a.map(|v| v as f32), b, scale: 1.0 }
            }
            Kernel::Derivative => {
                let c = -(1.0 - r).powi(3) / (2.0 * (1.0 + r));
                Recursive { a: [0.0, 1.0, -1.0, 0.0], b, scale: c as f32 }
            }
        }
    }
}

impl LineFilter for Recursive {
    fn filter(&self, x: &[&[f32]], y: &mut [&mut [f32]]) {
        let n = x.len();
        let w = x[0].len();
        let [a1, a2, a3, a4] = self.a;
        let [b1, b2] = self.b;
        let gain = 1.0 / (1.0 - b1 - b2);
        // Causal half into y: y1[n] = a1 x[n] + a2 x[n−1] + b1 y1[n−1] + b2 y1[n−2].
        let mut p1: Vec<f32> = x[0].iter().map(|&v| (a1 + a2) * v * gain).collect();
        let mut p2 = p1.clone();
        for i in 0..n {
            let xm1 = x[i.saturating_sub(1)];
            for j in 0..w {
                let v = a1 * x[i][j] + a2 * xm1[j] + b1 * p1[j] + b2 * p2[j];
                p2[j] = p1[j];
                p1[j] = v;
                y[i][j] = v;
            }
        }
        // Anti-causal half: y2[n] = a3 x[n+1] + a4 x[n+2] + b1 y2[n+1] + b2 y2[n+2].
        let mut q1: Vec<f32> = x[n - 1].iter().map(|&v| (a3 + a4) * v * gain).collect();
        let mut q2 = q1.clone();
        for i in (0..n).rev() {
            let (xp1, xp2) = (x[(i + 1).min(n - 1)], x[(i + 2).min(n - 1)]);
            for j in 0..w {
                let v = a3 * xp1[j] + a4 * xp2[j] + b1 * q1[j] + b2 * q2[j];
                q2[j] = q1[j];
                q1[j] = v;
                y[i][j] = self.scale * (y[i][j] + v);
            }
        }
    }
}

/// A Deriche filter applied to a 1-D signal.
pub fn filter_1d(signal: &[f32], kernel: Kernel, alpha: f64) -> Result<Vec<f32>, SegmentError> {
    check_alpha(alpha)?;
    if signal.is_empty() {
        return Ok(vec![]);
    }
    Ok(along_1d(signal, &Recursive::new(kernel, alpha)))
}

/// A Deriche filter applied along one axis of a volume.
pub fn filter_axis(volume: &Grid<f32>, axis: Axis, kernel: Kernel, alpha: f64) -> Result<Grid<f32>, SegmentError> {
    check_alpha(alpha)?;
    Ok(along(volume, axis, &Recursive::new(kernel, alpha)))
}

/// Gradient components in intensity units per voxel.
#[derive(Clone, Debug)]
pub struct Gradient {
    /// ∂I/∂x.
    pub gx: Grid<f32>,
    /// ∂I/∂y.
    pub gy: Grid<f32>,
    /// ∂I/∂z.
    pub gz: Grid<f32>,
}

/// The Deriche gradient of `volume`: each component is the derivative filter along its axis
/// after smoothing along the other two. Takes the volume by value so it can be freed early:
/// peak memory is four f32 volumes (the input, or a smoothed copy, plus three components).
pub fn gradient(volume: Grid<f32>, alpha: f64) -> Result<Gradient, SegmentError> {
    check_alpha(alpha)?;
    let s = Recursive::new(Kernel::Smooth, alpha);
    let d = Recursive::new(Kernel::Derivative, alpha);
    let gz = along(&along(&along(&volume, Axis::Y, &s), Axis::X, &s), Axis::Z, &d);
    let sz = along(&volume, Axis::Z, &s);
    drop(volume);
    let gx = along(&along(&sz, Axis::Y, &s), Axis::X, &d);
    let sxz = along(&sz, Axis::X, &s);
    drop(sz);
    let gy = along(&sxz, Axis::Y, &d);
    Ok(Gradient { gx, gy, gz })
}

fn check_alpha(alpha: f64) -> Result<(), SegmentError> {
    let range = Range::open_closed(0.0, 10.0);
    if range.contains(alpha) {
        Ok(())
    } else {
        Err(SegmentError::Parameter { parameter: "Deriche α (1/voxel)", value: alpha, range })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn impulse_responses_match_the_closed_forms() {
        let alpha: f64 = 0.8;
        let r = (-alpha).exp();
        let n = 81;
        let mut x = vec![0.0f32; n];
        x[40] = 1.0;
        let s = filter_1d(&x, Kernel::Smooth, alpha).unwrap();
        let d = filter_1d(&x, Kernel::Derivative, alpha).unwrap();
        let k = (1.0 - r).powi(2) / (1.0 + 2.0 * alpha * r - r * r);
        let c = -(1.0 - r).powi(3) / (2.0 * (1.0 + r));
        for (i, (&si, &di)) in s.iter().zip(&d).enumerate() {
            let m = i as f64 - 40.0;
            let f = k * (alpha * m.abs() + 1.0) * r.powf(m.abs());
            let h = c * m * r.powf(m.abs() - 1.0);
            // f32 recursion over ~40 steps: absolute error well below 1e-6 of the unit impulse.
            assert!((si as f64 - f).abs() < 1e-6, "smooth at {m}: {si} vs {f}");
            assert!((di as f64 - h).abs() < 1e-6, "derivative at {m}: {di} vs {h}");
        }
        // Unit DC gain: the smoothing kernel sums to 1 (tails beyond ±40 are below r^40 ~ 1e-14).
        assert!((s.iter().map(|&v| v as f64).sum::<f64>() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn ramp_has_unit_derivative_and_constant_has_zero() {
        let ramp: Vec<f32> = (0..100).map(|i| i as f32 * 0.5 + 3.0).collect();
        let d = filter_1d(&ramp, Kernel::Derivative, 1.0).unwrap();
        // Interior, ≥ 30 voxels from the replicated ends (boundary effect ~ r^30 ≈ 1e-13).
        for &v in &d[30..70] {
            assert!((v - 0.5).abs() < 1e-4, "{v}");
        }
        let flat = vec![7.25f32; 50];
        assert!(filter_1d(&flat, Kernel::Derivative, 1.5).unwrap().iter().all(|v| v.abs() < 1e-5));
        assert!(filter_1d(&flat, Kernel::Smooth, 1.5).unwrap().iter().all(|v| (v - 7.25).abs() < 1e-5));
    }
}

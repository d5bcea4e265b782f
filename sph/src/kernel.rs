//! Smoothing kernels W(r, h) for 2-D and 3-D SPH, their radial derivatives and Laplacians.
//!
//! # Support-radius convention
//! Every kernel is parameterised by one length `h` (metres), as in the literature each comes from:
//!
//! | kernel | `h` means | support radius | reference |
//! |---|---|---|---|
//! | [`KernelKind::Cosine`] | the support radius itself | `h` | seed paper: W = c·(2h/π)·[cos((r+h)π/(2h)) + 1] |
//! | [`KernelKind::WendlandC2`] | smoothing length | `2h` | Wendland 1995; Dehnen & Aly 2012 |
//! | [`KernelKind::CubicSpline`] | smoothing length | `2h` | Monaghan 1992 (M4) |
//! | [`KernelKind::QuinticSpline`] | smoothing length | `3h` | Morris, Fox & Zhu 1997 |
//!
//! So "Wendland C2 at h = 1.3 Δx" means smoothing length 1.3 Δx and support 2.6 Δx (about 74
//! neighbours in 3-D), and [`KernelKind::support_radius`] returns the distance beyond which
//! W ≡ 0. [`KernelKind::width`] is the length the time-step limits and the Morris viscosity
//! regulariser use: the smoothing length for the splines and Wendland, half the support for the
//! cosine kernel (which makes a cosine kernel of support 2.6 Δx step like Wendland at h = 1.3 Δx).
//!
//! # Cosine kernel constant
//! With u = r/h the seed kernel is W = c·(2h/π)·(1 − sin(πu/2)). Normalising ∫W dV = 1:
//! - 3-D: 4π h³·(2h/π)·c·∫₀¹u²(1 − sin(πu/2))du = 8h⁴c·(1/3 − 8/π² + 16/π³) = 1, i.e. the seed's
//!   c = π/(8h⁴(π/3 − 8/π + 16/π²)).
//! - 2-D: 2π h²·(2h/π)·c·∫₀¹u(1 − sin(πu/2))du = 4h³c·(1/2 − 4/π²) = 1, i.e.
//!   c = 1/(h³(2 − 16/π²)).
//!
//! The cosine kernel has a cusp at r = 0 (dW/dr(0) = −c ≠ 0); its Laplacian is singular there, so
//! the ∇²W viscosity (seed eq. 9) is evaluated on neighbours only (r > 0).

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::problem::{require, ConfigError, ConfigProblem, Requirement};

pub(crate) mod shapes;
use shapes::{Consts, Shape};

/// Which smoothing kernel to use. See the module docs for what `h` means for each.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// The seed's cosine kernel; `h` is the support radius.
    Cosine,
    /// Wendland C2: support 2h, no pairing instability (Dehnen & Aly 2012). Fewer neighbours
    /// than the quintic spline at the same spacing (h = 1.3 Δx: support 2.6 Δx), so faster,
    /// but about 4 % off on plane Poiseuille at 20 particles across (sph/tests/poiseuille.rs).
    WendlandC2,
    /// Monaghan's M4 cubic B-spline: support 2h.
    CubicSpline,
    /// Morris 1997 quintic spline: support 3h. The default ([`crate::config::DEFAULT_KERNEL`]).
    #[default]
    QuinticSpline,
}

/// Largest accepted support radius in particle spacings. The usual 2–3 (Wendland C2 at
/// h = 1.3 Δx: 2.6) give ~70 neighbours in 3-D; the cost of every sum and the number of wall
/// layers grow with the support (as its D-th power), so far beyond this a run only gets slower
/// without getting better (h/Δx = 1000 ran for minutes setting up the walls).
pub const MAX_SUPPORT_OVER_DX: f64 = 8.0;

impl KernelKind {
    /// Support radius divided by `h`: 1 (cosine), 2 (Wendland, cubic), 3 (quintic).
    pub fn support_factor(self) -> f64 {
        match self {
            KernelKind::Cosine => 1.0,
            KernelKind::WendlandC2 | KernelKind::CubicSpline => 2.0,
            KernelKind::QuinticSpline => 3.0,
        }
    }

    /// Checks a kernel length h/Δx: its support must span more than one particle spacing (at
    /// one spacing or less a particle has no neighbour inside its kernel and every sum sees
    /// only itself) and at most [`MAX_SUPPORT_OVER_DX`] spacings.
    pub fn check_h_over_dx(self, h_over_dx: f64) -> Result<(), ConfigProblem> {
        let support = self.support_factor() * h_over_dx;
        if support > 1.0 && support <= MAX_SUPPORT_OVER_DX {
            return Ok(());
        }
        Err(ConfigProblem::KernelSupport { kernel: self, h_over_dx, support, max: MAX_SUPPORT_OVER_DX })
    }

    /// Distance (m) beyond which W ≡ 0, for the kernel's length `h` (m).
    pub fn support_radius(self, h: f64) -> f64 {
        self.support_factor() * h
    }

    /// Characteristic width (m) used by the time-step limits (0.25·w/c, 0.125·w²/ν, ...) and the
    /// Morris viscosity regulariser 0.01·w²: the smoothing length, or half the support for the
    /// cosine kernel.
    pub fn width(self, h: f64) -> f64 {
        match self {
            KernelKind::Cosine => 0.5 * h,
            _ => h,
        }
    }
}

/// A kernel with its length and dimension fixed: precomputes the normalisation constant.
///
/// The methods here dispatch on the kind per call; the solver's pair loops instead go through
/// [`with_shape!`] once per pass and call the monomorphic [`shapes::Shape`] directly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernel {
    kind: KernelKind,
    h: f64,
    consts: Consts,
}

/// Runs `$body` with `$s` bound to the [`shapes::Shape`] of the kernel `$kernel` (a
/// `&Kernel`): the body is compiled once per kernel kind, so its inner loops have the kernel
/// inlined, with no dispatch per pair.
macro_rules! with_shape {
    ($kernel:expr, |$s:ident| $body:expr) => {{
        let k: &$crate::kernel::Kernel = $kernel;
        let c = k.consts();
        match k.kind() {
            $crate::kernel::KernelKind::Cosine => {
                let $s = $crate::kernel::shapes::Cosine(c);
                $body
            }
            $crate::kernel::KernelKind::WendlandC2 => {
                let $s = $crate::kernel::shapes::WendlandC2::new(c);
                $body
            }
            $crate::kernel::KernelKind::CubicSpline => {
                let $s = $crate::kernel::shapes::CubicSpline::new(c);
                $body
            }
            $crate::kernel::KernelKind::QuinticSpline => {
                let $s = $crate::kernel::shapes::QuinticSpline::new(c);
                $body
            }
        }
    }};
}
pub(crate) use with_shape;

impl Kernel {
    /// A kernel of the given kind, length `h` (m, see module docs) and spatial dimension (2 or 3).
    pub fn new(kind: KernelKind, h: f64, dim: usize) -> Result<Self, ConfigError> {
        require("h", h, Requirement::Positive)?;
        if dim != 2 && dim != 3 {
            return Err(ConfigError::new("dimension", ConfigProblem::Dimension { dim }));
        }
        let sigma = match (kind, dim) {
            (KernelKind::Cosine, 2) => 1.0 / (h.powi(3) * (2.0 - 16.0 / (PI * PI))),
            (KernelKind::Cosine, _) => 1.0 / (8.0 * h.powi(4) * (1.0 / 3.0 - 8.0 / (PI * PI) + 16.0 / PI.powi(3))),
            (KernelKind::WendlandC2, 2) => 7.0 / (4.0 * PI * h * h),
            (KernelKind::WendlandC2, _) => 21.0 / (16.0 * PI * h.powi(3)),
            (KernelKind::CubicSpline, 2) => 10.0 / (7.0 * PI * h * h),
            (KernelKind::CubicSpline, _) => 1.0 / (PI * h.powi(3)),
            (KernelKind::QuinticSpline, 2) => 7.0 / (478.0 * PI * h * h),
            (KernelKind::QuinticSpline, _) => 1.0 / (120.0 * PI * h.powi(3)),
        };
        let consts = Consts { sigma, inv_h: 1.0 / h, support: kind.support_radius(h), dim_minus_1: dim as f64 - 1.0 };
        Ok(Self { kind, h, consts })
    }

    /// The kernel family.
    pub fn kind(&self) -> KernelKind {
        self.kind
    }

    /// The constants the [`shapes`] are built from.
    pub(crate) fn consts(&self) -> Consts {
        self.consts
    }

    /// The kernel length `h` (m).
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Support radius (m): W(r) = 0 for r ≥ this.
    pub fn support_radius(&self) -> f64 {
        self.consts.support
    }

    /// Characteristic width (m), see [`KernelKind::width`].
    pub fn width(&self) -> f64 {
        self.kind.width(self.h)
    }

    /// Spatial dimension (2 or 3).
    pub fn dim(&self) -> usize {
        self.consts.dim_minus_1 as usize + 1
    }

    /// W(r) in 1/m^D for a distance r ≥ 0 (m).
    pub fn w(&self, r: f64) -> f64 {
        with_shape!(self, |s| s.w(r))
    }

    /// dW/dr in 1/m^(D+1) for r ≥ 0 (m). Zero at and beyond the support radius.
    pub fn dw_dr(&self, r: f64) -> f64 {
        with_shape!(self, |s| s.dw_dr(r))
    }

    /// d²W/dr² in 1/m^(D+2) for r ≥ 0 (m).
    pub fn d2w_dr2(&self, r: f64) -> f64 {
        with_shape!(self, |s| s.d2w_dr2(r))
    }

    /// ∇²W = W'' + (D − 1)/r·W' (1/m^(D+2)) for r > 0; the seed's eq. 9 viscosity uses it.
    pub fn laplacian(&self, r: f64) -> f64 {
        with_shape!(self, |s| s.laplacian(r))
    }

    /// Square of the regularisation length η of the Morris viscosity, r·W'/(r² + η²) (m²).
    /// Morris 1997 uses η = 0.1·w to keep the term finite at r → 0, which only the cosine
    /// kernel needs (W'(0) ≠ 0). For Wendland and the splines W'(r)/r is bounded, so η = 0:
    /// η = 0.1·w would lower the effective viscosity on a lattice by 0.6–1.1 %.
    pub fn viscosity_regulariser2(&self) -> f64 {
        match self.kind {
            KernelKind::Cosine => 0.01 * self.width() * self.width(),
            _ => 0.0,
        }
    }

    /// Σ_j f(r_j, r_j,y) over the points r_j of a square/cubic lattice of spacing `dx` within
    /// the support, the origin included.
    fn lattice_sum(&self, dx: f64, f: impl Fn(f64, f64) -> f64) -> f64 {
        let m = (self.consts.support / dx).ceil() as i64;
        let mut s = 0.0;
        let zr = if self.dim() == 3 { -m..=m } else { 0..=0 };
        for k in zr {
            for j in -m..=m {
                for i in -m..=m {
                    let (x, y, z) = (i as f64 * dx, j as f64 * dx, k as f64 * dx);
                    let r = (x * x + y * y + z * z).sqrt();
                    if r < self.consts.support {
                        s += f(r, y);
                    }
                }
            }
        }
        s
    }

    /// Number density σ0 = Σ_j W(r_j) (1/m^D) of a perfect lattice of spacing `dx`. Equals
    /// 1/dx^D only approximately (Wendland C2 at h = 1.3 Δx: +1.0 % in 2-D, +0.95 % in 3-D);
    /// the solver sets the particle mass to ρ0/σ0 so the initial lattice sits exactly at ρ0
    /// (as SPHinXsys does with its reference number density).
    pub fn lattice_number_density(&self, dx: f64) -> f64 {
        self.lattice_sum(dx, |r, _| self.w(r))
    }

    /// The factor by which the Morris viscous operator scales the true Laplacian of a field
    /// quadratic in y on a perfect lattice: −dx^D Σ_j r W'(r)/(r² + η²)·y_j². Exactly 1 in the
    /// continuum limit; e.g. 0.974 for Wendland C2 at h = 1.3 Δx in 2-D, 0.9992 for the quintic
    /// at h = Δx. A steady Poiseuille profile on such a lattice comes out 1/factor too fast.
    pub fn lattice_viscous_factor(&self, dx: f64) -> f64 {
        let eta2 = self.viscosity_regulariser2();
        let v = dx.powi(self.dim() as i32);
        -v * self.lattice_sum(dx, |r, y| if r > 0.0 { r * self.dw_dr(r) / (r * r + eta2) * y * y } else { 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KINDS: [KernelKind; 4] =
        [KernelKind::Cosine, KernelKind::WendlandC2, KernelKind::CubicSpline, KernelKind::QuinticSpline];

    /// ∫W dV by composite Simpson on the radial integral (2000 panels: error ~1e-12 for these
    /// piecewise-polynomial kernels, whose breakpoints fall on panel edges).
    fn radial_integral(k: &Kernel, f: impl Fn(f64) -> f64) -> f64 {
        let n = 3000;
        let a = k.support_radius();
        let dr = a / n as f64;
        let shell = |r: f64| if k.dim() == 2 { 2.0 * PI * r } else { 4.0 * PI * r * r };
        let mut s = 0.0;
        for i in 0..=n {
            let r = i as f64 * dr;
            let wgt = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            s += wgt * f(r) * shell(r);
        }
        s * dr / 3.0
    }

    #[test]
    fn kernels_are_normalised_in_2d_and_3d() {
        for dim in [2, 3] {
            for kind in KINDS {
                let k = Kernel::new(kind, 0.37, dim).unwrap();
                let m0 = radial_integral(&k, |r| k.w(r));
                // Simpson with 3000 panels integrates these to ~1e-10; 1e-8 leaves margin.
                assert!((m0 - 1.0).abs() < 1e-8, "{kind:?} {dim}-D: ∫W = {m0}");
            }
        }
    }

    #[test]
    fn seed_cosine_constant_matches_the_3d_normalisation() {
        let h: f64 = 0.8;
        let c_seed = PI / (8.0 * h.powi(4) * (PI / 3.0 - 8.0 / PI + 16.0 / (PI * PI)));
        let k = Kernel::new(KernelKind::Cosine, h, 3).unwrap();
        // W(0) = c·2h/π in the seed's form.
        assert!((k.w(0.0) - c_seed * 2.0 * h / PI).abs() < 1e-12 * k.w(0.0));
    }

    #[test]
    fn derivatives_match_central_differences() {
        for dim in [2, 3] {
            for kind in KINDS {
                let k = Kernel::new(kind, 1.1, dim).unwrap();
                let a = k.support_radius();
                for i in 1..200 {
                    let r = a * i as f64 / 200.0;
                    let e = 1e-6 * a;
                    let fd1 = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
                    let fd2 = (k.dw_dr(r + e) - k.dw_dr(r - e)) / (2.0 * e);
                    let scale1 = k.dw_dr(0.3 * a).abs().max(k.w(0.0) / a);
                    let scale2 = scale1 / a;
                    // Central differences are O(e²) ≈ 1e-12 relative; the cubic spline's W'' jumps
                    // at q = 1, so points within e of a breakpoint are skipped.
                    let near_break = [1.0, 2.0].iter().any(|b| (r / k.h() - b).abs() < 1e-4);
                    assert!((fd1 - k.dw_dr(r)).abs() < 1e-6 * scale1, "{kind:?} {dim}-D W' at r={r}");
                    if !near_break {
                        assert!((fd2 - k.d2w_dr2(r)).abs() < 1e-5 * scale2, "{kind:?} {dim}-D W'' at r={r}");
                    }
                }
            }
        }
    }

    #[test]
    fn compact_support_and_positivity() {
        for dim in [2, 3] {
            for kind in KINDS {
                let k = Kernel::new(kind, 0.5, dim).unwrap();
                let a = k.support_radius();
                assert_eq!(k.w(a), 0.0);
                assert_eq!(k.w(1.5 * a), 0.0);
                assert_eq!(k.dw_dr(a * 1.0001), 0.0);
                // Continuity at the support edge: W and W' go to zero.
                assert!(k.w(a * (1.0 - 1e-6)) < 1e-10 * k.w(0.0));
                for i in 0..100 {
                    let r = a * i as f64 / 100.0;
                    assert!(k.w(r) > 0.0, "{kind:?} W({r}) must be > 0 inside the support");
                    assert!(k.dw_dr(r) <= 0.0, "{kind:?} must be monotone");
                }
            }
        }
    }

    #[test]
    fn second_moment_of_laplacian_is_2d() {
        // ∫ r²·∇²W dV = 2D for a normalised kernel (integrate by parts twice); checks ∇²W.
        for dim in [2, 3] {
            for kind in [KernelKind::WendlandC2, KernelKind::CubicSpline, KernelKind::QuinticSpline] {
                let k = Kernel::new(kind, 0.9, dim).unwrap();
                let m2 = radial_integral(&k, |r| if r > 0.0 { r * r * k.laplacian(r) } else { 0.0 });
                assert!((m2 - 2.0 * dim as f64).abs() < 1e-6, "{kind:?} {dim}-D: {m2}");
            }
        }
    }

    #[test]
    fn lattice_sums_approach_the_continuum_as_h_grows() {
        // Values cross-checked against an independent Python sum (01:30 UTC): Wendland
        // h = 1.3Δx 2-D σ0·Δx² = 1.01047, viscous factor 0.97392; quintic h = Δx 0.9999368 / 1.000795.
        let w = Kernel::new(KernelKind::WendlandC2, 1.3, 2).unwrap();
        assert!((w.lattice_number_density(1.0) - 1.010473).abs() < 1e-6);
        assert!((w.lattice_viscous_factor(1.0) - 0.973921).abs() < 1e-6);
        let q = Kernel::new(KernelKind::QuinticSpline, 1.0, 2).unwrap();
        assert!((q.lattice_number_density(1.0) - 1.000063).abs() < 1e-6);
        assert!((q.lattice_viscous_factor(1.0) - 1.000795).abs() < 1e-6);
        let w3 = Kernel::new(KernelKind::WendlandC2, 2.0, 3).unwrap();
        assert!((w3.lattice_number_density(1.0) - 1.0).abs() < 1e-3);
        assert!((w3.lattice_viscous_factor(1.0) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn rejects_bad_dimension_and_length() {
        assert!(Kernel::new(KernelKind::WendlandC2, 1.0, 1).is_err());
        assert!(Kernel::new(KernelKind::WendlandC2, f64::NAN, 3).is_err());
        assert!(Kernel::new(KernelKind::WendlandC2, 0.0, 2).is_err());
    }
}

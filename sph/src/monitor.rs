//! Per-step diagnostics (energy, mean velocity, density deviation, Mach number), blow-up
//! detection, steady-state detection and the run summary.

use rayon::prelude::*;

use crate::error::{Quantity, SphError};
use crate::neighbours::CHUNK;
use crate::particles::Fluid;

/// What one step did. Units SI; in 2-D, "energy" is per metre of depth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepStats<const D: usize> {
    /// Step number (1 for the first step).
    pub step: u64,
    /// Time after the step (s).
    pub time: f64,
    /// The step taken (s).
    pub dt: f64,
    /// Which limit set dt.
    pub dt_limit: DtLimit,
    /// Kinetic energy ½ m Σ|v|² (J, or J/m in 2-D).
    pub kinetic_energy: f64,
    /// Volume-weighted mean fluid velocity Σ V v / Σ V, V = Δx^D ρ0/ρ (m/s).
    pub mean_velocity: [f64; D],
    /// Largest fluid speed (m/s).
    pub max_speed: f64,
    /// Largest |ρ − ρ0|/ρ0 over the fluid.
    pub max_density_deviation: f64,
    /// Input-order index of the particle with the largest density deviation.
    pub max_deviation_particle: usize,
    /// Mach number max|v|/c.
    pub mach: f64,
    /// True when `max_density_deviation` exceeds the warning threshold (1 % by default): the
    /// sound speed is too low for this flow and results are compressibility-polluted.
    pub density_warning: bool,
}

/// The time-step limit that was active.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DtLimit {
    /// Acoustic (CFL) limit.
    Acoustic,
    /// Viscous diffusion limit.
    Viscous,
    /// Acceleration limit.
    Force,
    /// Solute diffusion limit C_d·w²/D_m ([`crate::solute::DIFFUSIVE_CFL`]).
    Diffusive,
    /// Cut short to land on the requested end time.
    EndTime,
}

/// The outcome of [`crate::Simulation::run`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSummary<const D: usize> {
    /// Steps taken in this run.
    pub steps: u64,
    /// Simulated time at the end (s).
    pub time: f64,
    /// True when the steady-state rule fired.
    pub steady: bool,
    /// Mean fluid velocity at the end (m/s).
    pub mean_velocity: [f64; D],
    /// Superficial (Darcy) velocity q = Σ V_f v_f / V_box, V_f = Δx^D ρ0/ρ_f (m/s); needs a
    /// domain box.
    pub superficial_velocity: Option<[f64; D]>,
    /// Darcy permeability along the body force, k = μ (q·f̂)/(ρ0 |f|) (m²); needs a domain box
    /// and a body force.
    pub permeability: Option<f64>,
    /// Largest density deviation seen during the run.
    pub max_density_deviation: f64,
    /// Number of steps whose density deviation exceeded the warning threshold.
    pub density_warning_steps: u64,
    /// Sound speed used (m/s).
    pub sound_speed: f64,
}

/// Per-chunk partial reduction over the fluid.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FluidTotals<const D: usize> {
    pub ke2: f64,
    pub vol: f64,
    pub vvol: [f64; D],
    pub vmax2: f64,
    pub amax2: f64,
    pub dev: f64,
    pub dev_slot: usize,
    /// First non-finite (slot, quantity, value).
    pub bad: Option<(usize, Quantity, f64)>,
}

impl<const D: usize> FluidTotals<D> {
    fn empty() -> Self {
        FluidTotals { ke2: 0.0, vol: 0.0, vvol: [0.0; D], vmax2: 0.0, amax2: 0.0, dev: 0.0, dev_slot: 0, bad: None }
    }

    fn merge(mut self, o: &Self) -> Self {
        self.ke2 += o.ke2;
        self.vol += o.vol;
        for k in 0..D {
            self.vvol[k] += o.vvol[k];
        }
        self.vmax2 = self.vmax2.max(o.vmax2);
        self.amax2 = self.amax2.max(o.amax2);
        if o.dev > self.dev {
            self.dev = o.dev;
            self.dev_slot = o.dev_slot;
        }
        if self.bad.is_none() {
            self.bad = o.bad;
        }
        self
    }

    /// Mean velocity Σ V v / Σ V.
    pub fn mean_velocity(&self) -> [f64; D] {
        let mut m = [0.0; D];
        for k in 0..D {
            m[k] = self.vvol[k] / self.vol;
        }
        m
    }
}

fn first_bad<const D: usize>(x: &[f64; D]) -> Option<f64> {
    x.iter().copied().find(|v| !v.is_finite())
}

/// Particle volumes are V = Δx^D·ρ0/ρ (`vol0` = Δx^D), so the fluid volume is the seeded pore
/// volume N·Δx^D at the reference density (m/ρ would carry the lattice-sum bias of σ0).
/// Reduces the fluid state in fixed chunks, combined in order: deterministic for any thread
/// count. `buf` is reused across steps.
pub(crate) fn fluid_totals<const D: usize>(
    f: &Fluid<D>,
    mass: f64,
    rho0: f64,
    vol0: f64,
    buf: &mut Vec<FluidTotals<D>>,
) -> FluidTotals<D> {
    let n = f.len();
    (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut t = FluidTotals::empty();
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                let (v, a, rho) = (&f.vel[i], &f.acc[i], f.rho[i]);
                if t.bad.is_none() {
                    t.bad = first_bad(&f.pos[i])
                        .map(|x| (i, Quantity::Position, x))
                        .or_else(|| first_bad(v).map(|x| (i, Quantity::Velocity, x)))
                        .or_else(|| first_bad(a).map(|x| (i, Quantity::Acceleration, x)))
                        .or_else(|| (!rho.is_finite() || rho <= 0.0).then_some((i, Quantity::Density, rho)))
                        .or_else(|| (!f.p[i].is_finite()).then_some((i, Quantity::Pressure, f.p[i])));
                }
                let v2: f64 = v.iter().map(|x| x * x).sum();
                let a2: f64 = a.iter().map(|x| x * x).sum();
                let vol = vol0 * rho0 / rho;
                t.ke2 += mass * v2;
                t.vol += vol;
                for k in 0..D {
                    t.vvol[k] += vol * v[k];
                }
                t.vmax2 = t.vmax2.max(v2);
                t.amax2 = t.amax2.max(a2);
                let dev = (rho - rho0).abs() / rho0;
                if dev > t.dev {
                    t.dev = dev;
                    t.dev_slot = i;
                }
            }
            t
        })
        .collect_into_vec(buf);
    buf.iter().fold(FluidTotals::empty(), |acc, t| acc.merge(t))
}

/// Converts a non-finite or over-threshold total into the blow-up error.
pub(crate) fn check<const D: usize>(
    t: &FluidTotals<D>,
    f: &Fluid<D>,
    step: u64,
    time: f64,
    density_error: f64,
    c: f64,
) -> Result<(), SphError> {
    if let Some((slot, quantity, value)) = t.bad {
        return Err(SphError::BlowUp {
            step,
            time,
            particle: f.id[slot] as usize,
            kind: "fluid",
            quantity,
            value,
            hint: "; the time step is too large for the forces (check body force, viscosity and Δx)".into(),
        });
    }
    if t.dev > density_error {
        let mach = t.vmax2.sqrt() / c;
        return Err(SphError::BlowUp {
            step,
            time,
            particle: f.id[t.dev_slot] as usize,
            kind: "fluid",
            quantity: Quantity::DensityDeviation,
            value: t.dev,
            hint: if mach > 1.0 {
                format!(
                    "; above the {:.0} % limit with particles faster than sound (Mach {mach:.3}): the time step \
                     is too large for the forces (check the CFL factors)",
                    density_error * 100.0
                )
            } else {
                format!(
                    "; above the {:.0} % limit: the sound speed c = {c:.4e} m/s is too low (Mach {mach:.3}) \
                     or particles collapsed",
                    density_error * 100.0
                )
            },
        });
    }
    Ok(())
}

/// Steady-state detector: compares ū now with ū one window ago (and, when extrapolating,
/// the change to come, see [`crate::SteadyRule::extrapolate`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SteadyDetector<const D: usize> {
    tolerance: f64,
    window: f64,
    extrapolate: bool,
    t_ref: f64,
    u_ref: Option<[f64; D]>,
    /// |ū − ū_ref| of the last completed window.
    last_change: Option<f64>,
    /// Whether the last window already passed the extrapolated test.
    passed: bool,
}

impl<const D: usize> SteadyDetector<D> {
    pub fn new(tolerance: f64, window: f64, extrapolate: bool, t0: f64) -> Self {
        SteadyDetector { tolerance, window, extrapolate, t_ref: t0, u_ref: None, last_change: None, passed: false }
    }

    /// Feeds the mean velocity at time t; true once |ū − ū_ref| ≤ tol·|ū| over a full window.
    pub fn update(&mut self, t: f64, u: &[f64; D]) -> bool {
        let Some(u_ref) = self.u_ref else {
            self.u_ref = Some(*u);
            self.t_ref = t;
            return false;
        };
        if t - self.t_ref < self.window {
            return false;
        }
        let du: f64 = (0..D).map(|k| (u[k] - u_ref[k]).powi(2)).sum::<f64>().sqrt();
        let un: f64 = u.iter().map(|x| x * x).sum::<f64>().sqrt();
        self.u_ref = Some(*u);
        self.t_ref = t;
        let previous = self.last_change.replace(du);
        if !self.extrapolate {
            return du <= self.tolerance * un;
        }
        let to_come = match previous {
            Some(prev) if du < prev => du * (du / prev) / (1.0 - du / prev),
            _ => f64::INFINITY,
        };
        // Two windows in a row, so a lull between two modes of the start-up does not pass.
        let pass = du + to_come <= self.tolerance * un;
        let steady = pass && self.passed;
        self.passed = pass;
        steady
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_detector_waits_a_window_and_compares() {
        let mut s = SteadyDetector::<2>::new(1e-3, 1.0, false, 0.0);
        assert!(!s.update(0.0, &[1.0, 0.0]));
        assert!(!s.update(0.5, &[1.0, 0.0]), "inside the first window");
        assert!(!s.update(1.0, &[1.01, 0.0]), "1 % change is not steady at tol 1e-3");
        assert!(s.update(2.0, &[1.0105, 0.0]));
    }

    #[test]
    fn extrapolating_detector_waits_for_the_tail_of_a_slow_approach() {
        // ū = 1 − e^{−t/τ} sampled once per window: with τ = 50 windows each window changes ū
        // by ~2 % of what is left, so the one-window test fires once e^{−t/τ}/τ < tol while
        // the change to come is 50 times larger.
        let tau = 50.0;
        let u = |t: f64| [1.0 - (-t / tau).exp(), 0.0];
        let fire = |extrapolate: bool| {
            let mut s = SteadyDetector::<2>::new(1e-3, 1.0, extrapolate, 0.0);
            (0..2000).map(|n| n as f64).find(|&t| s.update(t, &u(t))).unwrap()
        };
        let (one, extrapolated) = (fire(false), fire(true));
        // One window: e^{−t/τ}(e^{1/τ} − 1) ≤ 1e-3 (1 − e^{−t/τ}) from t = τ ln(21.2) = 152.7:
        // fires at 153 with e^{−t/τ} ≈ 4.7 % still to come.
        assert_eq!(one, 153.0);
        // Extrapolated: the last window's change plus its tail, e^{−(t−1)/τ}, ≤ 1e-3 (1 − e^{−t/τ})
        // from t = 1 + τ ln(1001) = 346.4, so t = 347 passes first and 348, the second, fires.
        assert_eq!(extrapolated, 348.0);
        // A run that starts at its limit plus a decaying wiggle is not stopped by the first
        // quiet window if the change then grows.
        let mut s = SteadyDetector::<2>::new(1e-3, 1.0, true, 0.0);
        assert!(!s.update(0.0, &[1.0, 0.0]));
        assert!(!s.update(1.0, &[1.0001, 0.0]), "no earlier window to extrapolate from");
        assert!(!s.update(2.0, &[1.0004, 0.0]), "the change grew");
        assert!(!s.update(3.0, &[1.00041, 0.0]), "first passing window");
        assert!(s.update(4.0, &[1.000411, 0.0]));
    }
}

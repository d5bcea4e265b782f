//! Per-step diagnostics (energy, mean velocity, density deviation, Mach number), blow-up
//! detection and the run summary (steady-state detection: [`crate::steady`]).

use rayon::prelude::*;

use crate::error::{Quantity, SphError};
use crate::neighbours::CHUNK;
use crate::particles::Fluid;
use crate::steady::{Scatter, SteadyCriterion};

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
    /// Which of its tests fired (`None`: not steady).
    pub steady_by: Option<SteadyCriterion>,
    /// The drift test's last evaluation, steady or not (`None`: no statistical rule, or the run
    /// too short to judge).
    pub scatter: Option<Scatter>,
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
    /// Sound speed used and the bound that set it.
    pub sound_speed: crate::sound_speed::Choice,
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

//! The solute's particle fields and its stages in the step. [`crate::Simulation`] calls them
//! in this order, only when a solute was added:
//! 1. [`Solute::before_drift`]: remember each particle's flow-axis coordinate;
//! 2. [`Solute::after_drift`]: find the particles that crossed the periodic face in the drift,
//!    book their solute at the outlet, give them the inlet concentration (the mean of C_in over
//!    the passage of their volume, [`super::InletBoundary::Flux`]), move the tracers;
//! 3. [`Solute::after_evaluate`] (positions, lists and densities of the new state): diffusion
//!    over the step ([`super::diffusion`]), the reservoir strip held at C_in, and on a sampling
//!    time the outlet sample and the tracer positions.
//!
//! Diffusion is explicit: c ← c + τ D_m Σ_j K_ij (c_j − c_i) with τ = dt/n and n the smallest
//! count with τ D_m max_i Σ_j K_ij ≤ 1, so every update is a convex combination of the old
//! values: no concentration leaves the range of the initial and inlet values (no negative
//! concentration, no overshoot), for any Péclet number. The time-step limit
//! [`SoluteConfig::cfl`]·w²/D_m keeps n = 1 on ordered particles.

use super::config::{InletBoundary, SoluteConfig};
use super::diffusion::{mirror_values, rates, DiffusionInput, WallInput};
use super::outlet::{OutletSample, OutletSampler};
use super::paths::{TracerPath, Tracers};
use crate::forces::PairState;
use crate::forces::SoluteIn;
use crate::kernel::Kernel;
use crate::neighbours::NeighbourList;
use crate::space::Space;
use rayon::prelude::*;

/// A passive solute on the fluid particles: one concentration C/C0 per particle (solver
/// order), its inlet, outlet record and tracers.
#[derive(Clone, Debug)]
pub struct Solute<const D: usize> {
    cfg: SoluteConfig,
    /// Simulation time at which the solute started (s): t = 0 of the injection.
    start: f64,
    /// Particle mass (kg; kg/m in 2-D).
    mass: f64,
    c: Vec<f64>,
    rate: Vec<f64>,
    /// The walls' zero-gradient mirror values c̄_w (one per wall particle, diffusion only).
    mirror: Vec<f64>,
    /// max_i Σ_j K_ij of `rate` when the force pass has just filled it for the current
    /// concentrations ([`Solute::fold_in`]); `None`: the diffusion stage makes its own pass.
    folded: Option<f64>,
    /// Flow-axis coordinate before the drift (only when the face is watched).
    x_before: Vec<f64>,
    /// Lower face and length of the flow axis (m).
    lo: f64,
    len: f64,
    /// Width of the reservoir strip of a concentration inlet (m): one kernel support.
    reservoir: f64,
    /// Particle spacing Δx (m): a particle's length along the flow for its passage window.
    dx: f64,
    outlet: OutletSampler,
    tracers: Option<Tracers<D>>,
    injected: f64,
    outflow: f64,
    substeps: u64,
}

impl<const D: usize> Solute<D> {
    /// A solute started at time `start` (s) with C/C0 = `c0[i]` on the fluid (positions
    /// `pos`, velocities `vel`, solver order). `space` gives the flow-axis box, `dx` the
    /// particle spacing and `support` the kernel support radius (m). With an inlet, particles
    /// straddling the face (within Δx/2 downstream, moving downstream) take C_in for the share
    /// of their volume still upstream of it.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        cfg: SoluteConfig,
        start: f64,
        mass: f64,
        c0: Vec<f64>,
        (pos, vel): (&[[f64; D]], &[[f64; D]]),
        space: &Space<D>,
        (dx, support): (f64, f64),
        tracers: Option<Tracers<D>>,
    ) -> Self {
        let n = c0.len();
        let mut outlet = OutletSampler::new(cfg.sample_interval, start);
        outlet.close(start, mass * c0.iter().sum::<f64>());
        let mut s = Solute {
            lo: space.min[cfg.axis],
            len: space.len[cfg.axis],
            reservoir: support,
            dx,
            outlet,
            tracers,
            start,
            mass,
            rate: if cfg.diffusivity > 0.0 { vec![0.0; n] } else { Vec::new() },
            mirror: Vec::new(),
            folded: None,
            x_before: Vec::new(),
            c: c0,
            injected: 0.0,
            outflow: 0.0,
            substeps: 0,
            cfg,
        };
        if let Some(inj) = s.cfg.injection {
            let a = s.cfg.axis;
            for i in 0..n {
                let (past, u) = (pos[i][a] - s.lo, vel[i][a]);
                if u > 0.0 && past < 0.5 * dx {
                    // Its window [t_c − Δx/2u, t_c + Δx/2u], t_c = −past/u, reaches past t = 0.
                    let after = (0.5 * dx - past) / u;
                    let share = after * u / dx;
                    let c_new = (1.0 - share) * s.c[i] + share * inj.mean_over(0.0, after);
                    s.injected += mass * (c_new - s.c[i]);
                    s.c[i] = c_new;
                }
            }
        }
        s
    }

    /// Whether crossings of the face are tracked (an inlet or tracers).
    fn watches_face(&self) -> bool {
        self.cfg.injection.is_some() || self.tracers.is_some()
    }

    /// The diffusive limit C_d w²/D_m (s) for kernel width `w` (m); ∞ for D_m = 0.
    pub(crate) fn dt_limit(&self, w: f64) -> f64 {
        if self.cfg.diffusivity > 0.0 {
            self.cfg.cfl * w * w / self.cfg.diffusivity
        } else {
            f64::INFINITY
        }
    }

    /// Stage 1.
    pub(crate) fn before_drift(&mut self, pos: &[[f64; D]]) {
        if !self.watches_face() {
            return;
        }
        let a = self.cfg.axis;
        self.x_before.resize(pos.len(), 0.0);
        self.x_before.par_iter_mut().zip(pos.par_iter()).for_each(|(b, x)| *b = x[a]);
    }

    /// Stage 2, for the drift over [t0, t0 + dt]. A forward crossing (out through the outlet,
    /// in through the inlet) books +m c at the outlet and sets c to the mean inlet value over
    /// the particle's passage window; a backward crossing books −m c at the outlet and −m c at
    /// the inlet and keeps c (the particle carries its solute back out of the inlet and in at
    /// the outlet).
    pub(crate) fn after_drift(&mut self, pos: &[[f64; D]], t0: f64, dt: f64) {
        if !self.watches_face() {
            return;
        }
        let (a, lo, len) = (self.cfg.axis, self.lo, self.len);
        let half = 0.5 * len;
        for (i, x) in pos.iter().enumerate() {
            let moved = x[a] - self.x_before[i];
            if moved.abs() <= half {
                continue;
            }
            let forward = moved < 0.0;
            let sign = if forward { 1.0 } else { -1.0 };
            // Unwrapped displacement and the fraction of the step before the face was reached.
            let before = self.x_before[i];
            let step = moved + sign * len;
            let to_face = if forward { lo + len - before } else { lo - before };
            let frac = if step != 0.0 { (to_face / step).clamp(0.0, 1.0) } else { 0.0 };
            if let Some(inj) = self.cfg.injection {
                let m = self.mass;
                self.outlet.cross(sign, m, self.c[i]);
                self.outflow += sign * m * self.c[i];
                if forward {
                    let t_c = t0 + frac * dt - self.start;
                    let half_window = 0.5 * self.dx * dt / step;
                    let c_in = inj.mean_over(t_c - half_window, t_c + half_window);
                    self.c[i] = c_in;
                    self.injected += m * c_in;
                } else {
                    self.injected -= m * self.c[i];
                }
            }
            if let Some(t) = self.tracers.as_mut() {
                let k = t.of_slot[i];
                if k != u32::MAX {
                    t.crossed(k as usize, sign as i32, t0 + frac * dt, *x);
                }
            }
        }
    }

    /// Stage 3, for the step [t0, t0 + dt]: diffusion on the new state (`pack`: positions and
    /// densities; `nff` its lists; `walls` the walls' states and lists), the reservoir strip,
    /// and the samples when due.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn after_evaluate(
        &mut self,
        pack: &[PairState<D>],
        pos: &[[f64; D]],
        nff: &NeighbourList,
        walls: Option<WallInput<'_, D>>,
        kernel: &Kernel,
        space: &Space<D>,
        t0: f64,
        dt: f64,
    ) {
        self.diffuse(DiffusionInput { pack, c: &[], nff, walls, kernel, space, mass: self.mass, cut: None }, dt);
        let injection = self.cfg.injection;
        if let (Some(inj), InletBoundary::Reservoir) = (injection, self.cfg.inlet) {
            let c_in = inj.mean_over(t0 - self.start, t0 + dt - self.start);
            let (a, lo, w, m) = (self.cfg.axis, self.lo, self.reservoir, self.mass);
            let mut added = 0.0;
            for (c, x) in self.c.iter_mut().zip(pos) {
                if x[a] - lo < w {
                    added += m * (c_in - *c);
                    *c = c_in;
                }
            }
            self.injected += added;
        }
        let t = t0 + dt;
        if self.outlet.due(t) {
            self.outlet.close(t, self.inventory());
            if let Some(tr) = self.tracers.as_mut() {
                tr.record(t, pos);
            }
        }
    }

    /// The first diffusion pass of the step, folded into the force pass: the walls' mirror
    /// values for `input` (the new state, without concentrations or cut), then what the force
    /// pass needs to gather the rates; `None` without diffusion (D_m = 0). Call
    /// [`Solute::folded`] with the pass's result before stage 3.
    pub(crate) fn fold_in(&mut self, mut input: DiffusionInput<'_, D>) -> Option<(SoluteIn<'_>, &mut [f64])> {
        self.folded = None;
        if self.cfg.diffusivity == 0.0 {
            return None;
        }
        let cut = self.cut();
        self.mirror.resize(input.walls.as_ref().map_or(0, |w| w.pack.len()), 0.0);
        input.cut = cut;
        mirror_values(&mut self.mirror, &DiffusionInput { c: &self.c, ..input });
        Some((SoluteIn { c: &self.c, mirror: &self.mirror, cut }, &mut self.rate))
    }

    /// Records that the force pass filled the rates, with max_i Σ_j K_ij = `k_max` (1/m²).
    pub(crate) fn folded(&mut self, k_max: f64) {
        self.folded = Some(k_max);
    }

    /// The pairs straddling the inlet face that diffusion skips: (axis, half the box length).
    fn cut(&self) -> Option<(usize, f64)> {
        self.cfg.injection.map(|_| (self.cfg.axis, 0.5 * self.len))
    }

    /// Explicit diffusion over `dt`, sub-cycled so each sub-step is a convex update; `input`
    /// without its concentrations and cut (filled here). The first sub-step takes the rates
    /// the force pass gathered, when it did ([`Solute::fold_in`]); the walls' mirror values are
    /// taken afresh in every sub-step.
    fn diffuse(&mut self, mut input: DiffusionInput<'_, D>, dt: f64) {
        let dm = self.cfg.diffusivity;
        if dm == 0.0 {
            return;
        }
        input.cut = self.cut();
        self.mirror.resize(input.walls.as_ref().map_or(0, |w| w.pack.len()), 0.0);
        let mut k_max = match self.folded.take() {
            Some(k) => k,
            None => self.pass(&input),
        };
        let n = (dt * dm * k_max).ceil().max(1.0);
        let tau = dt / n;
        for sub in 0..n as u64 {
            if sub > 0 {
                k_max = self.pass(&input);
            }
            debug_assert!(tau * dm * k_max <= 1.0 + 1e-12);
            let f = tau * dm;
            self.c.par_iter_mut().zip(self.rate.par_iter()).for_each(|(c, r)| *c += f * r);
        }
        self.substeps += n as u64 - 1;
    }

    fn pass(&mut self, input: &DiffusionInput<'_, D>) -> f64 {
        rates(&mut self.rate, &mut self.mirror, &DiffusionInput { c: &self.c, ..*input })
    }

    /// Reorders the per-particle arrays with the fluid (slot k takes slot `order[k]`).
    pub(crate) fn permute(&mut self, order: &[u32]) {
        let c: Vec<f64> = order.iter().map(|&o| self.c[o as usize]).collect();
        self.c = c;
        if let Some(t) = self.tracers.as_mut() {
            t.of_slot = order.iter().map(|&o| t.of_slot[o as usize]).collect();
        }
    }

    /// C/C0 of each fluid particle, in the solver's order ([`crate::Simulation::fluid_ids`]).
    pub fn concentrations(&self) -> &[f64] {
        &self.c
    }
    /// The configuration.
    pub fn config(&self) -> &SoluteConfig {
        &self.cfg
    }
    /// Simulation time at which the solute (and its injection) started (s).
    pub fn start_time(&self) -> f64 {
        self.start
    }
    /// The outlet record: the first sample is the empty interval at the start (its inventory is
    /// the initial solute), then one per sampling interval.
    pub fn outlet_samples(&self) -> &[OutletSample] {
        self.outlet.samples()
    }
    /// The tracer paths (empty without tracers).
    pub fn paths(&self) -> &[TracerPath<D>] {
        self.tracers.as_ref().map_or(&[], |t| &t.paths[..])
    }
    /// Solute that entered through the inlet so far, Σ m c (kg × C/C0): inlet crossings and
    /// the reservoir strip's holding.
    pub fn injected(&self) -> f64 {
        self.injected
    }
    /// Net solute that left through the outlet so far, Σ ± m c (kg × C/C0).
    pub fn outflow(&self) -> f64 {
        self.outflow
    }
    /// Solute in the fluid now, Σ m c (kg × C/C0), summed in solver order.
    pub fn inventory(&self) -> f64 {
        self.mass * self.c.iter().sum::<f64>()
    }
    /// Extra diffusion sub-steps taken so far because a step would not have been a convex
    /// update (0 on ordered particles at the default C_d).
    pub fn substeps(&self) -> u64 {
        self.substeps
    }
}

//! The weakly compressible SPH solver: set-up, one kick–drift–kick step, and a run loop.
//!
//! One step (velocity Verlet / leap-frog in kick–drift–kick form, as the seed prescribes):
//! 1. dt from the acoustic, viscous and force limits ([`crate::timestep`]);
//! 2. kick: v ← v + dt/2·a;
//! 3. drift: r ← r + dt·v (or the transport velocity v + dt/2·a_b), wrapped on periodic axes;
//! 4. evaluate at the new positions (`Simulation::evaluate`): neighbour lists when a particle
//!    has used up half the Verlet skin (cell list, Morton re-sort at most every
//!    `resort_interval` steps), summation density + EOS, Adami wall
//!    extrapolation, accelerations — with the velocity predicted to the end of the step,
//!    v + dt/2·a_old, in the viscous and wall terms (second order for the viscous decay);
//! 5. kick: v ← v + dt/2·a_new;
//! 6. monitor: blow-up/NaN check naming step, particle and quantity; density deviation and
//!    Mach number.
//!
//! With a solute ([`Simulation::add_solute`]) its stages join the step (see
//! [`crate::solute`]): the drift's face crossings feed the outlet record and the inlet, and
//! diffusion follows the evaluation at the new positions.

use crate::cells::CellList;
use crate::config::SimConfig;
use crate::density::{summation_density, Eos};
use crate::error::SphError;
use crate::forces::{accelerations, pack, ForceParams, PairState, WallPass};
use crate::kernel::Kernel;
use crate::monitor::{check, fluid_totals, DtLimit, FluidTotals, StepStats};
use crate::neighbours::{Cutoff, NeighbourList, PairValues};
use crate::particles::{Fluid, WallParticles, Walls};
use crate::problem::ConfigProblem;
use crate::solute::diffusion::{DiffusionInput, WallInput};
use crate::solute::paths::Tracers;
use crate::solute::{plume_moments, PlumeMoments, Solute, SoluteConfig};
use crate::sound_speed;
use crate::space::{norm2, Space};
use crate::timestep::TimeStepLimits;
use crate::wall_surface::{beta, WallSurface};
use crate::walls::extrapolate;
use std::sync::Arc;

mod run;
mod solid;

/// Wall particles with their own (static) cell list and the wall→fluid neighbour lists.
struct WallSet<const D: usize> {
    walls: Walls<D>,
    cells: CellList<D>,
    /// Fluid neighbours of each wall particle.
    nwf: NeighbourList,
    /// Wall neighbours of each fluid particle.
    nfw: NeighbourList,
    /// Packed wall states for the force pass.
    pack: Vec<PairState<D>>,
    /// The solid surface for Morris's mirror, when the scene gives one.
    surface: Option<Arc<dyn WallSurface<D>>>,
    /// Morris's β per fluid–wall pair of `nfw` (with `surface`), at the last list build.
    beta: Option<PairValues>,
}

/// For each mirror particle (the others get `u32::MAX`), the fluid slot nearest to its
/// reflection across the symmetry planes of its mask: the fluid particle it mirrors.
fn mirror_partners<const D: usize>(
    walls: &Walls<D>,
    fluid: &[[f64; D]],
    cells: &CellList<D>,
    space: &Space<D>,
) -> Option<Vec<u32>> {
    let mirror = walls.mirror.as_deref()?;
    use rayon::prelude::*;
    let image = space.min_image();
    Some(
        walls
            .pos
            .par_iter()
            .zip(mirror.par_iter())
            .map(|(x, &m)| {
                if m == 0 {
                    return u32::MAX;
                }
                let r: [f64; D] = std::array::from_fn(|k| {
                    let (lo, hi) = (space.min[k], space.min[k] + space.len[k]);
                    match (m & (1 << k) != 0, x[k] < lo) {
                        (false, _) => x[k],
                        (true, true) => 2.0 * lo - x[k],
                        (true, false) => 2.0 * hi - x[k],
                    }
                });
                let mut best = (f64::INFINITY, u32::MAX);
                cells.for_each_near(&r, |j| {
                    let d = norm2(&image.delta(&r, &fluid[j as usize]));
                    if d < best.0 {
                        best = (d, j);
                    }
                });
                best.1
            })
            .collect(),
    )
}

/// A weakly compressible SPH simulation in D = 2 or 3 dimensions.
pub struct Simulation<const D: usize> {
    config: SimConfig,
    kernel: Kernel,
    space: Space<D>,
    eos: Eos,
    forces: ForceParams<D>,
    sound_speed: sound_speed::Choice,
    reference_length: f64,
    mass: f64,
    /// Reference particle volume Δx^D (m^D).
    vol0: f64,
    nu: f64,
    box_volume: Option<f64>,
    fluid: Fluid<D>,
    walls: Option<WallSet<D>>,
    cells: CellList<D>,
    nff: NeighbourList,
    /// Packed fluid states for the force pass (reused buffer).
    fluid_pack: Vec<PairState<D>>,
    totals: FluidTotals<D>,
    totals_buf: Vec<FluidTotals<D>>,
    time: f64,
    steps: u64,
    evaluations: u64,
    /// Evaluation count at the last Morton re-sort.
    last_resort: u64,
    list_builds: u64,
    /// Fluid positions at the last neighbour-list build (same slot order).
    list_pos: Vec<[f64; D]>,
    /// The passive solute, when one was added.
    solute: Option<Solute<D>>,
    /// The elastic solid stage; `None` (the solid is rigid or absent): no solid cost.
    solid: Option<solid::SolidStage<D>>,
}

impl<const D: usize> Simulation<D> {
    /// Sets up a simulation of fluid particles at `fluid_positions` (m; at rest) and optional
    /// fixed wall particles, and evaluates the initial densities and forces.
    ///
    /// Errors: any bad [`SimConfig`] field (named); D ∉ {2, 3}; no fluid particles; non-finite
    /// positions; a periodic box shorter than two kernel supports; initial density deviation
    /// above `density_error` (overlapping particles, or Δx not matching the seeding).
    pub fn new(
        config: SimConfig,
        fluid_positions: Vec<[f64; D]>,
        walls: Option<WallParticles<D>>,
    ) -> Result<Self, SphError> {
        let n = fluid_positions.len();
        Self::with_velocities(config, fluid_positions, vec![[0.0; D]; n], walls)
    }

    /// As [`Simulation::new`] with initial fluid velocities (m/s).
    pub fn with_velocities(
        config: SimConfig,
        mut fluid_positions: Vec<[f64; D]>,
        fluid_velocities: Vec<[f64; D]>,
        walls: Option<WallParticles<D>>,
    ) -> Result<Self, SphError> {
        config.validate(D)?;
        let kernel = Kernel::new(config.kernel, config.h_over_dx * config.dx, D)?;
        if fluid_positions.is_empty() {
            return Err(SphError::NoFluid);
        }
        if fluid_velocities.len() != fluid_positions.len() {
            return Err(SphError::LengthMismatch {
                kind: "fluid",
                values: fluid_velocities.len(),
                particles: fluid_positions.len(),
            });
        }
        check_finite("fluid position", &fluid_positions)?;
        check_finite("fluid velocity", &fluid_velocities)?;
        let mut walls = walls;
        if let Some(w) = &walls {
            check_finite("wall position", &w.positions)?;
            if let Some(v) = &w.velocities {
                if v.len() != w.positions.len() {
                    return Err(SphError::LengthMismatch {
                        kind: "wall",
                        values: v.len(),
                        particles: w.positions.len(),
                    });
                }
                check_finite("wall velocity", v)?;
            }
            if w.positions.is_empty() {
                walls = None;
            }
        }

        let support = kernel.support_radius();
        let mut space = Space::<D>::open();
        let mut box_volume = None;
        if let Some(d) = &config.domain {
            for k in 0..D {
                space.min[k] = d.min[k];
                space.len[k] = d.max[k] - d.min[k];
                space.periodic[k] = d.periodic[k];
                if d.periodic[k] && space.len[k] < 2.0 * support {
                    return Err(SphError::config(
                        "domain",
                        ConfigProblem::PeriodicTooShort { axis: k, length_m: space.len[k], support_m: support },
                    ));
                }
            }
            box_volume = Some(space.len.iter().product::<f64>());
        }
        for x in fluid_positions.iter_mut() {
            space.wrap(x);
        }

        // Extent for the automatic sound speed: the domain box, else the fluid's bounding box.
        let extent = match &config.domain {
            Some(_) => space.len.iter().copied().fold(f64::INFINITY, f64::min),
            None => bbox_min_extent(&fluid_positions),
        };
        let speed = |v: &[[f64; D]]| v.iter().map(|x| x.iter().map(|a| a * a).sum::<f64>().sqrt()).fold(0.0, f64::max);
        let max_speed =
            speed(&fluid_velocities).max(walls.as_ref().and_then(|w| w.velocities.as_deref()).map_or(0.0, speed));
        let (choice, reference_length) = sound_speed::choose(&config, extent, max_speed, kernel.width())?;
        let c = choice.m_per_s;

        // Mass ρ0/σ0 puts a perfect lattice of spacing Δx exactly at ρ0 (see
        // `Kernel::lattice_number_density`); otherwise the lattice sum's ~1 % bias would sit in
        // every density deviation.
        let mass = config.density / kernel.lattice_number_density(config.dx);
        let mut body = [0.0; D];
        if let Some(f) = &config.body_force {
            body.copy_from_slice(f);
        }
        let eos = Eos { rho0: config.density, c2: c * c };
        let forces = ForceParams {
            mass,
            mu: config.viscosity,
            body,
            eta2: kernel.viscosity_regulariser2(),
            model: config.viscosity_model,
            background_pressure: config
                .transport_velocity
                .then(|| config.background_pressure.unwrap_or(config.density * c * c)),
        };
        let mut fluid = Fluid::new(fluid_positions, fluid_velocities, config.density, config.transport_velocity);
        fluid.vel_eval.clone_from(&fluid.vel);

        let walls = walls.map(|w| {
            let mut w = Walls::new(w, config.density);
            for x in w.pos.iter_mut() {
                space.wrap(x);
            }
            let mut cells = CellList::new();
            cells.build(&w.pos, support * (1.0 + config.neighbour_skin), &space);
            WallSet {
                walls: w,
                cells,
                nwf: NeighbourList::new(),
                nfw: NeighbourList::new(),
                pack: Vec::new(),
                surface: None,
                beta: None,
            }
        });

        let sim_vol0 = config.dx.powi(D as i32);
        let mut sim = Simulation {
            nu: config.kinematic_viscosity(),
            config,
            kernel,
            space,
            eos,
            forces,
            sound_speed: choice,
            reference_length,
            mass,
            vol0: sim_vol0,
            box_volume,
            fluid,
            walls,
            cells: CellList::new(),
            nff: NeighbourList::new(),
            fluid_pack: Vec::new(),
            totals: FluidTotals {
                ke2: 0.0,
                vol: 0.0,
                vvol: [0.0; D],
                vmax2: 0.0,
                amax2: 0.0,
                dev: 0.0,
                dev_slot: 0,
                bad: None,
            },
            totals_buf: Vec::new(),
            time: 0.0,
            steps: 0,
            evaluations: 0,
            last_resort: 0,
            list_builds: 0,
            list_pos: Vec::new(),
            solute: None,
            solid: None,
        };
        sim.evaluate();
        sim.totals = fluid_totals(&sim.fluid, sim.mass, sim.config.density, sim.vol0, &mut sim.totals_buf);
        if sim.totals.dev > sim.config.density_error {
            let slot = sim.totals.dev_slot;
            return Err(SphError::InitialDensity {
                particle: sim.fluid.id[slot] as usize,
                ratio: sim.fluid.rho[slot] / sim.config.density,
                limit: sim.config.density_error,
                dx_m: sim.config.dx,
            });
        }
        check(&sim.totals, &sim.fluid, 0, 0.0, f64::INFINITY, c)?;
        Ok(sim)
    }

    /// Gives the walls their solid surface: the viscous term then uses Morris's mirror at that
    /// surface ([`crate::wall_surface`]) instead of the Adami extrapolated velocity (pressure
    /// and density stay Adami's), for every fixed wall particle; mirror particles keep their
    /// reflected velocity; an elastic solid's particles are not covered (Adami velocity, β = 1).
    /// Lists and forces are rebuilt at once. No effect without walls.
    pub fn with_wall_surface(mut self, surface: Arc<dyn WallSurface<D>>) -> Self {
        if let Some(ws) = self.walls.as_mut() {
            ws.surface = Some(surface);
            self.list_pos.clear();
            self.evaluate();
        }
        self
    }

    /// The wall particles `0..n` that Morris's mirror covers: every fixed wall particle when the
    /// scene gives its wall surface, none without one; an elastic solid's particles (appended
    /// after the fixed walls) keep the Adami velocity and β = 1.
    fn morris_walls(&self) -> usize {
        match &self.walls {
            Some(ws) if ws.surface.is_some() => self.solid.as_ref().map_or(ws.walls.pos.len(), |s| s.first),
            _ => 0,
        }
    }

    /// Stage 4 of the step: neighbour lists (rebuilt only when needed), density, walls, forces
    /// at the current positions and `vel_eval` velocities.
    fn evaluate(&mut self) {
        if self.lists_stale() {
            self.rebuild_lists();
        }
        self.evaluations += 1;
        let mass = self.mass;
        summation_density(
            &mut self.fluid,
            self.walls.as_ref().map(|w| (&w.walls, &w.nfw)),
            &self.nff,
            &self.kernel,
            &self.space,
            mass,
            self.eos,
        );
        let morris_walls = self.morris_walls();
        if let Some(ws) = self.walls.as_mut() {
            extrapolate(
                &mut ws.walls,
                &ws.nwf,
                &self.fluid,
                &self.kernel,
                &self.space,
                &self.forces.body,
                self.eos,
                morris_walls,
            );
        }
        let f = &self.fluid;
        pack(&f.pos, &f.vel_eval, &f.rho, &f.p, &mut self.fluid_pack);
        if let Some(ws) = self.walls.as_mut() {
            let w = &ws.walls;
            pack(&w.pos, &w.vel, &w.rho, &w.p, &mut ws.pack);
        }
        let walls = self.walls.as_ref().map(|w| WallInput { pack: &w.pack[..], nfw: &w.nfw, nwf: &w.nwf });
        let (pack, nff, kernel, space, mass) = (&self.fluid_pack[..], &self.nff, &self.kernel, &self.space, self.mass);
        let input = DiffusionInput { pack, c: &[], nff, walls, kernel, space, mass, cut: None };
        let solute = self.solute.as_mut().and_then(|s| s.fold_in(input));
        let folded = solute.is_some();
        let k_max = accelerations(
            &mut self.fluid.acc,
            self.fluid.shift.as_deref_mut(),
            &self.fluid_pack,
            self.walls.as_ref().map(|w| WallPass { states: &w.pack[..], nfw: &w.nfw, beta: w.beta.as_ref() }),
            &self.nff,
            &self.kernel,
            &self.space,
            &self.forces,
            solute,
        );
        if let (true, Some(s)) = (folded, self.solute.as_mut()) {
            s.folded(k_max);
        }
        self.solid_reactions();
    }

    /// Verlet-list test: the lists hold every pair within support·(1 + skin) at the last
    /// build, so they still hold every pair within the support while no particle has moved
    /// more than skin·support/2 since (a pair closes by at most twice the largest
    /// displacement).
    fn lists_stale(&self) -> bool {
        if self.list_pos.len() != self.fluid.len() {
            return true;
        }
        let limit = 0.5 * self.config.neighbour_skin * self.kernel.support_radius();
        let limit2 = limit * limit;
        let image = self.space.min_image();
        use rayon::prelude::*;
        self.fluid.pos.par_iter().zip(self.list_pos.par_iter()).any(|(x, x0)| norm2(&image.delta(x, x0)) >= limit2)
            || self.solid_moved(limit)
    }

    /// Cell list, Morton re-sort (when `resort_interval` steps have passed), and the
    /// fluid–fluid, fluid–wall and wall–fluid lists at radius support·(1 + skin).
    fn rebuild_lists(&mut self) {
        let radius = self.kernel.support_radius() * (1.0 + self.config.neighbour_skin);
        self.cells.build(&self.fluid.pos, radius, &self.space);
        if self.list_builds == 0 || self.evaluations >= self.last_resort + self.config.resort_interval {
            let order = self.cells.morton_order();
            self.fluid.permute(&order);
            if let Some(s) = self.solute.as_mut() {
                s.permute(&order);
            }
            self.cells.build(&self.fluid.pos, radius, &self.space);
            self.last_resort = self.evaluations;
        }
        self.list_builds += 1;
        self.solid_rebuild_cells(radius);
        let cut = Cutoff::Uniform(radius);
        self.nff.build(&self.fluid.pos, &self.fluid.pos, &self.cells, &self.space, cut, true);
        let morris_walls = self.morris_walls();
        if let Some(ws) = self.walls.as_mut() {
            ws.nfw.build(&self.fluid.pos, &ws.walls.pos, &ws.cells, &self.space, cut, false);
            ws.nwf.build(&ws.walls.pos, &self.fluid.pos, &self.cells, &self.space, cut, false);
            ws.walls.partner = mirror_partners(&ws.walls, &self.fluid.pos, &self.cells, &self.space);
            if let Some(surface) = &ws.surface {
                let image = self.space.min_image();
                let (fluid, walls, mirror) = (&self.fluid.pos, &ws.walls.pos, ws.walls.mirror.as_deref());
                ws.beta = Some(ws.nfw.pair_values(|i, j| {
                    if j >= morris_walls || mirror.is_some_and(|m| m[j] != 0) {
                        return 1.0;
                    }
                    let d = image.delta(&walls[j], &fluid[i]);
                    let wall: [f64; D] = std::array::from_fn(|k| fluid[i][k] + d[k]);
                    beta(surface.entry(fluid[i], wall))
                }));
            }
        }
        self.list_pos.clone_from(&self.fluid.pos);
    }

    /// Number of neighbour-list builds so far (the Verlet skin makes them rarer than steps).
    pub fn neighbour_list_builds(&self) -> u64 {
        self.list_builds
    }

    /// The time-step limits for the current state.
    pub fn time_step_limits(&self) -> TimeStepLimits {
        let w = self.kernel.width();
        let lim = TimeStepLimits::new(
            &self.config.cfl,
            w,
            self.sound_speed.m_per_s,
            self.totals.vmax2.sqrt(),
            self.nu,
            self.totals.amax2.sqrt(),
        );
        match &self.solute {
            Some(s) => lim.with_diffusive(s.dt_limit(w)),
            None => lim,
        }
    }

    /// Advances one adaptive step.
    pub fn step(&mut self) -> Result<StepStats<D>, SphError> {
        self.step_capped(f64::INFINITY)
    }

    /// Advances one step of at most `dt_max` seconds.
    pub fn step_capped(&mut self, dt_max: f64) -> Result<StepStats<D>, SphError> {
        let lim = self.time_step_limits();
        let mut dt = lim.dt();
        let mut which = if dt == lim.acoustic {
            DtLimit::Acoustic
        } else if dt == lim.viscous {
            DtLimit::Viscous
        } else if dt == lim.force {
            DtLimit::Force
        } else {
            DtLimit::Diffusive
        };
        if dt_max < dt {
            dt = dt_max;
            which = DtLimit::EndTime;
        }
        let half = 0.5 * dt;
        self.solid_begin_step(dt)?;
        let space = self.space;
        let t0 = self.time;
        if let Some(s) = self.solute.as_mut() {
            s.before_drift(&self.fluid.pos);
        }
        {
            let Fluid { pos, vel, vel_eval, acc, shift, .. } = &mut self.fluid;
            let shift = shift.as_deref();
            use rayon::prelude::*;
            vel.par_iter_mut()
                .zip(vel_eval.par_iter_mut())
                .zip(acc.par_iter())
                .zip(pos.par_iter_mut())
                .enumerate()
                .for_each(|(i, (((v, ve), a), x))| {
                    for k in 0..D {
                        v[k] += half * a[k];
                    }
                    let adv = match shift {
                        Some(s) => {
                            let mut t = *v;
                            for k in 0..D {
                                t[k] += half * s[i][k];
                            }
                            t
                        }
                        None => *v,
                    };
                    for k in 0..D {
                        x[k] += dt * adv[k];
                        ve[k] = v[k] + half * a[k];
                    }
                    space.wrap(x);
                });
        }
        if let Some(s) = self.solute.as_mut() {
            s.after_drift(&self.fluid.pos, t0, dt);
        }
        self.steps += 1;
        self.time += dt;
        if let Some((slot, x)) = self.fluid.pos.iter().enumerate().find(|(_, x)| x.iter().any(|v| !v.is_finite())) {
            return Err(SphError::BlowUp {
                step: self.steps,
                time: self.time,
                particle: self.fluid.id[slot] as usize,
                kind: "fluid",
                quantity: crate::error::Quantity::Position,
                value: x.iter().copied().find(|v| !v.is_finite()).unwrap_or(f64::NAN),
                hint: "; the time step is too large for the forces".into(),
            });
        }
        self.evaluate();
        if let Some(s) = self.solute.as_mut() {
            let walls = self.walls.as_ref().map(|w| WallInput { pack: &w.pack[..], nfw: &w.nfw, nwf: &w.nwf });
            s.after_evaluate(&self.fluid_pack, &self.fluid.pos, &self.nff, walls, &self.kernel, &self.space, t0, dt);
        }
        {
            use rayon::prelude::*;
            let Fluid { vel, acc, .. } = &mut self.fluid;
            vel.par_iter_mut().zip(acc.par_iter()).for_each(|(v, a)| {
                for k in 0..D {
                    v[k] += half * a[k];
                }
            });
        }
        self.solid_end_step(dt);
        self.totals = fluid_totals(&self.fluid, self.mass, self.config.density, self.vol0, &mut self.totals_buf);
        check(&self.totals, &self.fluid, self.steps, self.time, self.config.density_error, self.sound_speed.m_per_s)?;
        let t = &self.totals;
        let max_speed = t.vmax2.sqrt();
        Ok(StepStats {
            step: self.steps,
            time: self.time,
            dt,
            dt_limit: which,
            kinetic_energy: 0.5 * t.ke2,
            mean_velocity: t.mean_velocity(),
            max_speed,
            max_density_deviation: t.dev,
            max_deviation_particle: self.fluid.id[t.dev_slot] as usize,
            mach: max_speed / self.sound_speed.m_per_s,
            density_warning: t.dev > self.config.density_warning,
        })
    }

    /// Starts a passive solute now: C/C0 = `initial(x)` on every fluid particle, the
    /// injection's t = 0 at the current time, tracers chosen among the particles just upstream
    /// of the inlet face. Replaces a solute added before.
    ///
    /// Errors: a bad [`SoluteConfig`] field (named); an initial value that is not finite;
    /// tracers asked for but no particle moving downstream near the face.
    pub fn add_solute(&mut self, config: SoluteConfig, initial: impl Fn(&[f64; D]) -> f64) -> Result<(), SphError> {
        config.validate(D, &self.space.periodic)?;
        let c0: Vec<f64> = self.fluid.pos.iter().map(&initial).collect();
        if let Some(slot) = c0.iter().position(|c| !c.is_finite()) {
            return Err(SphError::InitialConcentration {
                particle: self.fluid.id[slot] as usize,
                position: self.fluid.pos[slot].to_vec(),
                value: c0[slot],
            });
        }
        let a = config.axis;
        let tracers = if config.paths > 0 {
            let f = &self.fluid;
            let hi = self.space.min[a] + self.space.len[a];
            let t = Tracers::choose(
                config.paths,
                &f.pos,
                &f.vel,
                &f.id,
                a,
                hi,
                self.space.len[a],
                self.kernel.support_radius(),
            );
            if t.paths.is_empty() {
                return Err(SphError::NoTracerPaths { axis: a });
            }
            Some(t)
        } else {
            None
        };
        let sizes = (self.config.dx, self.kernel.support_radius());
        let state = (&self.fluid.pos[..], &self.fluid.vel[..]);
        self.solute = Some(Solute::new(config, self.time, self.mass, c0, state, &self.space, sizes, tracers));
        Ok(())
    }

    /// The solute, when one was added.
    pub fn solute(&self) -> Option<&Solute<D>> {
        self.solute.as_ref()
    }

    /// Moments of the solute along `axis` about `reference` (m; minimum images on a periodic
    /// axis); `None` without a solute.
    pub fn solute_moments(&self, axis: usize, reference: f64) -> Option<PlumeMoments> {
        let s = self.solute.as_ref()?;
        Some(plume_moments(&self.fluid.pos, s.concentrations(), self.mass, &self.space, axis, reference))
    }

    /// The configuration the simulation runs with.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }
    /// The kernel (kind, h, support radius).
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }
    /// Sound speed c (m/s), chosen automatically unless fixed in the config.
    pub fn sound_speed(&self) -> f64 {
        self.sound_speed.m_per_s
    }
    /// Reference length L used for the sound speed and the steady window (m).
    pub fn reference_length(&self) -> f64 {
        self.reference_length
    }
    /// Particle mass ρ0/σ0 ≈ ρ0·Δx^D (kg; kg/m in 2-D), σ0 the lattice number density.
    pub fn particle_mass(&self) -> f64 {
        self.mass
    }
    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Number of fluid particles.
    pub fn fluid_len(&self) -> usize {
        self.fluid.len()
    }
    /// Fluid positions (m), in the solver's (Morton) order; see [`Simulation::fluid_ids`].
    pub fn fluid_positions(&self) -> &[[f64; D]] {
        &self.fluid.pos
    }
    /// Fluid velocities (m/s), solver order.
    pub fn fluid_velocities(&self) -> &[[f64; D]] {
        &self.fluid.vel
    }
    /// Fluid densities (kg/m³), solver order.
    pub fn fluid_densities(&self) -> &[f64] {
        &self.fluid.rho
    }
    /// Fluid pressures (Pa, relative to the reference state), solver order.
    pub fn fluid_pressures(&self) -> &[f64] {
        &self.fluid.p
    }
    /// Fluid accelerations (m/s²) from the last evaluation, solver order.
    pub fn fluid_accelerations(&self) -> &[[f64; D]] {
        &self.fluid.acc
    }
    /// Input-order index of the fluid particle in each solver slot.
    pub fn fluid_ids(&self) -> &[u32] {
        &self.fluid.id
    }
    /// Wall positions (m), input order; `None` without walls.
    pub fn wall_positions(&self) -> Option<&[[f64; D]]> {
        self.walls.as_ref().map(|w| &w.walls.pos[..])
    }
    /// Wall extrapolated (Adami) velocities 2u_wall − ũ (m/s), input order.
    pub fn wall_velocities(&self) -> Option<&[[f64; D]]> {
        self.walls.as_ref().map(|w| &w.walls.vel[..])
    }
    /// Wall densities from the inverse EOS (kg/m³), input order.
    pub fn wall_densities(&self) -> Option<&[f64]> {
        self.walls.as_ref().map(|w| &w.walls.rho[..])
    }
    /// Wall extrapolated pressures (Pa), input order.
    pub fn wall_pressures(&self) -> Option<&[f64]> {
        self.walls.as_ref().map(|w| &w.walls.p[..])
    }
    /// Directed fluid–fluid neighbour pairs in the current lists.
    pub fn fluid_fluid_pairs(&self) -> usize {
        self.nff.pairs()
    }
    /// Total fluid mass (kg; kg/m in 2-D): constant by construction.
    pub fn fluid_mass(&self) -> f64 {
        self.mass * self.fluid.len() as f64
    }
    /// Total fluid momentum Σ m v (kg·m/s), summed in solver order.
    pub fn fluid_momentum(&self) -> [f64; D] {
        let mut p = [0.0; D];
        for v in &self.fluid.vel {
            for k in 0..D {
                p[k] += self.mass * v[k];
            }
        }
        p
    }
}

fn check_finite<const D: usize>(what: &'static str, v: &[[f64; D]]) -> Result<(), SphError> {
    match v.iter().position(|x| x.iter().any(|a| !a.is_finite())) {
        Some(index) => Err(SphError::NotFinite { what, index, value: v[index].to_vec() }),
        None => Ok(()),
    }
}

fn bbox_min_extent<const D: usize>(p: &[[f64; D]]) -> f64 {
    (0..D)
        .map(|k| {
            let (lo, hi) = p.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x[k]), h.max(x[k])));
            hi - lo
        })
        .fold(f64::INFINITY, f64::min)
}

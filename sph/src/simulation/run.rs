//! The run loop (stop rules, steady state) and the Darcy read-out of a [`Simulation`].

use super::Simulation;
use crate::config::StopRule;
use crate::error::SphError;
use crate::monitor::{RunSummary, StepStats};
use crate::steady::{DriftTest, RelativeChange, SteadyCriterion, SteadyDetector};
use std::ops::ControlFlow;

impl<const D: usize> Simulation<D> {
    /// Steps until a [`StopRule`] fires, calling `observer` after every step. The end time is
    /// hit exactly (the last step is shortened). An invalid rule (none given, NaN or
    /// non-positive end time, window or tolerance) is a [`SphError::Config`] before any step.
    pub fn run(
        &mut self,
        stop: StopRule,
        mut observer: impl FnMut(&StepStats<D>) + Send,
    ) -> Result<RunSummary<D>, SphError> {
        self.run_observed(stop, |_, s| {
            observer(s);
            ControlFlow::Continue(())
        })
    }

    /// As [`Simulation::run`], with an observer that sees the whole simulation after every step
    /// (particle snapshots, profile checks: it picks its own cadence from `StepStats::step` or
    /// the time) while the run loop and its steady-state detector carry on, so observing does
    /// not change the steps taken. `ControlFlow::Break` ends the run after that step (the
    /// summary then covers the steps so far, `steady` false), e.g. when the observer's own
    /// output fails.
    ///
    /// The loop runs on a thread of the current rayon pool (the calling thread waits): each
    /// step makes about ten short parallel loops, and called from outside the pool every one
    /// of them would wake a worker and put the caller to sleep, a futex round trip that cost
    /// ~20 % of the CPU time of a 1 600-particle 2-D run. `observer` is called on that thread.
    pub fn run_observed(
        &mut self,
        stop: StopRule,
        observer: impl FnMut(&Self, &StepStats<D>) -> ControlFlow<()> + Send,
    ) -> Result<RunSummary<D>, SphError> {
        stop.validate()?;
        // `rayon::scope` runs its closure on a pool thread (injecting it when called from outside).
        rayon::scope(|_| self.run_loop(stop, observer))
    }

    fn run_loop(
        &mut self,
        stop: StopRule,
        mut observer: impl FnMut(&Self, &StepStats<D>) -> ControlFlow<()>,
    ) -> Result<RunSummary<D>, SphError> {
        let viscous_time = self.reference_length * self.reference_length / self.nu;
        let e = self.forces.body;
        let en = e.iter().map(|x| x * x).sum::<f64>().sqrt();
        // The box length along the force, when the box is periodic wherever the force points.
        let transit = (self.box_volume.is_some() && en > 0.0 && (0..D).all(|k| e[k] == 0.0 || self.space.periodic[k]))
            .then(|| (0..D).map(|k| e[k].abs() / en * self.space.len[k]).sum::<f64>());
        let mut detector = stop.steady.map(|s| {
            let window = s.window.unwrap_or(0.05 * viscous_time);
            let drift = s.statistical.map(|r| DriftTest::new(r, Some(e), viscous_time, transit));
            SteadyDetector::new(RelativeChange::new(s.tolerance, window, s.extrapolate, self.time), drift)
        });
        let (mut steps, mut warn_steps, mut max_dev) = (0u64, 0u64, self.totals.dev);
        let mut steady_by: Option<SteadyCriterion> = None;
        loop {
            if let Some(t_end) = stop.end_time {
                // Relative slack so round-off in the accumulated time cannot add a tiny step.
                if self.time >= t_end * (1.0 - 1e-12) {
                    break;
                }
            }
            if stop.max_steps.is_some_and(|m| steps >= m) {
                break;
            }
            let cap = stop.end_time.map_or(f64::INFINITY, |t| t - self.time);
            let s = self.step_capped(cap)?;
            steps += 1;
            max_dev = max_dev.max(s.max_density_deviation);
            warn_steps += s.density_warning as u64;
            if observer(self, &s).is_break() {
                break;
            }
            if let Some(d) = detector.as_mut() {
                steady_by = d.update(s.time, &s.mean_velocity);
                if steady_by.is_some() {
                    break;
                }
            }
        }
        let q = self.superficial_velocity();
        Ok(RunSummary {
            steps,
            time: self.time,
            steady: steady_by.is_some(),
            steady_by,
            scatter: detector.and_then(|d| d.scatter()),
            mean_velocity: self.totals.mean_velocity(),
            superficial_velocity: q,
            permeability: self.permeability(),
            max_density_deviation: max_dev,
            density_warning_steps: warn_steps,
            sound_speed: self.sound_speed,
        })
    }

    /// Superficial velocity q = Σ_f V_f v_f / V_box, V_f = Δx^D ρ0/ρ_f (m/s); `None` without a
    /// domain box.
    pub fn superficial_velocity(&self) -> Option<[f64; D]> {
        let vb = self.box_volume?;
        let mut q = [0.0; D];
        for k in 0..D {
            q[k] = self.totals.vvol[k] / vb;
        }
        Some(q)
    }

    /// Darcy permeability along the body force, k = μ (q·f̂)/(ρ0 |f|) (m²); `None` without a
    /// domain box or a body force.
    pub fn permeability(&self) -> Option<f64> {
        let q = self.superficial_velocity()?;
        let f = &self.forces.body;
        let fn2: f64 = f.iter().map(|x| x * x).sum();
        if fn2 == 0.0 {
            return None;
        }
        let qf: f64 = (0..D).map(|k| q[k] * f[k]).sum::<f64>() / fn2.sqrt();
        Some(self.config.viscosity * qf / (self.config.density * fn2.sqrt()))
    }
}

#[cfg(test)]
mod tests {
    use crate::{Domain, SimConfig, Simulation, StopRule};
    use std::ops::ControlFlow;

    #[test]
    fn observer_sees_the_state_after_each_step_and_can_stop_the_run() {
        let dx = 1e-5;
        let cfg = SimConfig {
            dx,
            body_force: Some(vec![1e-3, 0.0]),
            domain: Some(Domain { min: vec![0.0, 0.0], max: vec![12.0 * dx, 12.0 * dx], periodic: vec![true, true] }),
            ..Default::default()
        };
        let fluid: Vec<[f64; 2]> =
            (0..144).map(|i| [((i % 12) as f64 + 0.5) * dx, ((i / 12) as f64 + 0.5) * dx]).collect();
        let mut sim = Simulation::<2>::new(cfg, fluid, None).unwrap();
        let mut seen = Vec::new();
        let stop = StopRule { max_steps: Some(10), end_time: None, steady: None };
        let s = sim
            .run_observed(stop, |sim, st| {
                assert_eq!((sim.steps(), sim.time()), (st.step, st.time));
                seen.push(st.step);
                if st.step == 4 {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .unwrap();
        assert_eq!(seen, [1, 2, 3, 4]);
        assert_eq!((s.steps, s.steady, sim.steps()), (4, false, 4));
    }
}

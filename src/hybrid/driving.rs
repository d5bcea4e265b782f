//! The run's driving and scales, chosen from the pore network before the first step (no trial
//! runs): the body force, the peak velocity it will produce, the length the sound speed and the
//! steady-state window are built on.
//!
//! - Peak velocity per unit gradient: twice the largest mean velocity |Q|/A of the network's
//!   conduits, its throats and its pores' sections in the two faces of the axis (a Poiseuille
//!   peak is 1.5–2 × the mean; the face sections are conduits of the mirror-periodic box), at
//!   least twice the mean interstitial velocity k/(μ φ).
//! - Length L: the diameter of the largest pore the flow passes (2 × its inscribed radius); the
//!   slowest viscous mode of the pore space lives there.
//! - Body force: the gradient G that makes the peak Reynolds number U L / ν equal the run's
//!   target, by default [`TARGET_REYNOLDS`] (creeping flow: k does not depend on it),
//!   f = G / ρ0. A solute stage asks for more (≈ 1): the steps per pore volume grow as 1/Re
//!   while the step is viscous-limited, and the mean arrival V/Q holds for any steady flow.
//!
//! The solver's automatic sound speed then takes U and L (Morris's three bounds, raised to the
//! value that keeps the step viscous-limited), and the steady window is 0.05 L²/ν.
//!
//! - Sound-speed floor ([`Driving::sound_speed_floor`]): the body force stands for a drop
//!   G·L_axis across the crop. Where the pore space is not a prismatic channel the steady flow
//!   holds part of it as pressure differences in the body-force frame, and the fluid builds them
//!   by compressing, by up to δ ≈ G·L_axis/(ρ0 c²) (the largest density deviation measured on
//!   the Leopard 20³ crop: 0.75 / 1.4 × that on x / y). While they build, ū overshoots its
//!   steady value and creeps back; the part still to relax is ≈ [`COMPRESSIBILITY_EXCESS`] δ
//!   (sitting 2026-12-25-sph-image-sound-speed). The floor keeps it below half the steady
//!   tolerance ε: c² ≥ 2·7·G·L_axis/(ρ0 ε), so that the stop waits only for the viscous modes.
//!   Not where the voxel graph's pressure falls linearly (a prismatic channel, largest
//!   deviation D ≤ [`LINEAR_PRESSURE`] of the drop): there is nothing to build, and the floor
//!   would only add steps. The graph's D does not give the magnitude: 0.32 / 0.81 on that
//!   crop's x / y, below the particles' deviation by 2.3 / 1.7×. Only in creeping flow
//!   (Re ≤ [`TARGET_REYNOLDS`]), where the relative-change test ends the run: faster drivings
//!   (a solute stage, Re ≈ 1) end by the drift test after a transit of the box, a fixed
//!   simulated time, so their steps would grow as c. Below [`TARGET_REYNOLDS`] G is taken at
//!   it: the flow is linear in G, so at one c a weaker driving takes the same steps to the same
//!   k (Leopard 20³ x at 4.27 m/s: 463 steps, 1409.27 / 1409.26 mD at Re 0.01 / 0.001), where
//!   a floor at the run's own G (1.35 m/s at Re 0.001) takes 1 728 (sitting
//!   2026-12-25-sph-image-sound-speed-floor).

use super::network_flow::NetworkFlow;
use poresph_sph::sound_speed::pressure_drop_sound_speed;
use serde::Serialize;

/// ū's excess over its steady value while the pressure field builds, per unit of the run's
/// largest density deviation: on the Leopard 20³ crop along x at K = 1, k at the automatic c
/// (0.89 m/s) and at twice it stopped +0.81 / +0.34 % above k at 8×, with largest density
/// deviations 1.23e-3 / 3.98e-4 (6.6 / 8.5 δ).
pub const COMPRESSIBILITY_EXCESS: f64 = 7.0;

/// The largest deviation of the voxel graph's pressure from a linear fall, as a fraction of the
/// drop, below which the graph is a prismatic channel: the graph is solved to a relative
/// residual of 1e-8 ([`super::initial_field`]), 1e-16 by the direct solve on the tests' ducts.
pub const LINEAR_PRESSURE: f64 = 1e-6;

/// Peak Reynolds number the driving aims at by default.
pub const TARGET_REYNOLDS: f64 = 0.01;

/// The driving of an image run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Driving {
    /// Mean pressure gradient G the body force stands for (Pa/m).
    pub gradient_pa_per_m: f64,
    /// Body force per unit mass f = G / ρ0 (m/s²).
    pub body_force_m_per_s2: f64,
    /// Expected peak velocity U (m/s).
    pub peak_velocity_m_per_s: f64,
    /// Reference length L (m).
    pub reference_length_m: f64,
    /// U L / ν.
    pub reynolds: f64,
    /// Flow rate the network predicts through the image for G (m³/s).
    pub network_flow_rate_m3_per_s: f64,
}

impl Driving {
    /// The smallest sound speed (m/s) at which the compressibility excess
    /// [`COMPRESSIBILITY_EXCESS`]·G·L/(ρ0 c²) is at most half the steady tolerance `tolerance`,
    /// for a crop `length` m long along the axis, in fluid of density `rho` kg/m³, with G the
    /// gradient at [`TARGET_REYNOLDS`] when the run's Reynolds number is below it (creeping flow
    /// is linear in G: at one c the run takes the same steps to the same k at any G, so a
    /// weaker driving gets the same c). Zero where the steady pressure deviates from the linear
    /// drop by at most [`LINEAR_PRESSURE`] of it (`deviation`,
    /// [`super::initial_density::largest_pressure_deviation`]) and above [`TARGET_REYNOLDS`].
    pub fn sound_speed_floor(&self, length: f64, deviation: f64, rho: f64, tolerance: f64) -> f64 {
        if self.reynolds > TARGET_REYNOLDS || deviation <= LINEAR_PRESSURE {
            return 0.0;
        }
        let delta = tolerance / (2.0 * COMPRESSIBILITY_EXCESS);
        let creeping = self.gradient_pa_per_m * TARGET_REYNOLDS / self.reynolds;
        pressure_drop_sound_speed(creeping * length, rho, delta)
    }

    /// The same scales driven by the gradient `gradient` (Pa/m) instead: in creeping flow the
    /// velocity, the Reynolds number and the flow rate scale with G (fluid density `rho` kg/m³).
    pub fn at_gradient(self, gradient: f64, rho: f64) -> Driving {
        let s = gradient / self.gradient_pa_per_m;
        Driving {
            gradient_pa_per_m: gradient,
            body_force_m_per_s2: gradient / rho,
            peak_velocity_m_per_s: self.peak_velocity_m_per_s * s,
            reference_length_m: self.reference_length_m,
            reynolds: self.reynolds * s,
            network_flow_rate_m3_per_s: self.network_flow_rate_m3_per_s * s,
        }
    }
}

/// Chooses the driving for `network` (voxel edge `h` m, fluid fraction `porosity` of the box,
/// density `rho` kg/m³, viscosity `mu` Pa·s) at the peak Reynolds number `reynolds` (> 0).
pub fn choose(network: &NetworkFlow, h: f64, porosity: f64, (rho, mu): (f64, f64), reynolds: f64) -> Driving {
    let k = network.k_m2();
    let nu = mu / rho;
    let per_gradient = 2.0 * network.max_conduit_velocity_per_gradient(h).max(k / (mu * porosity.max(1e-12)));
    let r = network.largest_pore_radius().max(1.0);
    let length = 2.0 * r * h;
    let peak = reynolds * nu / length;
    let gradient = peak / per_gradient;
    let area = network.result.area_m2;
    Driving {
        gradient_pa_per_m: gradient,
        body_force_m_per_s2: gradient / rho,
        peak_velocity_m_per_s: peak,
        reference_length_m: length,
        reynolds,
        network_flow_rate_m3_per_s: k * area * gradient / mu,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use poresph_network::conductance::ConductanceModel;
    use poresph_network::grid::{Axis, Dims, Grid};

    #[test]
    fn the_peak_velocity_covers_a_face_section_narrower_than_any_throat() {
        // A chamber 7 x 7 voxels across and 10 long along x, open to each x face only through a
        // 2 x 2 hole in the face layer: in the mirror-periodic box every particle of the flow
        // passes those 4 voxels. Mass conservation puts the mean velocity through them at
        // Q / A_hole, so the expected peak can be no lower (an inequality: no tolerance).
        let dims = Dims::new(9, 9, 12).unwrap();
        let hole = |c: usize| (4..6).contains(&c);
        let chamber = |c: usize| (1..8).contains(&c);
        let pore = Grid::from_fn(dims, |z, y, x| match x {
            0 | 11 => hole(z) && hole(y),
            _ => chamber(z) && chamber(y),
        });
        let (h, rho, mu) = (1e-6, 1000.0, 1e-3);
        let network = NetworkFlow::solve(&pore, h, Axis::X, mu, ConductanceModel::default()).unwrap();
        assert!(network.result.percolating);
        let porosity = pore.fraction_true();
        let d = choose(&network, h, porosity, (rho, mu), TARGET_REYNOLDS);
        let through_hole = d.network_flow_rate_m3_per_s / (4.0 * h * h);
        assert!(
            d.peak_velocity_m_per_s >= through_hole,
            "expected peak {:.4e} m/s below the mean {through_hole:.4e} m/s through the face holes",
            d.peak_velocity_m_per_s
        );
    }
}

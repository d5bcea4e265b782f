//! Particle snapshots as VTK PolyData (`.vtp`): fluid and wall particles as points with velocity,
//! density, pressure and a `wall` flag. 2-D runs are written in the plane z = 0.

use crate::export::vtk::{DataArray, PolyData};

/// Borrowed particle state of one frame (SI units), fluid first, then walls.
#[derive(Clone, Copy, Debug)]
pub struct ParticleView<'a, const D: usize> {
    /// Fluid positions (m).
    pub fluid_positions: &'a [[f64; D]],
    /// Fluid velocities (m/s).
    pub fluid_velocities: &'a [[f64; D]],
    /// Fluid densities (kg/m³).
    pub fluid_density: &'a [f64],
    /// Fluid pressures (Pa).
    pub fluid_pressure: &'a [f64],
    /// Wall positions (m), if the scene has walls.
    pub wall_positions: Option<&'a [[f64; D]]>,
    /// Wall surface velocities (m/s, a sliding plate's velocity), same length as
    /// `wall_positions`; `None`: walls at rest.
    pub wall_velocities: Option<&'a [[f64; D]]>,
    /// Wall densities (kg/m³, Adami-extrapolated), same length as `wall_positions`.
    pub wall_density: Option<&'a [f64]>,
    /// Wall pressures (Pa, Adami-extrapolated).
    pub wall_pressure: Option<&'a [f64]>,
}

impl<'a, const D: usize> ParticleView<'a, D> {
    /// The current state of `sim`; `wall_velocities` as the field says.
    pub fn of(sim: &'a poresph_sph::Simulation<D>, wall_velocities: Option<&'a [[f64; D]]>) -> Self {
        ParticleView {
            fluid_positions: sim.fluid_positions(),
            fluid_velocities: sim.fluid_velocities(),
            fluid_density: sim.fluid_densities(),
            fluid_pressure: sim.fluid_pressures(),
            wall_positions: sim.wall_positions(),
            wall_velocities,
            wall_density: sim.wall_densities(),
            wall_pressure: sim.wall_pressures(),
        }
    }
}

fn to3<const D: usize>(p: &[f64; D]) -> [f64; 3] {
    std::array::from_fn(|i| if i < D { p[i] } else { 0.0 })
}

/// Builds the PolyData of one frame: arrays `velocity_m_per_s` (walls: their surface velocity,
/// 0 at rest),
/// `density_kg_per_m3`, `pressure_Pa` (walls: the extrapolated values when given, else 0) and
/// `wall` (0 fluid, 1 wall).
pub fn particles_polydata<const D: usize>(view: &ParticleView<'_, D>) -> PolyData {
    let walls = view.wall_positions.unwrap_or(&[]);
    let nf = view.fluid_positions.len();
    let points: Vec<[f64; 3]> = view.fluid_positions.iter().chain(walls).map(to3).collect();
    let mut vel: Vec<[f64; 3]> =
        view.fluid_velocities.iter().chain(view.wall_velocities.unwrap_or(&[])).map(to3).collect();
    vel.resize(points.len(), [0.0; 3]);
    let pad = |v: &[f64], w: Option<&[f64]>| {
        let mut v = v.to_vec();
        v.extend_from_slice(w.unwrap_or(&[]));
        v.resize(points.len(), 0.0);
        v
    };
    let wall: Vec<f64> = (0..points.len()).map(|i| if i < nf { 0.0 } else { 1.0 }).collect();
    PolyData {
        point_data: vec![
            DataArray::vector("velocity_m_per_s", &vel),
            DataArray::scalar("density_kg_per_m3", pad(view.fluid_density, view.wall_density)),
            DataArray::scalar("pressure_Pa", pad(view.fluid_pressure, view.wall_pressure)),
            DataArray::scalar("wall", wall),
        ],
        points,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fluid_then_walls_in_the_plane() {
        let view = ParticleView::<2> {
            fluid_positions: &[[1.0, 2.0]],
            fluid_velocities: &[[0.5, 0.0]],
            fluid_density: &[1000.0],
            fluid_pressure: &[3.0],
            wall_positions: Some(&[[1.0, -0.5], [2.0, -0.5]]),
            wall_velocities: Some(&[[0.25, 0.0], [0.25, 0.0]]),
            wall_density: Some(&[999.0, 998.0]),
            wall_pressure: None,
        };
        let p = particles_polydata(&view);
        assert_eq!(p.points, vec![[1.0, 2.0, 0.0], [1.0, -0.5, 0.0], [2.0, -0.5, 0.0]]);
        assert_eq!(p.point_data[3].values, vec![0.0, 1.0, 1.0]);
        assert_eq!(p.point_data[0].values, vec![0.5, 0.0, 0.0, 0.25, 0.0, 0.0, 0.25, 0.0, 0.0]);
        assert_eq!(p.point_data[1].values, vec![1000.0, 999.0, 998.0]);
        assert_eq!(p.point_data[2].values, vec![3.0, 0.0, 0.0]);
        let mut out = Vec::new();
        p.write_to(&mut out).unwrap();
    }
}

//! A measured sphere packing (centres from a file, e.g. Finney's random dense packing of
//! ball bearings) voxelised in a box: solid wherever a voxel centre lies within the radius
//! of a centre. No analytic permeability; the packing's own solid fraction is recorded.

use super::error::{require, Range};
use super::packs::paint_sphere;
use super::{dims_of, try_grid, GenerateError, Sample};
use serde_json::json;

/// Parameters of a voxelised measured packing. Lengths are in the centres' own unit.
#[derive(Clone, Debug)]
pub struct MeasuredPack {
    /// Sphere centres `[x, y, z]`.
    pub centres: Vec<[f64; 3]>,
    /// Where the centres came from (file name), for the sidecar.
    pub source: String,
    /// Sphere radius (all equal).
    pub radius: f64,
    /// Voxel edge.
    pub voxel: f64,
    /// The box's corner `[x, y, z]` (the low faces of voxel (0, 0, 0)).
    pub origin: [f64; 3],
    /// Box shape `[nz, ny, nx]`, voxels (not periodic: spheres cut by a face are cut).
    pub dims: [usize; 3],
}

/// Voxelises a [`MeasuredPack`]: voxel (z, y, x) has its centre at origin + (x + ½, y + ½,
/// z + ½) × voxel and is solid when that point is within `radius` of a centre.
pub fn measured_pack(p: &MeasuredPack) -> Result<Sample, GenerateError> {
    let dims = dims_of(p.dims)?;
    require("sphere radius (m)", p.radius, Range::Positive)?;
    require("voxel edge (m)", p.voxel, Range::Positive)?;
    for o in p.origin {
        require("box origin (m)", o, Range::Finite)?;
    }
    let r = p.radius / p.voxel;
    let mut solid = try_grid(dims, false)?;
    let mut inside = 0usize;
    for c in &p.centres {
        // [z, y, x] in voxels from the box corner.
        let v = [2, 1, 0].map(|k| (c[k] - p.origin[k]) / p.voxel);
        let n = [dims.nz, dims.ny, dims.nx];
        if (0..3).all(|k| v[k] > -r && v[k] < n[k] as f64 + r) {
            paint_sphere(&mut solid, v, r, false);
            inside += 1;
        }
    }
    let pore = solid.map(|&s| !s);
    Ok(Sample {
        pore,
        kind: "measured_pack",
        parameters: json!({
            "centres": p.source, "radius": p.radius, "voxel_edge": p.voxel, "origin_xyz": p.origin,
            "dims": p.dims, "radius_voxels": r, "spheres_touching_the_box": inside,
        }),
        analytic: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn pack(centres: Vec<[f64; 3]>, voxel: f64, dims: [usize; 3]) -> MeasuredPack {
        MeasuredPack { centres, source: "test".into(), radius: 1.0, voxel, origin: [0.0; 3], dims }
    }

    /// A sphere of radius 10 voxels: the voxel-centre count is its volume within the
    /// rasterisation's surface noise (4224 lattice points against 4189, +0.8 %, for a centre on
    /// a voxel corner; the count's error grows like the surface, R² of R³); 2 % is far below a
    /// radius off by half a voxel (±15 %).
    #[test]
    fn a_sphere_has_its_volume() {
        let s = measured_pack(&pack(vec![[2.0, 2.0, 2.0]], 0.1, [40, 40, 40])).unwrap();
        let solid = s.pore.dims().len() - s.pore.count_true();
        let exact = 4.0 / 3.0 * PI * 1000.0;
        assert!((solid as f64 / exact - 1.0).abs() < 0.02, "{solid} voxels against {exact}");
    }

    /// Axes: a sphere off-centre along x only lands off-centre along the image's x (fastest)
    /// axis, and one cut by the box keeps only its inside part (a half sphere at the face).
    #[test]
    fn axes_and_cut_spheres() {
        let s = measured_pack(&pack(vec![[0.0, 2.0, 2.0]], 0.1, [40, 40, 40])).unwrap();
        let solid = s.pore.dims().len() - s.pore.count_true();
        let half = 2.0 / 3.0 * PI * 1000.0;
        assert!((solid as f64 / half - 1.0).abs() < 0.02, "{solid} voxels against {half}");
        assert!(!*s.pore.get(20, 20, 0) && *s.pore.get(0, 20, 20) && *s.pore.get(20, 0, 20));
        assert!(measured_pack(&MeasuredPack { radius: 0.0, ..pack(vec![], 0.1, [4, 4, 4]) }).is_err());
    }
}

//! A pore network as VTK PolyData: pores as points (centroids, m) with their radii and
//! volumes, throats as lines with radius, area and length. Open the `.vtp` in ParaView and
//! apply a Glyph (sphere, scale by `inscribed_radius_m`) or Tube filter.

use super::vtk::{DataArray, PolyData};
use poresph_network::extract::Network;

/// PolyData of `net` with coordinates scaled by the voxel size `h` (m).
pub fn network_polydata(net: &Network, h: f64) -> PolyData {
    let p = &net.pores;
    let t = &net.throats;
    let pts = p.centroid.iter().map(|c| c.map(|v| v * h)).collect();
    PolyData {
        points: pts,
        lines: t.conns.clone(),
        point_data: vec![
            DataArray::scalar("inscribed_radius_m", p.inscribed_radius.iter().map(|r| r * h).collect()),
            DataArray::scalar("equivalent_radius_m", p.equivalent_radius.iter().map(|r| r * h).collect()),
            DataArray::scalar("volume_m3", p.volume.iter().map(|v| v * h * h * h).collect()),
            DataArray::scalar("faces_touched_bits", p.faces.iter().map(|&f| f as f64).collect()),
        ],
        cell_data: vec![
            DataArray::scalar("inscribed_radius_m", t.inscribed_radius.iter().map(|r| r * h).collect()),
            DataArray::scalar("area_m2", t.area.iter().map(|a| a * h * h).collect()),
            DataArray::scalar("shape_factor", t.shape_factor.clone()),
            DataArray::scalar("total_length_m", (0..t.len()).map(|i| t.total_length(i) * h).collect()),
        ],
    }
}

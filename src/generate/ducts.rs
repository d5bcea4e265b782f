//! Straight channels: circular tube, square duct, stack of parallel plates.

use super::error::{require, Range};
use super::{coord, dims_of, mask_from_fn, per_axis, transverse, Analytic, GenerateError, Sample};
use poresph_analytic as analytic;
use poresph_network::grid::Axis;
use serde_json::json;

/// A circular tube along `axis` through a solid box.
#[derive(Clone, Debug)]
pub struct Tube {
    /// Box shape `[nz, ny, nx]`, voxels.
    pub dims: [usize; 3],
    /// Tube radius, voxels (> 0).
    pub radius: f64,
    /// Tube axis.
    pub axis: Axis,
    /// Offset of the tube centre from the box centre along the two transverse axes, in
    /// `[z, y, x]` order of those axes (e.g. `[dy, dx]` for a z tube), voxels.
    pub offset: [f64; 2],
}

/// Rasterises a [`Tube`]: voxel centres within `radius` of the axis line are pore.
/// Analytic k = π R⁴ / (8 A_box) along the axis (Hagen–Poiseuille), 0 across.
pub fn tube(p: &Tube) -> Result<Sample, GenerateError> {
    let dims = dims_of(p.dims)?;
    let [a, b] = transverse(p.axis);
    let (na, nb) = (dims.extent(a) as f64, dims.extent(b) as f64);
    let (ca, cb) = (na / 2.0 + p.offset[0], nb / 2.0 + p.offset[1]);
    let r = p.radius;
    for offset in p.offset {
        require("tube centre offset", offset, Range::Finite)?;
    }
    if r.is_nan() || r <= 0.0 || ca - r < 0.0 || ca + r > na || cb - r < 0.0 || cb + r > nb {
        let section = [dims.extent(a), dims.extent(b)];
        return Err(GenerateError::TubeDoesNotFit { radius: r, centre: [ca, cb], section });
    }
    let pore = mask_from_fn(dims, |z, y, x| {
        let (u, v) = (coord(a, z, y, x) as f64 + 0.5 - ca, coord(b, z, y, x) as f64 + 0.5 - cb);
        u * u + v * v <= r * r
    })?;
    let k = analytic::tube(r, na * nb);
    Ok(Sample {
        pore,
        kind: "tube",
        parameters: json!({ "dims": p.dims, "radius_voxels": r, "axis": p.axis, "centre_offset_voxels": p.offset }),
        analytic: Some(Analytic {
            axis: p.axis,
            permeability_voxel2: k,
            per_axis_voxel2: per_axis(p.axis, Some(k), Some(0.0)),
            formula: "k = pi R^4 / (8 A_box)".into(),
            source: "Hagen-Poiseuille, exact for the ideal circular tube (the voxel staircase differs at O(1/R))"
                .into(),
        }),
    })
}

/// A square duct of side `side` along `axis`, centred in a solid box.
#[derive(Clone, Debug)]
pub struct SquareDuct {
    /// Box shape `[nz, ny, nx]`, voxels.
    pub dims: [usize; 3],
    /// Duct side, voxels; must leave solid on both sides of both transverse axes.
    pub side: usize,
    /// Duct axis.
    pub axis: Axis,
}

/// Rasterises a [`SquareDuct`] (voxel-aligned walls, so the shape is exact).
/// Analytic k = 0.0351442537 s⁴ / A_box along the axis, 0 across.
pub fn square_duct(p: &SquareDuct) -> Result<Sample, GenerateError> {
    let dims = dims_of(p.dims)?;
    let [a, b] = transverse(p.axis);
    let (na, nb) = (dims.extent(a), dims.extent(b));
    let s = p.side;
    if s == 0 || s + 2 > na || s + 2 > nb {
        return Err(GenerateError::DuctDoesNotFit { side: s, section: [na, nb] });
    }
    let (a0, b0) = ((na - s) / 2, (nb - s) / 2);
    let pore = mask_from_fn(dims, |z, y, x| {
        let (u, v) = (coord(a, z, y, x), coord(b, z, y, x));
        (a0..a0 + s).contains(&u) && (b0..b0 + s).contains(&v)
    })?;
    let k = analytic::square_duct(s as f64, (na * nb) as f64);
    Ok(Sample {
        pore,
        kind: "square_duct",
        parameters: json!({ "dims": p.dims, "side_voxels": s, "axis": p.axis }),
        analytic: Some(Analytic {
            axis: p.axis,
            permeability_voxel2: k,
            per_axis_voxel2: per_axis(p.axis, Some(k), Some(0.0)),
            formula: "k = 0.0351442537 s^4 / A_box".into(),
            source: "square-duct Poiseuille series (ground-truth.md section 3, V2)".into(),
        }),
    })
}

/// A periodic stack of parallel plates normal to `normal`: pore gaps of `gap` voxels every
/// `period` voxels.
#[derive(Clone, Debug)]
pub struct Plates {
    /// Box shape `[nz, ny, nx]`, voxels; the extent along `normal` must be a multiple of `period`.
    pub dims: [usize; 3],
    /// Pore gap H, voxels (0 < H < period).
    pub gap: usize,
    /// Period P (gap + solid layer), voxels.
    pub period: usize,
    /// Axis normal to the plates.
    pub normal: Axis,
}

/// Rasterises [`Plates`]: layer `i` along the normal is pore when `i mod P < H`. Porosity is
/// exactly H/P. Analytic k = H³ / (12 P) along both in-plane axes, 0 across.
pub fn plates(p: &Plates) -> Result<Sample, GenerateError> {
    let dims = dims_of(p.dims)?;
    let n = dims.extent(p.normal);
    if p.gap == 0 || p.gap >= p.period || n % p.period != 0 {
        return Err(GenerateError::PlatesDoNotTile { normal: p.normal, extent: n, gap: p.gap, period: p.period });
    }
    let pore = mask_from_fn(dims, |z, y, x| coord(p.normal, z, y, x) % p.period < p.gap)?;
    let k = analytic::parallel_plates(p.gap as f64, p.period as f64);
    let flow = transverse(p.normal)[1];
    Ok(Sample {
        pore,
        kind: "parallel_plates",
        parameters: json!({ "dims": p.dims, "gap_voxels": p.gap, "period_voxels": p.period, "normal": p.normal }),
        analytic: Some(Analytic {
            axis: flow,
            permeability_voxel2: k,
            per_axis_voxel2: Axis::ALL.map(|a| Some(if a == p.normal { 0.0 } else { k })),
            formula: "k = H^3 / (12 P)".into(),
            source: "plane Poiseuille flow, exact (ground-truth.md section 3)".into(),
        }),
    })
}

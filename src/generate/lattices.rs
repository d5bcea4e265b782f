//! Periodic arrays: spheres on SC / BCC / FCC lattices, parallel cylinders on square /
//! hexagonal lattices. The box holds a whole number of cells, so the sample is periodic.

use super::error::{require, Range};
use super::{coord, dims_of, mask_from_fn, per_axis, transverse, Analytic, GenerateError, Sample};
use poresph_analytic as analytic;
use poresph_network::grid::Axis;
use serde::Serialize;
use serde_json::json;
use std::f64::consts::PI;

/// Cubic sphere lattice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum SphereLattice {
    /// Simple cubic: one sphere per cell, at the cell centre.
    Sc,
    /// Body-centred cubic: corners + centre, two per cell.
    Bcc,
    /// Face-centred cubic: corners + face centres, four per cell.
    Fcc,
}

impl SphereLattice {
    /// The lattice in poresph-analytic, which holds its basis and touching fraction.
    pub fn cubic(self) -> analytic::CubicLattice {
        match self {
            SphereLattice::Sc => analytic::CubicLattice::Sc,
            SphereLattice::Bcc => analytic::CubicLattice::Bcc,
            SphereLattice::Fcc => analytic::CubicLattice::Fcc,
        }
    }

    /// Solid fraction at which neighbouring spheres touch: π/6, √3π/8, √2π/6.
    pub fn touching_fraction(self) -> f64 {
        self.cubic().touching_fraction()
    }

    /// Sphere centres in one cell, as fractions of the cell side: the SC sphere at the cell
    /// centre, BCC and FCC with a sphere on the cell corner (as the docs of [`SphereLattice`]).
    fn sites(self) -> impl Iterator<Item = [f64; 3]> {
        let origin = if self == SphereLattice::Sc { [0.5; 3] } else { [0.0; 3] };
        self.cubic().sites(origin)
    }
}

/// A cubic array of equal spheres.
#[derive(Clone, Debug)]
pub struct SphereArray {
    /// Lattice type.
    pub lattice: SphereLattice,
    /// Solid volume fraction c of the ideal spheres (0 < c ≤ touching fraction).
    pub solid_fraction: f64,
    /// Cells along each side of the cubic box.
    pub cells: usize,
    /// Cell side L, voxels.
    pub cell_voxels: usize,
}

/// Squared distance from `p` to the nearest periodic image of `b`, both in a cell of side `l`.
#[inline]
fn periodic_dist2(p: &[f64], b: &[f64], l: &[f64]) -> f64 {
    p.iter()
        .zip(b)
        .zip(l)
        .map(|((&p, &b), &l)| {
            let d = p - b;
            let d = d - l * (d / l).round();
            d * d
        })
        .sum()
}

/// Rasterises a [`SphereArray`]: a voxel is solid when its centre lies within the radius
/// a = L (3c / (4π n))^{1/3} of a lattice site (n sites per cell). Analytic permeability for SC
/// only (Zick & Homsy / Sangani & Acrivos tables); BCC/FCC tables are not available
/// (ground-truth.md §1.4), so none is claimed.
pub fn sphere_array(p: &SphereArray) -> Result<Sample, GenerateError> {
    let c = p.solid_fraction;
    let touching = p.lattice.touching_fraction();
    require("solid fraction", c, Range::open_closed(0.0, touching))?;
    let n = p.cells * p.cell_voxels;
    if p.cells == 0 || p.cell_voxels < 2 {
        let (cells, cell_voxels) = (p.cells, p.cell_voxels);
        return Err(GenerateError::TooSmallLattice { lattice: "sphere array", cells, cell_voxels, length: n });
    }
    let dims = dims_of([n, n, n])?;
    let l = p.cell_voxels as f64;
    let per_cell = p.lattice.cubic().spheres_per_cell();
    let a = l * analytic::sphere_radius_over_cell(c, per_cell);
    let sites: Vec<[f64; 3]> = p.lattice.sites().map(|b| b.map(|f| f * l)).collect();
    let pore = mask_from_fn(dims, |z, y, x| {
        let q = [z, y, x].map(|i| (i % p.cell_voxels) as f64 + 0.5);
        sites.iter().all(|s| periodic_dist2(&q, s, &[l; 3]) > a * a)
    })?;
    let analytic = match p.lattice {
        SphereLattice::Sc => analytic::sc_spheres_k_over_l2(c).map(|k| Analytic {
            axis: Axis::Z,
            permeability_voxel2: k * l * l,
            per_axis_voxel2: [Some(k * l * l); 3],
            formula: "k = L^2 f(c), f from the SC-array drag tables, PCHIP-interpolated".into(),
            source:
                "Sangani & Acrivos 1982 (IJMF 8:343) series for c <= 0.3, Zick & Homsy 1982 (JFM 115:13) Table 2 above"
                    .into(),
        }),
        SphereLattice::Bcc | SphereLattice::Fcc => None,
    };
    Ok(Sample {
        pore,
        kind: "sphere_array",
        parameters: json!({
            "lattice": p.lattice, "solid_fraction": c, "cells": p.cells, "cell_voxels": p.cell_voxels,
            "sphere_radius_voxels": a, "spheres_per_cell": per_cell,
        }),
        analytic,
    })
}

/// Lattice of parallel cylinders.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum CylinderLattice {
    /// Square cell L × L, one cylinder at the centre.
    Square,
    /// Hexagonal (triangular) packing in an L × round(√3 L) cell with two cylinders.
    Hexagonal,
}

/// A periodic array of parallel cylinders along `axis`.
#[derive(Clone, Debug)]
pub struct CylinderArray {
    /// Lattice type.
    pub lattice: CylinderLattice,
    /// Solid area fraction c of the ideal cylinders in the cross-section.
    pub solid_fraction: f64,
    /// Cylinder axis.
    pub axis: Axis,
    /// Cells along each transverse axis.
    pub cells: usize,
    /// Cell side L along the first transverse axis, voxels.
    pub cell_voxels: usize,
    /// Box length along the cylinder axis, voxels.
    pub length: usize,
}

/// Rasterises a [`CylinderArray`]. Square lattice: radius a = L √(c/π); analytic permeability
/// from the Sangani & Acrivos (transverse) and collocation (parallel) tables. Hexagonal: the
/// rectangular cell L × round(√3 L) makes the lattice only approximately hexagonal on the voxel
/// grid, a = √(c L L' / (2π)); no finite-c table exists (ground-truth.md §2.4), so none is claimed.
pub fn cylinder_array(p: &CylinderArray) -> Result<Sample, GenerateError> {
    let c = p.solid_fraction;
    if p.cells == 0 || p.cell_voxels < 2 || p.length == 0 {
        let (cells, cell_voxels, length) = (p.cells, p.cell_voxels, p.length);
        return Err(GenerateError::TooSmallLattice { lattice: "cylinder array", cells, cell_voxels, length });
    }
    let lu = p.cell_voxels as f64;
    let (lv_vox, sites): (usize, Vec<[f64; 2]>) = match p.lattice {
        CylinderLattice::Square => (p.cell_voxels, vec![[0.5 * lu, 0.5 * lu]]),
        CylinderLattice::Hexagonal => {
            let lv = (3f64.sqrt() * lu).round() as usize;
            (lv, vec![[0.0, 0.0], [0.5 * lu, 0.5 * lv as f64]])
        }
    };
    let lv = lv_vox as f64;
    let a = (c * lu * lv / (sites.len() as f64 * PI)).sqrt();
    // Touching: nearest-neighbour distance / 2 (square: L/2; hexagonal: half the shortest of
    // the cell edge L and the centre–corner distance).
    let nearest = match p.lattice {
        CylinderLattice::Square => lu,
        CylinderLattice::Hexagonal => lu.min((0.25 * lu * lu + 0.25 * lv * lv).sqrt()),
    };
    if !(c > 0.0 && a <= 0.5 * nearest) {
        return Err(GenerateError::CylindersOverlap { solid_fraction: c, radius: a, touching: 0.5 * nearest });
    }
    let [ta, tb] = transverse(p.axis);
    let mut zyx = [0usize; 3];
    zyx[p.axis.dims_index()] = p.length;
    zyx[ta.dims_index()] = p.cells * p.cell_voxels;
    zyx[tb.dims_index()] = p.cells * lv_vox;
    let dims = dims_of(zyx)?;
    let pore = mask_from_fn(dims, |z, y, x| {
        let q = [(coord(ta, z, y, x) % p.cell_voxels) as f64 + 0.5, (coord(tb, z, y, x) % lv_vox) as f64 + 0.5];
        sites.iter().all(|s| periodic_dist2(&q, s, &[lu, lv]) > a * a)
    })?;
    let analytic = match p.lattice {
        CylinderLattice::Square => {
            let par = analytic::square_cylinders_parallel_k_over_l2(c).map(|k| k * lu * lu);
            let perp = analytic::square_cylinders_transverse_k_over_l2(c).map(|k| k * lu * lu);
            par.map(|k| Analytic {
                axis: p.axis,
                permeability_voxel2: k,
                per_axis_voxel2: per_axis(p.axis, Some(k), perp),
                formula: "k = L^2 f(c): parallel and transverse square-array tables, PCHIP-interpolated".into(),
                source: "parallel: Sparrow-Loeffler collocation (ground-truth.md 2.3); transverse: Sangani & Acrivos 1982 (IJMF 8:193) Table 1".into(),
            })
        }
        CylinderLattice::Hexagonal => None,
    };
    Ok(Sample {
        pore,
        kind: "cylinder_array",
        parameters: json!({
            "lattice": p.lattice, "solid_fraction": c, "axis": p.axis, "cells": p.cells,
            "cell_voxels": [p.cell_voxels, lv_vox], "length_voxels": p.length, "cylinder_radius_voxels": a,
        }),
        analytic,
    })
}

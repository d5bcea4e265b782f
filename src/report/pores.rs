//! The `poresph pores` report: the classification of the pore and solid phases as one
//! serialisable document (JSON) and its text table. Fractions are of the whole image volume
//! (so pore fractions are porosities); volumes are in m³ when the voxel size is known.

use poresph_network::classify::{ClassTotals, Classification, Component, ComponentClass, Faces};
use poresph_network::grid::Axis;
use serde::Serialize;
use std::fmt::Write;

/// Totals of a set of pore components.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PoreTotals {
    /// Number of components.
    pub components: u64,
    /// Their voxels.
    pub voxels: u64,
    /// Their voxels over the image's.
    pub porosity: f64,
    /// Their volume (m³); `None` when the voxel size is unknown.
    pub volume_m3: Option<f64>,
}

/// Totals of a set of solid components.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SolidTotals {
    /// Number of components.
    pub components: u64,
    /// Their voxels.
    pub voxels: u64,
    /// Their voxels over the image's.
    pub fraction: f64,
    /// Their volume (m³); `None` when the voxel size is unknown.
    pub volume_m3: Option<f64>,
}

/// One component as the report lists it.
#[derive(Clone, Debug, Serialize)]
pub struct ComponentRow {
    /// Label id (C order of the component's first voxel).
    pub id: u32,
    /// Voxels.
    pub voxels: u64,
    /// Smallest `[z, y, x]`.
    pub bbox_min_zyx: [u32; 3],
    /// Largest `[z, y, x]`.
    pub bbox_max_zyx: [u32; 3],
    /// Faces touched, such as `x-x+y-` or `none`.
    pub faces: String,
    /// The same as bits x−, x+, y−, y+, z−, z+ (bit 0 … 5).
    pub faces_bits: u8,
    /// Percolating, blind or isolated.
    pub class: ComponentClass,
}

/// Per-axis values `{x, y, z}`.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PerAxis<T> {
    /// Along x.
    pub x: T,
    /// Along y.
    pub y: T,
    /// Along z.
    pub z: T,
}

/// Percolating pore totals per axis and along any axis.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Percolating {
    /// Along x.
    pub x: PoreTotals,
    /// Along y.
    pub y: PoreTotals,
    /// Along z.
    pub z: PoreTotals,
    /// Along at least one axis.
    pub any: PoreTotals,
}

/// The pore phase's part of the report.
#[derive(Clone, Debug, Serialize)]
pub struct PorePhase {
    /// Number of pore components.
    pub components: usize,
    /// Porosity of the components percolating along each axis.
    pub percolating_porosity: PerAxis<f64>,
    /// Percolating totals.
    pub percolating: Percolating,
    /// Touching a face, spanning no axis.
    pub blind: PoreTotals,
    /// Touching no face (closed pores).
    pub isolated: PoreTotals,
    /// Every pore component, in id order.
    pub pore_components: Vec<ComponentRow>,
}

/// The solid phase's part of the report.
#[derive(Clone, Debug, Serialize)]
pub struct SolidPhase {
    /// Solid fraction of the image.
    pub fraction: f64,
    /// Number of solid components.
    pub components: usize,
    /// Solid components touching no face.
    pub floating_grains: SolidTotals,
    /// Each of them, in id order.
    pub floating_grain_components: Vec<ComponentRow>,
}

/// Everything `poresph pores` reports.
#[derive(Clone, Debug, Serialize)]
pub struct PoresReport {
    /// Input file.
    pub image: String,
    /// `[nz, ny, nx]`.
    pub dims: [usize; 3],
    /// Voxel edge (m), when known.
    pub voxel_size_m: Option<f64>,
    /// 6, 18 or 26.
    pub connectivity: u32,
    /// Pore fraction of the image.
    pub porosity: f64,
    /// Pore phase, when it was labeled.
    #[serde(flatten)]
    pub pore: Option<PorePhase>,
    /// Solid phase, when it was labeled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solid: Option<SolidPhase>,
    /// Largest pore components for the table (not serialised: the JSON lists all).
    #[serde(skip)]
    largest: Vec<ComponentRow>,
    /// Solid components touching a face, for the table.
    #[serde(skip)]
    solid_touching: Option<SolidTotals>,
    /// All solid, for the table.
    #[serde(skip)]
    solid_all: Option<SolidTotals>,
}

fn volume(voxels: u64, h: Option<f64>) -> Option<f64> {
    h.map(|h| voxels as f64 * h * h * h)
}

fn pore_totals(t: &ClassTotals, h: Option<f64>) -> PoreTotals {
    PoreTotals { components: t.components, voxels: t.voxels, porosity: t.fraction, volume_m3: volume(t.voxels, h) }
}

fn solid_totals(t: &ClassTotals, h: Option<f64>) -> SolidTotals {
    SolidTotals { components: t.components, voxels: t.voxels, fraction: t.fraction, volume_m3: volume(t.voxels, h) }
}

/// `x-x+…` for the faces of `f`, `none` for none.
fn faces_name(f: Faces) -> String {
    let mut s = String::new();
    for axis in Axis::ALL {
        for (bit, sign) in [(Faces::low(axis), '-'), (Faces::high(axis), '+')] {
            if f.0 & bit != 0 {
                s.push_str(axis.name());
                s.push(sign);
            }
        }
    }
    if s.is_empty() {
        s.push_str("none");
    }
    s
}

fn row(c: &Component) -> ComponentRow {
    ComponentRow {
        id: c.id,
        voxels: c.voxels,
        bbox_min_zyx: c.bbox.min,
        bbox_max_zyx: c.bbox.max,
        faces: faces_name(c.faces),
        faces_bits: c.faces.0,
        class: c.class(),
    }
}

impl PoresReport {
    /// The report of the classifications of `image` (at least one phase).
    pub fn new(
        image: &std::path::Path,
        voxel_size_m: Option<f64>,
        porosity: f64,
        pore: Option<&Classification>,
        solid: Option<&Classification>,
    ) -> Self {
        let h = voxel_size_m;
        let any = pore.or(solid).expect("at least one phase was classified");
        let pore_phase = pore.map(|p| {
            let along = |a: Axis| pore_totals(p.percolating_along(a), h);
            PorePhase {
                components: p.components.len(),
                percolating_porosity: PerAxis {
                    x: p.percolating_along(Axis::X).fraction,
                    y: p.percolating_along(Axis::Y).fraction,
                    z: p.percolating_along(Axis::Z).fraction,
                },
                percolating: Percolating {
                    x: along(Axis::X),
                    y: along(Axis::Y),
                    z: along(Axis::Z),
                    any: pore_totals(&p.percolating_any, h),
                },
                blind: pore_totals(&p.blind, h),
                isolated: pore_totals(&p.isolated, h),
                pore_components: p.components.iter().map(row).collect(),
            }
        });
        let largest = pore
            .map(|p| {
                let mut by_size: Vec<&Component> = p.components.iter().collect();
                by_size.sort_by(|a, b| b.voxels.cmp(&a.voxels).then(a.id.cmp(&b.id)));
                by_size.into_iter().take(5).map(row).collect()
            })
            .unwrap_or_default();
        let solid_phase = solid.map(|s| SolidPhase {
            fraction: s.phase.fraction,
            components: s.components.len(),
            floating_grains: solid_totals(&s.isolated, h),
            floating_grain_components: s.components.iter().filter(|c| c.faces.is_empty()).map(row).collect(),
        });
        let solid_touching = solid.map(|s| {
            let mut t = s.percolating_any;
            t.components += s.blind.components;
            t.voxels += s.blind.voxels;
            t.fraction += s.blind.fraction;
            solid_totals(&t, h)
        });
        PoresReport {
            image: image.display().to_string(),
            dims: any.dims.zyx(),
            voxel_size_m,
            connectivity: any.connectivity.count(),
            porosity,
            pore: pore_phase,
            solid: solid_phase,
            largest,
            solid_touching,
            solid_all: solid.map(|s| solid_totals(&s.phase, h)),
        }
    }

    /// The text table `poresph pores` prints.
    pub fn table(&self) -> String {
        let h = self.voxel_size_m;
        let mut s = String::new();
        let [nz, ny, nx] = self.dims;
        let voxel = match h {
            Some(h) => format!("{h:.4e} m"),
            None => "size unknown (pass --voxel-size for volumes in m³)".into(),
        };
        let _ =
            writeln!(s, "{}: {nz}x{ny}x{nx} (z,y,x), {}-connectivity, voxel {voxel}", self.image, self.connectivity);
        let _ = writeln!(s, "porosity {:.6} (fraction of image volume)", self.porosity);
        let header = |s: &mut String, title: &str| {
            let _ = writeln!(
                s,
                "\n{title:<28} {:>12} {:>14} {:>10} {:>14}",
                "components", "voxels", "fraction", "volume [m³]"
            );
        };
        let line = |s: &mut String, name: &str, components: u64, voxels: u64, fraction: f64, vol: Option<f64>| {
            let vol = vol.map(|v| format!("{v:.4e}")).unwrap_or_else(|| "-".into());
            let _ = writeln!(s, "  {name:<26} {components:>12} {voxels:>14} {fraction:>10.6} {vol:>14}");
        };
        let pore_line =
            |s: &mut String, name: &str, t: &PoreTotals| line(s, name, t.components, t.voxels, t.porosity, t.volume_m3);
        let solid_line = |s: &mut String, name: &str, t: &SolidTotals| {
            line(s, name, t.components, t.voxels, t.fraction, t.volume_m3)
        };
        if let Some(p) = &self.pore {
            header(&mut s, "pore phase");
            let voxels: u64 = p.pore_components.iter().map(|c| c.voxels).sum();
            let all = PoreTotals {
                components: p.components as u64,
                voxels,
                porosity: self.porosity,
                volume_m3: volume(voxels, h),
            };
            pore_line(&mut s, "all", &all);
            for (axis, t) in [("x", &p.percolating.x), ("y", &p.percolating.y), ("z", &p.percolating.z)] {
                pore_line(&mut s, &format!("percolating along {axis}"), t);
            }
            pore_line(&mut s, "percolating (any axis)", &p.percolating.any);
            pore_line(&mut s, "blind (dead-end)", &p.blind);
            pore_line(&mut s, "isolated (closed)", &p.isolated);
            let _ = writeln!(
                s,
                "\nlargest pore components {:>8} {:>12} {:>22} {:>22}  faces",
                "id", "voxels", "bbox min (z,y,x)", "bbox max (z,y,x)"
            );
            for c in &self.largest {
                let _ = writeln!(
                    s,
                    "  {:<22} {:>8} {:>12} {:>22} {:>22}  {}",
                    format!("{:?}", c.class).to_lowercase(),
                    c.id,
                    c.voxels,
                    format!("{:?}", c.bbox_min_zyx),
                    format!("{:?}", c.bbox_max_zyx),
                    c.faces
                );
            }
        }
        if let (Some(sol), Some(all), Some(touching)) = (&self.solid, &self.solid_all, &self.solid_touching) {
            header(&mut s, "solid phase");
            solid_line(&mut s, "all", all);
            solid_line(&mut s, "touching a face", touching);
            solid_line(&mut s, "floating grains", &sol.floating_grains);
        }
        s
    }
}

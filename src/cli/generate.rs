//! `poresph generate KIND ... -o OUT.raw`: synthetic binary samples (uint8, 1 = pore) with a
//! sidecar carrying the generator, its parameters and the analytic permeability.

use super::common::check_output_ending;
use super::progress::Spinner;
use super::Global;
use crate::generate::{blobs, ducts, lattices, measured, packs, Sample};
use crate::io::raw::write_raw_u8;
use crate::io::sidecar::write_sidecar;
use anyhow::Context;
use poresph_network::grid::Axis;
use std::path::PathBuf;

/// Arguments of `poresph generate`. All lengths are in voxels; `--voxel-size` turns voxel² into m².
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub kind: Kind,
    /// Output raw volume (uint8, 1 = pore, 0 = solid); the sidecar goes next to it as <stem>.json.
    #[arg(short, long, global = true, value_name = "OUT.raw")]
    pub output: Option<PathBuf>,
    /// Voxel edge length in metres, written to the sidecar.
    #[arg(allow_hyphen_values = true, long, global = true, default_value_t = 1e-6)]
    pub voxel_size: f64,
}

/// Box shape flag `--dims NZ,NY,NX` (voxels).
#[derive(clap::Args, Debug, Clone)]
pub struct BoxDims {
    /// Box shape NZ,NY,NX in voxels.
    #[arg(long, value_parser = parse_dims)]
    pub dims: [usize; 3],
}

impl BoxDims {
    fn zyx(&self) -> [usize; 3] {
        self.dims
    }
}

/// Parses `A,B` (two transverse offsets).
fn parse_offset(s: &str) -> Result<[f64; 2], String> {
    let v: Vec<f64> =
        s.split(',').map(|t| t.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|e| format!("'{s}': {e}"))?;
    <[f64; 2]>::try_from(v).map_err(|_| format!("'{s}': expected two offsets A,B"))
}

/// Parses `X,Y,Z` (a point).
fn parse_point(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> =
        s.split(',').map(|t| t.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|e| format!("'{s}': {e}"))?;
    <[f64; 3]>::try_from(v).map_err(|_| format!("'{s}': expected three coordinates X,Y,Z"))
}

/// Parses `NZ,NY,NX`.
fn parse_dims(s: &str) -> Result<[usize; 3], String> {
    let v: Vec<usize> =
        s.split(',').map(|t| t.trim().parse::<usize>()).collect::<Result<_, _>>().map_err(|e| format!("'{s}': {e}"))?;
    <[usize; 3]>::try_from(v).map_err(|_| format!("'{s}': expected three extents NZ,NY,NX"))
}

/// Sample kinds.
#[derive(clap::Subcommand, Debug)]
pub enum Kind {
    /// Circular tube through a solid box; analytic k = πR⁴/(8 A_box) (Hagen–Poiseuille).
    Tube {
        #[command(flatten)]
        dims: BoxDims,
        /// Tube radius R, voxels.
        #[arg(allow_hyphen_values = true, long)]
        radius: f64,
        /// Tube axis: x, y or z.
        #[arg(long, default_value = "z")]
        axis: Axis,
        /// Centre offset from the box centre along the two transverse axes (z,y,x order), voxels.
        #[arg(long, value_parser = parse_offset, default_value = "0,0", allow_hyphen_values = true)]
        offset: [f64; 2],
    },
    /// Square duct of side s, centred; analytic k = 0.0351442537 s⁴/A_box.
    Duct {
        #[command(flatten)]
        dims: BoxDims,
        /// Duct side s, voxels.
        #[arg(long)]
        side: usize,
        /// Duct axis: x, y or z.
        #[arg(long, default_value = "z")]
        axis: Axis,
    },
    /// Periodic parallel plates; analytic k = H³/(12 P) along the plates, 0 across.
    Plates {
        #[command(flatten)]
        dims: BoxDims,
        /// Pore gap H, voxels.
        #[arg(long)]
        gap: usize,
        /// Period P (gap + solid layer), voxels; the extent along the normal must be a multiple.
        #[arg(long)]
        period: usize,
        /// Axis normal to the plates: x, y or z.
        #[arg(long, default_value = "z")]
        normal: Axis,
    },
    /// Spheres on a cubic lattice; analytic k for SC (Zick & Homsy / Sangani & Acrivos).
    Spheres {
        /// Lattice: sc, bcc or fcc.
        #[arg(long, value_enum, default_value = "sc")]
        lattice: lattices::SphereLattice,
        /// Solid volume fraction c of the spheres (≤ touching: SC 0.5236, BCC 0.6802, FCC 0.7405).
        #[arg(allow_hyphen_values = true, long)]
        solid_fraction: f64,
        /// Cells per box side.
        #[arg(long, default_value_t = 2)]
        cells: usize,
        /// Cell side L, voxels.
        #[arg(long, default_value_t = 32)]
        cell_voxels: usize,
    },
    /// Parallel cylinders on a square or hexagonal lattice; analytic k for square arrays.
    Cylinders {
        /// Lattice: square or hexagonal.
        #[arg(long, value_enum, default_value = "square")]
        lattice: lattices::CylinderLattice,
        /// Solid area fraction c of the cylinders in the cross-section.
        #[arg(allow_hyphen_values = true, long)]
        solid_fraction: f64,
        /// Cylinder axis: x, y or z.
        #[arg(long, default_value = "z")]
        axis: Axis,
        /// Cells along each transverse axis.
        #[arg(long, default_value_t = 2)]
        cells: usize,
        /// Cell side L along the first transverse axis, voxels.
        #[arg(long, default_value_t = 32)]
        cell_voxels: usize,
        /// Box length along the cylinder axis, voxels.
        #[arg(long, default_value_t = 16)]
        length: usize,
    },
    /// Random pack of equal spheres in a periodic box (overlapping or not), seeded.
    Pack {
        #[command(flatten)]
        dims: BoxDims,
        /// Sphere radius, voxels.
        #[arg(allow_hyphen_values = true, long)]
        radius: f64,
        /// Target porosity (fraction of the box volume).
        #[arg(allow_hyphen_values = true, long)]
        porosity: f64,
        /// Let spheres overlap (Boolean model) instead of random sequential addition.
        #[arg(long)]
        overlapping: bool,
        /// RNG seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// A measured sphere packing (centres from a CSV with columns X, Y, Z, e.g. Finney's)
    /// voxelised in a box: solid where a voxel centre is within the radius of a centre.
    Centres {
        /// CSV of sphere centres (header naming X, Y, Z; other columns ignored).
        #[arg(long, value_name = "FILE.csv")]
        csv: PathBuf,
        /// Sphere radius, in the CSV's unit.
        #[arg(allow_hyphen_values = true, long)]
        radius: f64,
        /// Voxel edge, in the CSV's unit.
        #[arg(allow_hyphen_values = true, long)]
        voxel: f64,
        /// The box's low corner X,Y,Z, in the CSV's unit.
        #[arg(allow_hyphen_values = true, long, value_parser = parse_point)]
        origin: [f64; 3],
        #[command(flatten)]
        dims: BoxDims,
    },
    /// Gaussian-filtered noise thresholded at the target porosity (porespy blobs), seeded.
    Blobs {
        #[command(flatten)]
        dims: BoxDims,
        /// Target porosity (fraction of the box volume).
        #[arg(allow_hyphen_values = true, long)]
        porosity: f64,
        /// Blob size control: σ = mean(dims)/(40·blobiness) voxels.
        #[arg(allow_hyphen_values = true, long, default_value_t = 1.0)]
        blobiness: f64,
        /// RNG seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

/// Runs `poresph generate`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    let out = args.output.as_deref().context("give the output file with -o OUT.raw")?;
    check_output_ending(out, &[".raw", ".raw.gz"], "a raw volume with a JSON sidecar")?;
    super::common::check_voxel_size_flag(args.voxel_size)?;
    let spinner = Spinner::start(global, "generating");
    let sample: Sample = match args.kind {
        Kind::Tube { dims, radius, axis, offset } => {
            ducts::tube(&ducts::Tube { dims: dims.zyx(), radius, axis, offset })
        }
        Kind::Duct { dims, side, axis } => ducts::square_duct(&ducts::SquareDuct { dims: dims.zyx(), side, axis }),
        Kind::Plates { dims, gap, period, normal } => {
            ducts::plates(&ducts::Plates { dims: dims.zyx(), gap, period, normal })
        }
        Kind::Spheres { lattice, solid_fraction, cells, cell_voxels } => {
            lattices::sphere_array(&lattices::SphereArray { lattice, solid_fraction, cells, cell_voxels })
        }
        Kind::Cylinders { lattice, solid_fraction, axis, cells, cell_voxels, length } => {
            lattices::cylinder_array(&lattices::CylinderArray {
                lattice,
                solid_fraction,
                axis,
                cells,
                cell_voxels,
                length,
            })
        }
        Kind::Pack { dims, radius, porosity, overlapping, seed } => {
            packs::random_pack(&packs::RandomPack { dims: dims.zyx(), radius, porosity, overlapping, seed })
                .map(|p| p.sample)
        }
        Kind::Centres { csv, radius, voxel, origin, dims } => {
            let centres = crate::io::centres::read_centres(&csv).map_err(anyhow::Error::msg)?;
            let source = csv.file_name().map_or_else(|| csv.display().to_string(), |f| f.to_string_lossy().into());
            measured::measured_pack(&measured::MeasuredPack {
                centres,
                source,
                radius,
                voxel,
                origin,
                dims: dims.zyx(),
            })
        }
        Kind::Blobs { dims, porosity, blobiness, seed } => {
            blobs::blobs(&blobs::Blobs { dims: dims.zyx(), porosity, blobiness, seed })
        }
    }
    .with_context(|| format!("{}: cannot generate the sample", out.display()))?;
    spinner.stage(format!("writing {}", out.display()));
    write_raw_u8(out, &sample.to_u8())?;
    write_sidecar(out, &sample.sidecar(args.voxel_size))?;
    drop(spinner);
    let dims = sample.pore.dims();
    let mut text = format!("{}: {} {dims}, porosity {:.6}\n", out.display(), sample.kind, sample.pore.fraction_true());
    if let Some(a) = &sample.analytic {
        let h2 = args.voxel_size * args.voxel_size;
        let md = poresph_network::permeability::millidarcy(a.permeability_voxel2 * h2);
        text += &format!(
            "  analytic k along {} = {:.6e} voxel² = {:.6e} m² = {md:.4e} mD ({})\n",
            a.axis,
            a.permeability_voxel2,
            a.permeability_voxel2 * h2,
            a.formula
        );
    } else {
        text += "  no analytic permeability for this geometry\n";
    }
    global.print(&text);
    Ok(())
}

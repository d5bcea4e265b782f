//! Every conduit of the default network of a binary image, one CSV row each: what the
//! conduit is (section, lengths, its pores' mean sections and inscribed radii, open or
//! narrowing, layer floor and neck penalty) and its hydraulic conductance under the default
//! model, the uncapped series model and the floor model, and its electrical conductance.
//! `bench/conduit_diagnosis.py` joins it with `poresph compare --models network,lbm --csv`'s
//! per-conduit direct conductances at several lattice levels.
//!
//!     cargo run --release -p poresph-network --example conduit_table -- IMAGE.raw NZ,NY,NX OUT.csv
//!
//! IMAGE.raw: uint8, x fastest, non-zero = pore. Units: voxels (areas voxel², the Stokes
//! integral voxel⁴, hydraulic conductances voxel³ for μ = 1, electrical voxel, the floor
//! voxel⁻³). Face contacts have `kind` = face, `id` = the face (x-, x+, …) and one pore.
//! bench/archive/2026-12-24-network-conduit-diagnosis.md has the tables this makes.

use poresph_network::conductance::{contact_conductance, throat_conductances, ConductanceModel, Transport};
use poresph_network::grid::{Dims, Grid};
use poresph_network::pipeline::{extract_network, LayerResistances};
use poresph_network::watershed::WatershedParams;
use std::io::Write;

fn refuse(msg: &str) -> ! {
    eprintln!("conduit_table: {msg}\nusage: conduit_table IMAGE.raw NZ,NY,NX OUT.csv (uint8, non-zero = pore)");
    std::process::exit(2)
}

const HEADER: &str =
    "kind,id,p1,p2,axis,area,perim,stokes,r_t,open,l1,lt,l2,ap1,ap2,rp1,rp2,penalty,floor,g,g_series,g_floor,g_el";

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [image, dims, out] = args.as_slice() else { refuse("expected 3 arguments") };
    let n: Vec<usize> =
        dims.split(',').map(|s| s.parse().unwrap_or_else(|_| refuse("NZ,NY,NX must be whole numbers"))).collect();
    let [nz, ny, nx] = n.as_slice() else { refuse("NZ,NY,NX must be three numbers") };
    let d = Dims::new(*nz, *ny, *nx).unwrap_or_else(|| refuse("the dimensions must be positive"));
    let data = std::fs::read(image).unwrap_or_else(|e| refuse(&format!("{image}: {e}")));
    let mask = Grid::from_vec(d, data.iter().map(|&v| v != 0).collect())
        .unwrap_or_else(|| refuse(&format!("{image}: {} bytes, not {nz}×{ny}×{nx}", data.len())));
    let ex = extract_network(&mask, &WatershedParams::default(), LayerResistances::Add)
        .unwrap_or_else(|e| refuse(&format!("{image}: {e}")));
    let net = &ex.network;
    let models = [ConductanceModel::default(), ConductanceModel::VoxelStokes, ConductanceModel::VoxelStokesFloor];
    let hydraulic = models.each_ref().map(|m| throat_conductances(net, m, Transport::Hydraulic));
    let electrical = throat_conductances(net, &ConductanceModel::default(), Transport::Electrical);
    let mut f = std::io::BufWriter::new(std::fs::File::create(out).unwrap_or_else(|e| refuse(&format!("{out}: {e}"))));
    let mut lines = vec![HEADER.to_string()];
    let (t, p) = (&net.throats, &net.pores);
    for i in 0..t.len() {
        let [p1, p2] = t.conns[i].map(|q| q as usize);
        let ax = t.axis[i];
        let [l1, lt, l2] = t.conduit_lengths[i];
        lines.push(format!(
            "throat,{i},{p1},{p2},{ax},{},{},{:e},{},{},{l1},{lt},{l2},{},{},{},{},{},{:e},{:e},{:e},{:e},{:e}",
            t.area[i],
            t.perimeter[i],
            t.stokes[i],
            t.inscribed_radius[i],
            (t.open_lubrication[i] > 0.0) as u8,
            p.mean_section(p1, ax),
            p.mean_section(p2, ax),
            p.inscribed_radius[p1],
            p.inscribed_radius[p2],
            t.neck_penalty[i],
            t.layer_resistance[i],
            hydraulic[0][i],
            hydraulic[1][i],
            hydraulic[2][i],
            electrical[i],
        ));
    }
    for c in &net.contacts {
        let (q, ax) = (c.pore as usize, c.face.axis);
        let [g, g_series, g_floor] = models.each_ref().map(|m| contact_conductance(net, c, m, Transport::Hydraulic));
        lines.push(format!(
            "face,{},{q},,{ax},{},{},{:e},0,{},{},0.5,0,{},0,{},0,{},{:e},{:e},{:e},{:e},{:e}",
            c.face.name(),
            c.area,
            c.perimeter,
            c.stokes,
            (c.open_lubrication > 0.0 || c.wall_free) as u8,
            c.length,
            p.mean_section(q, ax),
            p.inscribed_radius[q],
            c.neck_penalty,
            c.layer_resistance,
            g,
            g_series,
            g_floor,
            contact_conductance(net, c, &ConductanceModel::default(), Transport::Electrical),
        ));
    }
    for line in lines {
        writeln!(f, "{line}").unwrap_or_else(|e| refuse(&format!("{out}: {e}")));
    }
}

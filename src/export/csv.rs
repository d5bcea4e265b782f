//! Pore and throat tables as CSV (SI units, one header line naming each column's unit).

use poresph_network::direct_check::{Conduit, ConduitCheck};
use poresph_network::extract::Network;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Writes `<prefix>_pores.csv` and `<prefix>_throats.csv`; returns the paths.
pub fn write_tables(prefix: &Path, net: &Network, h: f64) -> io::Result<[PathBuf; 2]> {
    let pp = with_suffix(prefix, "_pores.csv");
    let tp = with_suffix(prefix, "_throats.csv");
    let mut w = io::BufWriter::new(std::fs::File::create(&pp)?);
    writeln!(w, "pore,x_m,y_m,z_m,volume_m3,inscribed_radius_m,equivalent_radius_m,surface_area_m2,faces")?;
    let p = &net.pores;
    for i in 0..p.len() {
        let c = p.centroid[i];
        let faces: Vec<String> = poresph_network::grid::Axis::ALL
            .iter()
            .flat_map(|&axis| [false, true].map(|high| poresph_network::extract::Face { axis, high }))
            .filter(|f| p.faces[i] & f.bit() != 0)
            .map(|f| f.name())
            .collect();
        writeln!(
            w,
            "{i},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{}",
            c[0] * h,
            c[1] * h,
            c[2] * h,
            p.volume[i] * h * h * h,
            p.inscribed_radius[i] * h,
            p.equivalent_radius[i] * h,
            p.surface_area[i] * h * h,
            faces.join(" ")
        )?;
    }
    w.flush()?;
    let mut w = io::BufWriter::new(std::fs::File::create(&tp)?);
    writeln!(w, "throat,pore1,pore2,inscribed_radius_m,area_m2,perimeter_m,shape_factor,axis,direct_length_m,pore1_length_m,throat_length_m,pore2_length_m,total_length_m,stokes_m4,shape_xi")?;
    let t = &net.throats;
    for i in 0..t.len() {
        let [l1, lt, l2] = t.conduit_lengths[i];
        writeln!(
            w,
            "{i},{},{},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e},{:e},{:e},{}",
            t.conns[i][0],
            t.conns[i][1],
            t.inscribed_radius[i] * h,
            t.area[i] * h * h,
            t.perimeter[i] * h,
            t.shape_factor[i],
            t.axis[i],
            t.direct_length[i] * h,
            l1 * h,
            lt * h,
            l2 * h,
            t.total_length(i) * h,
            t.stokes[i] * h.powi(4),
            t.xi[i]
        )?;
    }
    w.flush()?;
    Ok([pp, tp])
}

/// `prefix` with `suffix` appended to its file name.
pub fn with_suffix(prefix: &Path, suffix: &str) -> PathBuf {
    let mut s = prefix.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
}

/// Writes the electrical conduit check `rows` (voxel units, unit fluid conductivity) as CSV:
/// conductances in m (× the voxel edge `h`), potential differences for the unit drop, and each
/// conduit's current as a fraction of the total through the image, the network's
/// `totals[0]` and the direct solve's `totals[1]` (voxel units).
pub fn write_electrical_check(path: &Path, rows: &[ConduitCheck], h: f64, totals: [f64; 2]) -> io::Result<()> {
    let mut w = io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "conduit,throat,pore1,pore2,size_ratio,network_g_m,direct_g_m,network_dphi,direct_dphi,network_current_fraction,direct_current_fraction")?;
    for c in rows {
        let (kind, throat, p1, p2) = match c.conduit {
            Conduit::Throat { throat, pores } => {
                ("throat", throat.to_string(), pores[0].to_string(), pores[1].to_string())
            }
            Conduit::Face { pore, outlet: false } => ("inlet", String::new(), String::new(), pore.to_string()),
            Conduit::Face { pore, outlet: true } => ("outlet", String::new(), pore.to_string(), String::new()),
        };
        let direct = c.direct_g.map(|g| format!("{:.6e}", g * h)).unwrap_or_default();
        writeln!(
            w,
            "{kind},{throat},{p1},{p2},{:.6},{:.6e},{direct},{:.6e},{:.6e},{:.6e},{:.6e}",
            c.size_ratio,
            c.network_g * h,
            c.network_dp,
            c.direct_dp,
            c.network_q / totals[0],
            c.direct_q / totals[1]
        )?;
    }
    w.flush()
}

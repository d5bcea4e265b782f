//! The access loss of a contraction: a plate one voxel thick with a round hole of radius `r`
//! across a square duct of side `n`, repeated every `period` voxels along x (the image is one
//! period). Prints the lattice Boltzmann resistance per period, the lubrication sum of the same
//! geometry (the duct's exact conductance over `period − 1` voxels plus one voxel of the hole's
//! exact voxel section) and their difference in units of Sampson's 3μ/r³, the loss of a hole
//! in an infinite thin plate, with ρ = √(A_hole / A_duct).
//!
//! `lateral` is `wall` (a no-slip square duct, side walls half a voxel outside the image) or
//! `mirror` (free-slip: a periodic array of holes in a plate).
//!
//!     cargo run --release -p poresph-lbm --example orifice_access -- N R PERIOD wall|mirror
//!
//! bench/archive/2026-12-15-quiet-sitting-reservoirs.md ("The access loss, measured once more")
//! has the table this makes.

use poresph_lbm::{permeability, Lateral, LbmParams};
use poresph_network::extract::section::Section;
use poresph_network::grid::{Axis, Dims, Grid};

/// The voxels of an `n` × `n` square whose centres lie within `r` of its centre.
fn in_hole(n: usize, r: f64, u: i64, v: i64) -> bool {
    let c = n as f64 / 2.0;
    let (du, dv) = (u as f64 + 0.5 - c, v as f64 + 0.5 - c);
    (0..n as i64).contains(&u) && (0..n as i64).contains(&v) && du * du + dv * dv < r * r
}

/// The hole as a walled voxel section, for its exact Stokes conductance per unit length.
fn hole_section(n: usize, r: f64) -> Section {
    let mut s = Section::default();
    for u in 0..n as i64 {
        for v in 0..n as i64 {
            if in_hole(n, r, u, v) {
                s.cells.push((u as i32, v as i32));
                s.walls.push([
                    !in_hole(n, r, u - 1, v),
                    !in_hole(n, r, u + 1, v),
                    !in_hole(n, r, u, v - 1),
                    !in_hole(n, r, u, v + 1),
                ]);
            }
        }
    }
    s
}

/// Prints `msg` and the usage line, and exits with status 2.
fn refuse(msg: &str) -> ! {
    eprintln!("orifice_access: {msg}\nusage: orifice_access N R PERIOD wall|mirror (duct side and period in voxels, hole radius in voxels)");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [n, r, period, lateral] = args.as_slice() else { refuse("expected 4 arguments") };
    let n: usize = n.parse().unwrap_or_else(|_| refuse("N must be a whole number"));
    let r: f64 = r
        .parse()
        .ok()
        .filter(|r: &f64| *r > 0.0 && *r < n as f64 / 2.0)
        .unwrap_or_else(|| refuse("R must lie in (0, N/2)"));
    let period: usize =
        period.parse().ok().filter(|&p| p >= 2).unwrap_or_else(|| refuse("PERIOD must be a whole number ≥ 2"));
    let lateral: Lateral = lateral.parse().unwrap_or_else(|e: String| refuse(&e));
    let dims =
        Dims::new(n, n, period).unwrap_or_else(|| refuse("N and PERIOD must be positive and their box addressable"));
    let mask = Grid::from_fn(dims, |z, y, x| x > 0 || in_hole(n, r, z as i64, y as i64));
    let params = LbmParams { buffer: 0, tolerance: 1e-7, lateral, ..LbmParams::default() };
    let run = permeability(&mask, Axis::X, &params, &mut |_| {}).unwrap_or_else(|e| refuse(&e.to_string()));
    let area = (n * n) as f64;
    // Resistance per period for unit viscosity: L / (k A).
    let total = period as f64 / (run.k_voxel2 * area);
    let hole = hole_section(n, r);
    // Square duct: ∫w dA = k A_box (series solution); between mirrors the open duct has none.
    let duct = if lateral == Lateral::Wall {
        (period - 1) as f64 / (poresph_analytic::square_duct(n as f64, area) * area)
    } else {
        0.0
    };
    let lubrication = duct + 1.0 / hole.stokes_conductance();
    let sampson = 3.0 / r.powi(3);
    println!(
        "{lateral:?} duct {n}, hole r = {r} (ρ = {:.3}), period {period}: resistance {total:.4e}, lubrication sum {lubrication:.4e}, access loss {:.3} × 3μ/r³ ({} steps)",
        (hole.area() / area).sqrt(),
        (total - lubrication) / sampson,
        run.steps
    );
}

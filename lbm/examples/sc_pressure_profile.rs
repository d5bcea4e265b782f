//! Where the pressure falls in one periodic cell of a simple-cubic sphere array: the lattice
//! Boltzmann flow along x through an L³ cell (sphere of solid fraction `c` centred on the
//! cell's corners, so the windows between four spheres lie on the x faces and the pore body
//! in the middle), periodic along x with mirror lateral faces (the lattice's symmetry planes).
//!
//! For each slab between slices x and x + 1 it prints the slab's effective conductance per
//! unit length Q / Δp̄, with p̄ the slice's mean pressure (the pressure a pore network
//! assigns to a pore) and with the flux-weighted pressure (the one whose drop times Q is the
//! power spent in the slab), beside the exact parallel-flow conductance ∫w dA of the two
//! slices (free-slip open edges: the lattice's symmetry planes; ∞ where a slice meets no
//! sphere). Then the cell's resistance three ways: resolved, the lubrication sum of the exact
//! slices, and Sampson's thin-plate aperture resistance of the window, 3μ/r³ for a round hole,
//! here written as an equivalent length 3πr/8 of the window's own section (r = √(A/π)).
//!
//!     cargo run --release -p poresph-lbm --example sc_pressure_profile -- C L
//!
//! bench/archive/2026-12-17-sc-cell-pressure.md has the tables this makes.

use poresph_lbm::{permeability, Lateral, LbmParams};
use poresph_network::extract::section::Section;
use poresph_network::grid::{Axis, Dims, Grid};

/// Prints `msg` and the usage line, and exits with status 2.
fn refuse(msg: &str) -> ! {
    eprintln!("sc_pressure_profile: {msg}\nusage: sc_pressure_profile C L (solid fraction in (0, π/6), cell side in voxels ≥ 4)");
    std::process::exit(2)
}

/// The slice x of the cell as a voxel section: walls where the voxel across is solid, open
/// (free-slip) on the cell's edges. `None` if the slice meets no solid (no finite ∫w dA).
fn slice(l: usize, x: i64, solid: &dyn Fn(i64, i64, i64) -> bool) -> Option<Section> {
    // Spanning the cell between opposite faces: no open-edge bound (the faces are mirrors).
    let mut sec = Section { image_sides: 1 | 2 | 4 | 8, ..Section::default() };
    let inside = |i: i64| (0..l as i64).contains(&i);
    let wall = |u: i64, v: i64| inside(u) && inside(v) && solid(u, v, x);
    for u in 0..l as i64 {
        for v in 0..l as i64 {
            if !solid(u, v, x) {
                sec.cells.push((u as i32, v as i32));
                sec.walls.push([wall(u - 1, v), wall(u + 1, v), wall(u, v - 1), wall(u, v + 1)]);
            }
        }
    }
    sec.walls.iter().any(|w| w.contains(&true)).then_some(sec)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [c, l] = args.as_slice() else { refuse("expected 2 arguments") };
    let c: f64 = c
        .parse()
        .ok()
        .filter(|c: &f64| *c > 0.0 && *c < std::f64::consts::PI / 6.0)
        .unwrap_or_else(|| refuse("C must lie in (0, π/6)"));
    let l: usize = l.parse().ok().filter(|&l| l >= 4).unwrap_or_else(|| refuse("L must be a whole number ≥ 4"));
    let a = (3.0 * c / (4.0 * std::f64::consts::PI)).cbrt() * l as f64;
    // Distance of voxel centre i + ½ from the nearest cell corner plane.
    let corner = |i: i64| {
        let p = i as f64 + 0.5;
        p.min(l as f64 - p)
    };
    let solid = |z: i64, y: i64, x: i64| corner(z).powi(2) + corner(y).powi(2) + corner(x).powi(2) < a * a;
    let dims = Dims::new(l, l, l).unwrap_or_else(|| refuse("L too large"));
    let mask = Grid::from_fn(dims, |z, y, x| !solid(z as i64, y as i64, x as i64));
    let params =
        LbmParams { buffer: 0, tolerance: 1e-8, lateral: Lateral::Mirror, field: true, ..LbmParams::default() };
    let run = permeability(&mask, Axis::X, &params, &mut |_| {}).unwrap_or_else(|e| refuse(&e.to_string()));
    let (Some(u), Some(p)) = (run.field.as_ref(), run.pressure.as_ref()) else {
        refuse("the solver returned no field")
    };
    println!(
        "SC c = {c} (voxelised {:.4}), L = {l}, a = {a:.3}: k/L² = {:.5} ({} steps)",
        1.0 - mask.fraction_true(),
        run.k_voxel2 / (l * l) as f64,
        run.steps
    );

    // Per slice: flux Q, mean pressure, flux-weighted pressure.
    let per_slice: Vec<(f64, f64, f64)> = (0..l)
        .map(|x| {
            let (mut n, mut sp, mut su, mut sup) = (0.0, 0.0, 0.0, 0.0);
            for i in (x..dims.len()).step_by(l).filter(|&i| mask.as_slice()[i]) {
                let (ux, pi) = (u[i][0] as f64, p[i] as f64);
                (n, sp, su, sup) = (n + 1.0, sp + pi, su + ux, sup + ux * pi);
            }
            (su, sp / n, sup / su)
        })
        .collect();
    let exact: Vec<f64> =
        (0..l as i64).map(|x| slice(l, x, &solid).map_or(f64::INFINITY, |s| s.stokes_conductance())).collect();
    let (mut r_mean, mut r_flux, mut r_lub) = (0.0, 0.0, 0.0);
    println!("slab    Q/Δp̄(mean p)  Q/Δp̄(flux p)  ∫w dA of the two slices");
    for x in 0..l {
        // The field is the driving pressure, mean gradient 1: across the periodic seam it
        // drops by L.
        let (x1, seam) = if x + 1 < l { (x + 1, 0.0) } else { (0, l as f64) };
        let (q, pm, pf) = per_slice[x];
        let (dm, df) = (pm - (per_slice[x1].1 - seam), pf - (per_slice[x1].2 - seam));
        (r_mean, r_flux) = (r_mean + dm / q, r_flux + df / q);
        r_lub += 0.5 * (1.0 / exact[x] + 1.0 / exact[x1]);
        println!("{x:2}–{x1:2}  {:12.1}  {:12.1}  {:9.1} / {:9.1}", q / dm, q / df, exact[x], exact[x1]);
    }
    let window = slice(l, 0, &solid).unwrap_or_else(|| refuse("the window slice meets no sphere"));
    let aperture =
        3.0 * std::f64::consts::PI / 8.0 * (window.area() / std::f64::consts::PI).sqrt() / window.stokes_conductance();
    let resolved = 1.0 / (run.k_voxel2 * l as f64);
    println!("cell resistance (voxel⁻³, μ = 1): resolved {resolved:.4e} (mean p {r_mean:.4e}, flux p {r_flux:.4e}); lubrication of the exact slices {r_lub:.4e} ({:.3}×); window as a thin-plate aperture {aperture:.4e} ({:.3}×)", r_lub / resolved, aperture / resolved);
}

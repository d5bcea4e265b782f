//! Scratch (net27, not landed): the direct solve's driving pressure and velocity per image voxel
//! (isobaric faces by the mirror period, mirror lateral faces), as raw f32 files.
use poresph_lbm::{permeability, Inlet, Lateral, LbmParams, Stop};
use poresph_network::grid::{Axis, Dims, Grid};
use std::io::Write;
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let n: Vec<usize> = a[1].split(',').map(|s| s.parse().unwrap()).collect();
    let d = Dims::new(n[0], n[1], n[2]).unwrap();
    let data = std::fs::read(&a[0]).unwrap();
    let mask = Grid::from_vec(d, data.iter().map(|&v| v != 0).collect()).unwrap();
    let axis = match a[2].as_str() { "x" => Axis::X, "y" => Axis::Y, _ => Axis::Z };
    let params = LbmParams {
        inlet: Inlet::Mirror,
        lateral: Lateral::Mirror,
        stop: Stop::Aitken,
        tolerance: 1e-5,
        field: true,
        ..LbmParams::default()
    };
    let r = permeability(&mask, axis, &params, &mut |_| {}).unwrap();
    eprintln!("k = {} voxel², steps {}, converged {}", r.k_voxel2, r.steps, r.converged);
    let mut f = std::fs::File::create(format!("{}_p.f32", a[3])).unwrap();
    for v in r.pressure.as_ref().unwrap() {
        f.write_all(&v.to_le_bytes()).unwrap();
    }
    let mut f = std::fs::File::create(format!("{}_u.f32", a[3])).unwrap();
    for v in r.field.as_ref().unwrap() {
        for c in v {
            f.write_all(&c.to_le_bytes()).unwrap();
        }
    }
}

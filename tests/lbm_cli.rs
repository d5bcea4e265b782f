//! End-to-end `poresph lbm`: the documented JSON, k in SI against an exact duct, and the
//! bad-input messages.

mod common;

use assert_cmd::Command;
use common::write_sample;

/// Square duct of side 8 along x in a 10 × 10 box, one-voxel solid ring.
fn duct(z: usize, y: usize, _x: usize) -> bool {
    (1..9).contains(&z) && (1..9).contains(&y)
}

/// `poresph lbm ARGS`, not `--quiet`: the tests read its text summary, which `--quiet` silences.
fn lbm(args: &[&str]) -> std::process::Output {
    Command::cargo_bin("poresph").unwrap().arg("lbm").args(args).output().unwrap()
}

/// Periodic (`--buffer 0`) duct: k = 0.0351443 s⁴ h² / A_box. The lattice's second-order
/// error at s = 8 is about +1.4 % (crate test `square_duct_converges_to_the_series_solution`:
/// +2.41 % at s = 6, +0.65 % at s = 12), so 3 % checks the SI conversion and the periodic
/// set-up without re-testing the scheme.
#[test]
fn json_report_gives_the_duct_permeability_in_si() {
    let dir = tempfile::tempdir().unwrap();
    let h = 2e-6;
    let raw = write_sample(dir.path(), "duct", [10, 10, 6], Some(h), duct);
    let prefix = dir.path().join("flow");
    let out = lbm(&[
        raw.to_str().unwrap(),
        "--axis",
        "x,y",
        "--buffer",
        "0",
        "--json",
        "-",
        "--vtk",
        prefix.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["image"]["dims"], serde_json::json!([10, 10, 6]));
    assert_eq!(v["image"]["voxel_size_m"], h);
    assert_eq!(v["lattice"]["buffer"], 0);
    assert_eq!(v["lattice"]["lateral"], "mirror");
    let x = &v["permeability"]["x"];
    assert_eq!(x["run"]["percolating"], true);
    assert_eq!(x["run"]["converged"], true);
    let k = x["m2"].as_f64().unwrap();
    let exact = poresph_analytic::square_duct(8.0, 100.0) * h * h;
    assert!((k / exact - 1.0).abs() < 0.03, "k = {k:e} m², exact {exact:e}");
    assert!((x["mD"].as_f64().unwrap() / (k / 9.869233e-16) - 1.0).abs() < 1e-12);
    assert!((x["length_m"].as_f64().unwrap() - 6.0 * h).abs() < 1e-18);
    // Across the duct the ring seals both y faces.
    let y = &v["permeability"]["y"];
    assert_eq!(y["run"]["percolating"], false);
    assert_eq!(y["m2"], 0.0);
    // The flow field of the percolating axis, for ParaView; none for the sealed one.
    let vti = std::fs::read(dir.path().join("flow_x.vti")).unwrap();
    assert!(String::from_utf8_lossy(&vti[..400]).contains("WholeExtent=\"0 6 0 10 0 10\""));
    assert!(!dir.path().join("flow_y.vti").exists());
}

#[test]
fn text_summary_prints_units_and_the_sealed_axis() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [10, 10, 6], Some(1e-6), duct);
    let out = lbm(&[raw.to_str().unwrap(), "--axis", "y"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("voxel 1.0000e-6 m"), "{text}");
    assert!(text.contains("k_y = 0 m² (not percolating"), "{text}");
}

#[test]
fn bad_input_is_refused_with_the_file_and_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let novox = write_sample(dir.path(), "novox", [10, 10, 6], None, duct);
    let out = lbm(&[novox.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("novox.raw") && err.contains("voxel size"), "{err}");

    let solid = write_sample(dir.path(), "solid", [4, 4, 4], Some(1e-6), |_, _, _| false);
    let out = lbm(&[solid.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("solid.raw") && err.contains("all solid"), "{err}");

    let ok = write_sample(dir.path(), "ok", [10, 10, 6], Some(1e-6), duct);
    let out = lbm(&[ok.to_str().unwrap(), "--tau", "0.4"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("tau must be"));
    let out = lbm(&[ok.to_str().unwrap(), "--lateral", "slippery"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected mirror or wall"));
}

/// `--refine 1,2,3,4` solves a duct two voxels wide on 2, 4, 6 and 8 lattice nodes across,
/// a convergence study. The node average overestimates a channel N nodes wide by about 1/N²
/// per wall pair, so at two nodes the lattice is far above the exact 0.0351443 s⁴ h² / A_box,
/// and at six it must come within the 2.41 % the crate test
/// `square_duct_converges_to_the_series_solution` measures for s = 6 (3 % here), with the
/// error cut at least 3× (second order: 9×). The report keeps the image's dims and voxel size
/// and echoes the finest factor. The extrapolation from the three finest levels (4, 6, 8
/// nodes, in the asymptotic range of a second-order wall) must land within 1 % of the exact
/// value and closer to it than the finest solve (+1.4 %), and Roache's uncertainty band
/// around the finest k must contain the exact value: both fail if the observed order or the
/// limit is computed wrongly.
#[test]
fn refine_solves_the_same_voxels_on_finer_lattices_and_extrapolates() {
    let dir = tempfile::tempdir().unwrap();
    let h = 1e-6;
    let raw =
        write_sample(dir.path(), "thin", [4, 4, 4], Some(h), |z, y, _| (1..3).contains(&z) && (1..3).contains(&y));
    let exact = poresph_analytic::square_duct(2.0, 16.0) * h * h;
    let out = lbm(&[
        raw.to_str().unwrap(),
        "--axis",
        "x",
        "--buffer",
        "0",
        "--tolerance",
        "1e-9",
        "--refine",
        "1,2,3,4",
        "--json",
        "-",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["image"]["dims"], serde_json::json!([4, 4, 4]));
    assert_eq!(v["image"]["voxel_size_m"], h);
    assert_eq!(v["image"]["refine"], 4);
    assert!((v["permeability"]["x"]["length_m"].as_f64().unwrap() - 4.0 * h).abs() < 1e-18);
    let study = &v["convergence"]["x"];
    let levels = study["levels"].as_array().unwrap();
    assert_eq!(levels.iter().map(|l| l["refine"].as_u64().unwrap()).collect::<Vec<_>>(), [1, 2, 3, 4]);
    let k: Vec<f64> = levels.iter().map(|l| l["m2"].as_f64().unwrap()).collect();
    assert_eq!(k[3], v["permeability"]["x"]["m2"].as_f64().unwrap());
    let (e1, e3, e4) = (k[0] / exact - 1.0, k[2] / exact - 1.0, k[3] / exact - 1.0);
    let e = &study["extrapolated"];
    let (limit, gci) = (e["m2"].as_f64().unwrap() / exact - 1.0, e["gci"].as_f64().unwrap());
    eprintln!(
        "duct 2 voxels wide: error {:+.2} % on one node per voxel, {:+.2} % on three, {:+.2} % on four; extrapolated {:+.2} % (order {:.2}), GCI {:.1} %",
        100.0 * e1,
        100.0 * e3,
        100.0 * e4,
        100.0 * limit,
        e["order"].as_f64().unwrap(),
        100.0 * gci
    );
    assert!(e3.abs() < 0.03, "refined error {e3:e}");
    assert!(e3.abs() * 3.0 < e1.abs(), "no convergence: {e1:e} → {e3:e}");
    assert!(limit.abs() < 0.01 && limit.abs() < e4.abs(), "extrapolated {limit:e}, finest {e4:e}");
    assert!((k[3] - exact).abs() / k[3] < gci, "the uncertainty band {gci:e} misses the exact value ({e4:e})");
    // Two levels give both k and say why there is no extrapolation; the text says it too.
    let out = lbm(&[raw.to_str().unwrap(), "--axis", "x", "--buffer", "0", "--refine", "1,2"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("k_x: direct solve on 1 / 2 nodes per voxel edge")
            && text.contains("no extrapolation: a convergence study needs three"),
        "{text}"
    );
    let out = lbm(&[raw.to_str().unwrap(), "--refine", "2,1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("must increase strictly"));
    let out = lbm(&[raw.to_str().unwrap(), "--refine", "0"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--refine"));
}

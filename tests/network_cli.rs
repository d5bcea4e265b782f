//! End-to-end `poresph network`: JSON keys, exports, and the bad-input messages.

use assert_cmd::Command;
mod common;

use common::write_sample;
use std::path::Path;

fn duct(z: usize, y: usize, _x: usize) -> bool {
    (3..9).contains(&z) && (2..8).contains(&y)
}

#[test]
fn json_report_has_the_documented_keys_and_exports_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [12, 10, 16], Some(1e-6), duct);
    let prefix = dir.path().join("net");
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["network", raw.to_str().unwrap(), "--json", "-", "--quiet"])
        .arg("--vtk")
        .arg(dir.path().join("net.vtp"))
        .arg("--statoil")
        .arg(&prefix)
        .arg("--csv")
        .arg(&prefix)
        .arg("--report")
        .arg(dir.path().join("report.md"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["image"]["dims"], serde_json::json!([12, 10, 16]));
    assert_eq!(v["image"]["voxel_size_m"], 1e-6);
    assert!(v["image"]["porosity"].as_f64().unwrap() > 0.0);
    assert!(v["network"]["pores"].as_u64().unwrap() >= 1);
    for a in ["x", "y", "z"] {
        assert!(v["trimmed"][a].is_object());
        let k = &v["permeability"][a];
        assert!(
            k["m2"].is_number()
                && k["mD"].is_number()
                && k["percolating"].is_boolean()
                && k["flux_balance"].is_number()
        );
    }
    assert_eq!(v["permeability"]["x"]["percolating"], true);
    assert_eq!(v["permeability"]["y"]["percolating"], false);
    assert_eq!(v["permeability"]["y"]["m2"], 0.0);
    assert!(v["timing_s"]["watershed"].is_number());
    // Porosity 0.3, below the 0.75 above which the network warns that k is a lower bound.
    assert_eq!(v["caveats"], serde_json::json!([]));
    for f in [
        "net.vtp",
        "net_node1.dat",
        "net_node2.dat",
        "net_link1.dat",
        "net_link2.dat",
        "net_pores.csv",
        "net_throats.csv",
        "report.md",
        "report_pore_radius.png",
        "report_throat_radius.png",
    ] {
        assert!(dir.path().join(f).exists(), "{f} missing");
    }
}

#[test]
fn very_open_pore_space_carries_the_open_pore_space_caveat() {
    // A 12³ box of pore with a 4³ solid cube in the middle: porosity 1 − 64/1728 = 0.963,
    // above the 0.75 beyond which the network's conduits are short passages between wide pores.
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "open", [12, 12, 12], Some(1e-6), |z, y, x| {
        ![z, y, x].iter().all(|i| (4..8).contains(i))
    });
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["network", raw.to_str().unwrap(), "--axis", "x", "--json", "-", "-q"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let caveats = v["caveats"].as_array().expect("caveats is a list");
    assert_eq!(caveats.len(), 1, "{caveats:?}");
    let c = caveats[0].as_str().unwrap();
    assert!(c.contains("0.963") && c.contains("open geometries measured") && c.contains("poresph compare"), "{c}");
    let text = Command::cargo_bin("poresph")
        .unwrap()
        .args(["network", raw.to_str().unwrap(), "--axis", "x"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&text.stdout).contains("caveat: porosity 0.963"));
}

#[test]
fn missing_voxel_size_is_refused_with_the_file_name() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "novox", [6, 6, 8], None, duct);
    let out = Command::cargo_bin("poresph").unwrap().args(["network", raw.to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("novox.raw") && err.contains("--voxel-size") && err.contains("does not assume 1 m"), "{err}");
}

#[test]
fn all_solid_image_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "solid", [5, 5, 5], Some(1e-6), |_, _, _| false);
    let out = Command::cargo_bin("poresph").unwrap().args(["network", raw.to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("solid.raw") && err.contains("no pore voxels"), "{err}");
}

#[test]
fn non_percolating_axis_reports_why() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [12, 10, 16], Some(1e-6), duct);
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["network", raw.to_str().unwrap(), "--axis", "z"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("k_z = 0 m² (not percolating: no cluster of pores connects the z- face to the z+ face"),
        "{text}"
    );
}

/// k_x (m²) of `raw` with `--conductance model`.
fn k_x(raw: &Path, model: &str) -> f64 {
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["network", raw.to_str().unwrap(), "--axis", "x", "--json", "-", "-q", "--conductance", model])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["permeability"]["x"]["m2"].as_f64().unwrap()
}

#[test]
fn seed_alpha_table_on_a_square_duct_gives_the_exact_square_constant() {
    // Every section of the 6 × 6 duct is a square (θ = 1, γ = 1, ξ = 1). The seed form
    // Γ = 4απ r_eff² r_h² is s⁴α/4 for a square, so α(1) = 4 · 0.0351443 (the exact
    // square-duct Stokes constant) must reproduce the voxel-stokes k, which is that constant
    // up to the section solver's error (0.003 % on this duct, straight_channels test): 0.1 %.
    // The table's other point (ξ = 0.2) must not matter.
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [12, 10, 16], Some(1e-6), duct);
    let table = dir.path().join("alpha.csv");
    std::fs::write(&table, "xi,alpha\n0.2,0.05\n1.0,0.1405772\n").unwrap();
    let k_table = k_x(&raw, &format!("seed-table:{}", table.display()));
    let k_stokes = k_x(&raw, "voxel-stokes");
    assert!((k_table / k_stokes - 1.0).abs() < 1e-3, "{k_table} vs {k_stokes}");
}

#[test]
fn bad_alpha_table_is_refused_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [12, 10, 16], Some(1e-6), duct);
    let table = dir.path().join("alpha.csv");
    std::fs::write(&table, "xi,alpha\n0.2,0.05\n0.1,0.1\n").unwrap();
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["network", raw.to_str().unwrap(), "--conductance", &format!("seed-table:{}", table.display())])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("alpha.csv") && err.contains("point 2") && err.contains("does not increase"), "{err}");
}

#[test]
fn default_model_caps_the_gaps_between_dense_cylinders() {
    // Flow across a square array of cylinders at c = 0.6 (L = 32, 16 deep; the geometry of
    // network/tests/cylinder_arrays.rs): without the layer floor (`voxel-stokes`, whose
    // approach cuts already charge part of each gap's opening) the network is +26 % above the
    // direct solve, with it (the default) +2.5 %: k −19 %, measured. The default must report
    // itself, time its stage, and come out at least 10 % below `voxel-stokes`: less would
    // mean the 4-voxel gaps were not capped.
    let dir = tempfile::tempdir().unwrap();
    let a = 32.0 * (0.6f64 / std::f64::consts::PI).sqrt();
    let from_axis = |i: usize| (i % 32) as f64 + 0.5 - 16.0;
    let raw = write_sample(dir.path(), "cylinders", [16, 64, 64], Some(1e-6), |_, y, x| {
        from_axis(y).powi(2) + from_axis(x).powi(2) >= a * a
    });
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["network", raw.to_str().unwrap(), "--axis", "x", "--json", "-", "-q"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["network"]["conductance"], "voxel-stokes-layers");
    assert!(v["timing_s"]["layer_resistances"].is_number());
    // The gap conduits are the ones capped, and the report says how many.
    assert!(v["network"]["floor_capped"][0].as_u64().unwrap() > 0, "{}", v["network"]);
    let floored = v["permeability"]["x"]["m2"].as_f64().unwrap();
    let uncapped = k_x(&raw, "voxel-stokes");
    assert!(floored < 0.9 * uncapped, "{floored} vs {uncapped}");
}

#[test]
fn electrical_check_on_a_duct_agrees_with_the_direct_voxel_solve() {
    // A straight duct: the network's formation factor and every conduit's electrical
    // conductance are exact, so the check against the direct voxel solve gives 1 throughout.
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [12, 10, 16], Some(1e-6), duct);
    let prefix = dir.path().join("ec");
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["network", raw.to_str().unwrap(), "--axis", "x", "--json", "-", "--quiet", "--electrical-check"])
        .arg(&prefix)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let e = &v["electrical_check"]["x"];
    // Section 120 voxels, duct 36: F = 120 / 36.
    let f = e["direct_formation_factor"].as_f64().unwrap();
    assert!((f / (120.0 / 36.0) - 1.0).abs() < 1e-9, "{e}");
    assert!((e["network_formation_factor"].as_f64().unwrap() / f - 1.0).abs() < 1e-9, "{e}");
    let all = e["classes"].as_array().unwrap().last().unwrap();
    assert!((all["conductance_ratio"].as_f64().unwrap() - 1.0).abs() < 1e-9, "{e}");
    let csv = std::fs::read_to_string(dir.path().join("ec_x_electrical.csv")).unwrap();
    assert!(csv.starts_with("conduit,throat,pore1,pore2,size_ratio,network_g_m,direct_g_m"), "{csv}");
    assert!(csv.lines().count() >= 3, "{csv}");
}

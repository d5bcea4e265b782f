//! End-to-end `poresph transport`: the JSON keys, the output files, `--quiet`, a dead-end
//! comb, and the bad-input messages (one line, exit 2).

use assert_cmd::Command;
mod common;

use common::{fails, write_sample};

/// A 6 × 6 duct along x through a 12 × 10 × 24 box (solid elsewhere): percolates along x
/// only.
fn duct(z: usize, y: usize, _x: usize) -> bool {
    (3..9).contains(&z) && (2..8).contains(&y)
}

/// A comb: a 4 × 4 channel along x with, every 10 voxels, a 2 × 2 neck going up in z to a
/// 6 × 6 × 6 dead-end chamber (the chambers hold most of the pore volume, off the flow path).
fn comb(z: usize, y: usize, x: usize) -> bool {
    let channel = (2..6).contains(&z) && (2..6).contains(&y);
    let neck = (6..9).contains(&z) && (3..5).contains(&y) && (4..6).contains(&(x % 10));
    let chamber = (9..15).contains(&z) && (1..7).contains(&y) && (2..8).contains(&(x % 10));
    channel || neck || chamber
}

fn run(args: &[&str]) -> std::process::Output {
    Command::cargo_bin("poresph").unwrap().args(args).output().unwrap()
}

#[test]
fn json_has_the_issue_keys_and_files_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [12, 10, 24], Some(2e-6), duct);
    let prefix = dir.path().join("bt");
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["transport", raw.to_str().unwrap(), "--diffusivity", "1e-9", "--peclet", "5", "--method", "both"])
        .args(["--particles", "20000", "--json", "-", "--quiet", "--csv"])
        .arg(&prefix)
        .arg("--png")
        .arg(dir.path().join("bt.png"))
        .arg("--report")
        .arg(dir.path().join("bt.md"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "--quiet: {}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in ["peclet", "mean_arrival_s", "pore_volume_m3", "flow_rate_m3_s", "dispersion_m2_s", "variance_s2"] {
        assert!(v[k].is_number(), "{k}: {}", v[k]);
    }
    // The drive reaches the Péclet number asked for (Q is linear in the drop).
    assert!((v["peclet"].as_f64().unwrap() / 5.0 - 1.0).abs() < 1e-9);
    let bt = v["breakthrough"].as_array().unwrap();
    assert_eq!(bt[0], serde_json::json!([0.0, 0.0]));
    assert!(bt.len() > 100 && bt.iter().all(|p| p.as_array().unwrap().len() == 2));
    assert_eq!(v["method"], "ade");
    assert!(v["walk"]["analysis"]["mean_arrival_s"].is_number());
    assert!(v["agreement"]["mean_arrival"].as_f64().unwrap().abs() < 0.03);
    for f in ["bt_ade.csv", "bt_walk.csv", "bt.png", "bt.md", "bt_breakthrough.png"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.path().join("bt_ade.csv")).unwrap();
    assert!(csv.starts_with("t_s,c_over_c0\n0,0\n"));
    let md = std::fs::read_to_string(dir.path().join("bt.md")).unwrap();
    assert!(md.contains("mean arrival") && md.contains("bt_breakthrough.png"));
}

#[test]
fn quiet_prints_nothing_and_the_summary_has_units() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [12, 10, 24], Some(2e-6), duct);
    let out = run(&["transport", raw.to_str().unwrap(), "--diffusivity", "1e-9", "--pressure-drop", "1", "-q"]);
    assert!(out.status.success() && out.stdout.is_empty() && out.stderr.is_empty());
    let out = run(&["transport", raw.to_str().unwrap(), "--diffusivity", "1e-9", "--pressure-drop", "1"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for unit in ["m³/s", "Pa", "m²/s", " s ("] {
        assert!(text.contains(unit), "'{unit}' missing from:\n{text}");
    }
}

/// Dead ends: with diffusion they fill slowly and the run still completes; without, they are
/// never reached and are left out of V. Either way the pore C/C₀ stays in [0, 1] and the
/// mean arrival time is V/Q within the issue's 3 %.
#[test]
fn a_comb_of_dead_ends_is_stable_with_and_without_diffusion() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "comb", [16, 8, 40], Some(2e-6), comb);
    for args in [["--diffusivity", "1e-9", "--peclet", "50"], ["--diffusivity", "0", "--pressure-drop", "1"]] {
        let out = run(&[&["transport", raw.to_str().unwrap(), "--json", "-"][..], &args[..]].concat());
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let range = &v["ade"]["c_range"];
        assert!(range[0].as_f64().unwrap() >= -1e-12 && range[1].as_f64().unwrap() <= 1.0 + 1e-12, "{range}");
        assert!(v["arrival_balance"].as_f64().unwrap().abs() < 0.03, "{args:?}: {}", v["arrival_balance"]);
        let (kept, reached) =
            (v["network"]["kept_pores"].as_u64().unwrap(), v["network"]["reached_pores"].as_u64().unwrap());
        if args[1] == "0" {
            assert!(reached < kept, "D_m = 0 reaches {reached} of {kept}");
            assert!(v["peclet"].is_null());
        } else {
            assert_eq!(reached, kept);
        }
    }
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "duct", [12, 10, 24], Some(2e-6), duct);
    let p = raw.to_str().unwrap();
    fails(&["transport", p, "--diffusivity", "-1e-9", "--peclet", "1"], &["--diffusivity", "≥ 0"]);
    fails(&["transport", p, "--diffusivity", "1e-9", "--peclet", "1", "--pressure-drop", "1"], &["not both"]);
    fails(&["transport", p, "--diffusivity", "1e-9"], &["--peclet", "--pressure-drop"]);
    fails(&["transport", p, "--diffusivity", "0", "--peclet", "1"], &["--peclet needs --diffusivity > 0"]);
    fails(
        &["transport", p, "--diffusivity", "1e-9", "--peclet", "1", "--axis", "y"],
        &["duct.raw", "y axis does not percolate"],
    );
    fails(
        &["transport", p, "--diffusivity", "1e-9", "--peclet", "1", "--inject", "pulse:-2"],
        &["--inject", "pulse:SECONDS"],
    );
}

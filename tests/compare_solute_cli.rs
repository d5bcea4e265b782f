//! `poresph compare --solute D_M --peclet PE`: the network's and SPH's breakthrough side by side
//! on a straight duct 2 × 2 voxels across and 12 long (one pore in the network, 4 particles
//! across the mirrored SPH box at K = 1), in the JSON, the text, the Markdown and one PNG.

mod common;

use assert_cmd::Command;
use common::duct_2x2;

fn compare(args: &[&str]) -> std::process::Output {
    Command::cargo_bin("poresph").unwrap().env("RAYON_NUM_THREADS", "2").arg("compare").args(args).output().unwrap()
}

/// For any steady flow through a closed (flux-inlet) sample the flux-weighted mean arrival is
/// V/Q exactly (ground-truth.md §10): 3 % is the tolerance for both models (the
/// network's is ~1e-5: truncation at 1e-5 of the tracer; SPH's the unrecovered tail and the
/// particles' ~1 % density variation). The duct's network is one well-mixed pore, whose
/// residence time is exponential: σ² = (V/Q)² exactly, here to the 1e-5 truncation and the
/// O(Δt²) remainder of the implicit step's correction (1e-3 allows both). SPH's Pe is set
/// from the settled mean velocity and reported from the stage's mean: equal to 2 % for a steady
/// flow.
#[test]
fn duct_breakthrough_of_both_models_at_one_peclet_number() {
    let dir = tempfile::tempdir().unwrap();
    let raw = duct_2x2(dir.path(), 12);
    let json = dir.path().join("cmp.json");
    let md = dir.path().join("cmp.md");
    let out = compare(&[
        raw.to_str().unwrap(),
        "--axis",
        "x",
        "--models",
        "network,sph",
        "--sph-per-voxel",
        "1",
        "--solute",
        "1e-9",
        "--peclet",
        "10",
        "--solute-pore-volumes",
        "4",
        "--json",
        json.to_str().unwrap(),
        "--report",
        md.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("solute along x: Pe = 10.0000") && text.contains("V/Q"), "{text}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let s = &v["axes"]["x"]["solute"];
    for m in ["network", "sph"] {
        let b = &s[m];
        for k in ["peclet", "mean_arrival_s", "pore_volume_m3", "flow_rate_m3_s", "dispersion_m2_s", "wall_s"] {
            assert!(b[k].is_number(), "{m}.{k}: {b}");
        }
        let balance = b["arrival_balance"].as_f64().unwrap();
        eprintln!(
            "{m}: t_mean/(V/Q) - 1 = {balance:+.3e}, D_L/D_m = {}, Pe = {}",
            b["dispersion_over_diffusivity"], b["peclet"]
        );
        assert!(balance.abs() < 0.03, "{m}: {balance}");
    }
    let net = &s["network"];
    assert!((net["peclet"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert_eq!(net["diffusivity_m2_s"].as_f64().unwrap(), 1e-9);
    let cstr = net["variance_s2"].as_f64().unwrap() / net["expected_arrival_s"].as_f64().unwrap().powi(2);
    assert!((cstr - 1.0).abs() < 1e-3, "one well-mixed pore: σ²/(V/Q)² = {cstr}");
    // The SPH stage lasts --solute-pore-volumes: its last outlet sample is half a sample
    // interval (V/Q / 100) short of 4 V/Q, give or take the mean velocity's drift.
    let sph = &s["sph"];
    let last = sph["breakthrough"].as_array().unwrap().last().unwrap()[0].as_f64().unwrap();
    let pv = last / sph["expected_arrival_s"].as_f64().unwrap();
    assert!((pv - 4.0).abs() < 0.05, "stage of {pv} pore volumes");
    // The flow run before the stage ended on one of its steady tests, and says which.
    let flow = &sph["flow"];
    eprintln!("SPH flow run: {flow}");
    assert!(flow["steady_by"].is_string() && flow["steps"].as_u64().unwrap() > 0, "{flow}");
    assert!(flow["stage_steps"].as_u64().unwrap() > 0 && flow["steady_scatter"]["mean_standard_error"].is_number());
    assert!(text.contains("flow run ") && text.contains("stage steps"), "{text}");
    let pe_sph = s["sph"]["peclet"].as_f64().unwrap();
    assert!((pe_sph / 10.0 - 1.0).abs() < 0.02, "{pe_sph}");
    let page = std::fs::read_to_string(&md).unwrap();
    assert!(page.contains("## Solute breakthrough along x") && page.contains("cmp_x_breakthrough.png"));
    assert!(dir.path().join("cmp_x_breakthrough.png").metadata().unwrap().len() > 1000);
}

#[test]
fn solute_without_peclet_is_one_line_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let raw = duct_2x2(dir.path(), 8);
    let out = compare(&[raw.to_str().unwrap(), "--models", "network", "--solute", "1e-9"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--solute D_M and --peclet PE go together") && err.lines().count() == 1, "{err}");
    let args = [raw.to_str().unwrap(), "--models", "network", "--solute", "1e-9", "--peclet", "1"];
    let out = compare(&[&args[..], &["--solute-pore-volumes", "-1"]].concat());
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--solute-pore-volumes must be a positive number") && err.lines().count() == 1, "{err}");
}

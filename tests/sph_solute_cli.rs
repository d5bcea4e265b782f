//! `poresph sph run --solute` and `poresph sph image --solute`: the solute stage after the
//! steady flow, end to end on a short plates scene (8 particles across a 1 m gap, 8 along the
//! periodic box) and on a voxel duct, its JSON `solute` part, the breakthrough CSV + PNG and
//! the tracer paths.

use assert_cmd::Command;

mod common;

/// BENCH_PLATES driven a hundred times harder (ū = g H²/(12 ν) = 8.3e-3 m/s, one pore volume
/// L/ū = 120 s ≈ 600 steps), D_m = 2e-3 m²/s: transverse mixing b²/D_m = 125 s ≈ one pore volume,
/// so six pore volumes recover the step to ~1e-3.
fn plates() -> String {
    common::BENCH_PLATES.replace("body_force = 1e-5", "body_force = 1e-3")
}

/// For a steady flow through the closed (flux-inlet) sample the flux-weighted mean arrival is
/// V/Q exactly (ground-truth.md §10): 3 % is the tolerance, covering the tail not yet
/// out (`unrecovered`, asserted below 1 %) and the particle volume's ≤ 1 % density variation.
/// The convex diffusion update keeps C/C0 in [0, 1] and the solute balance is round-off. No
/// tracer can be faster than the peak velocity 1.5 ū (5 % margin for the particles' velocity
/// fluctuation about the profile).
#[test]
fn plates_breakthrough_mean_arrival_is_pore_volume_over_flow_rate() {
    let (dir, scene) = common::write_scene(&plates());
    let prefix = dir.path().join("bt");
    let vtk = dir.path().join("vtk");
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .env("RAYON_NUM_THREADS", "2")
        .args(["sph", "run"])
        .arg(&scene)
        .args(["--quiet", "--json", "-", "--solute", "2e-3", "--inject", "step", "--paths", "8"])
        .args(["--pore-volumes", "6", "--breakthrough"])
        .arg(&prefix)
        .arg("--vtk")
        .arg(&vtk)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &j["solute"];
    for k in ["peclet", "mean_arrival_s", "pore_volume_m3", "flow_rate_m3_s", "dispersion_m2_s"] {
        assert!(s[k].is_number(), "{k}: {s}");
    }
    let curve = s["breakthrough"].as_array().unwrap();
    assert!(curve.len() > 100 && curve.iter().all(|p| p.as_array().unwrap().len() == 2));
    let balance = s["arrival_balance"].as_f64().unwrap();
    let v_over_q = s["pore_volume_m3"].as_f64().unwrap() / s["flow_rate_m3_s"].as_f64().unwrap();
    eprintln!(
        "plates: t_mean {} s, V/Q {v_over_q:.4e} s ({:+.3} %), unrecovered {}, D_L/D_m {}",
        s["mean_arrival_s"],
        balance * 100.0,
        s["unrecovered"],
        s["dispersion_over_diffusivity"]
    );
    assert!(balance.abs() < 0.03, "{balance}");
    assert!(s["unrecovered"].as_f64().unwrap().abs() < 0.01);
    let range = s["stage"]["c_range"].as_array().unwrap();
    assert!(range[0].as_f64().unwrap() >= 0.0 && range[1].as_f64().unwrap() <= 1.0, "{range:?}");
    assert!(s["stage"]["balance_error"].as_f64().unwrap() < 1e-10);
    let t = &s["travel_times"];
    assert_eq!(t["tracers"], 8);
    let times: Vec<f64> = t["times_s"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!(times.len() >= 4, "{t}");
    let fastest = 1.0 / (1.5 * s["velocity_m_s"].as_f64().unwrap());
    assert!(times.iter().all(|&x| x > 0.95 * fastest), "{times:?} against {fastest}");
    let csv = std::fs::read_to_string(dir.path().join("bt.csv")).unwrap();
    assert!(csv.starts_with("t_s,c_over_c0\n") && csv.lines().count() == curve.len() + 1);
    assert!(dir.path().join("bt.png").metadata().unwrap().len() > 1000);
    let vtp = std::fs::read(vtk.join("paths.vtp")).unwrap();
    assert!(vtp.windows(13).any(|w| w == b"travel_time_s"));
}

/// `sph image --solute` on a voxel image: a straight duct 2 × 2 voxels across and 6 long at one
/// particle per voxel edge (4 across the mirrored box), driven at Re 1 so the stage is short
/// (D_m 2e-8 m²/s, Pe ≈ 50). The same balance and 3 % as above: for any steady flow through the
/// closed sample the flux-weighted mean arrival is V/Q. Three pore volumes recover a step of
/// plug-like flow completely (unrecovered below 1 %). The image run's JSON carries the solute
/// part beside its own keys, and the breakthrough CSV and PNG are written.
#[test]
fn image_breakthrough_mean_arrival_is_pore_volume_over_flow_rate() {
    let dir = tempfile::tempdir().unwrap();
    let raw = common::duct_2x2(dir.path(), 6);
    let prefix = dir.path().join("bt");
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .env("RAYON_NUM_THREADS", "2")
        .args(["sph", "image"])
        .arg(&raw)
        .args(["--quiet", "--json", "-", "--axis", "x", "--per-voxel", "1", "--reynolds", "1"])
        .args(["--solute", "2e-8", "--inject", "step", "--paths", "4", "--pore-volumes", "3", "--breakthrough"])
        .arg(&prefix)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(j["permeability"]["m2"].is_number() && j["axis"] == "x", "{j}");
    let s = &j["solute"];
    for k in ["peclet", "mean_arrival_s", "pore_volume_m3", "flow_rate_m3_s", "dispersion_m2_s"] {
        assert!(s[k].is_number(), "{k}: {s}");
    }
    let balance = s["arrival_balance"].as_f64().unwrap();
    eprintln!("image duct: Pe {}, t_mean/(V/Q) - 1 = {balance:+.3e}, unrecovered {}", s["peclet"], s["unrecovered"]);
    assert!(balance.abs() < 0.03, "{balance}");
    assert!(s["unrecovered"].as_f64().unwrap().abs() < 0.01);
    let range = s["stage"]["c_range"].as_array().unwrap();
    assert!(range[0].as_f64().unwrap() >= 0.0 && range[1].as_f64().unwrap() <= 1.0, "{range:?}");
    assert!(s["stage"]["balance_error"].as_f64().unwrap() < 1e-10);
    assert_eq!(s["travel_times"]["tracers"], 4);
    let curve = s["breakthrough"].as_array().unwrap();
    let csv = std::fs::read_to_string(dir.path().join("bt.csv")).unwrap();
    assert!(csv.starts_with("t_s,c_over_c0\n") && csv.lines().count() == curve.len() + 1);
    assert!(dir.path().join("bt.png").metadata().unwrap().len() > 1000);
}

#[test]
fn solute_flags_without_solute_are_an_error() {
    let (_dir, scene) = common::write_scene(common::BENCH_PLATES);
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args(["sph", "run"])
        .arg(&scene)
        .args(["--paths", "4"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("need --solute") && err.lines().count() == 1, "{err}");
}

//! End-to-end `poresph compare`: the network and the direct solve side by side on an
//! hourglass channel (two pores, one throat), where every unit of flow must pass the one
//! throat — so the throat-by-throat check has exact answers to meet.

mod common;

use assert_cmd::Command;
use common::write_sample;

/// The hourglass of tests/network_vs_lbm.rs: radius 8 voxels at the faces, 3 at the middle,
/// 48 voxels along x in a 20 × 20 box.
fn hourglass(z: usize, y: usize, x: usize) -> bool {
    let t = ((x as f64 + 0.5) - 24.0).abs() / 24.0;
    let r = 3.0 + 5.0 * t;
    (y as f64 + 0.5 - 10.0).powi(2) + (z as f64 + 0.5 - 10.0).powi(2) < r * r
}

fn compare(args: &[&str]) -> std::process::Output {
    Command::cargo_bin("poresph").unwrap().arg("compare").args(args).arg("--quiet").output().unwrap()
}

fn column(header: &str, name: &str) -> usize {
    header.split(',').position(|c| c == name).unwrap_or_else(|| panic!("no column {name} in {header}"))
}

#[test]
fn hourglass_throat_carries_the_whole_flow_in_both_models() {
    let dir = tempfile::tempdir().unwrap();
    let h = 1e-6;
    let raw = write_sample(dir.path(), "hourglass", [20, 20, 48], Some(h), hourglass);
    let prefix = dir.path().join("cmp");
    let md = dir.path().join("cmp.md");
    let out = compare(&[
        raw.to_str().unwrap(),
        "--axis",
        "x",
        "--json",
        "-",
        "--csv",
        prefix.to_str().unwrap(),
        "--report",
        md.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!((v["pores"].as_u64(), v["throats"].as_u64()), (Some(2), Some(1)));
    let x = &v["axes"]["x"];
    assert_eq!(x["percolating"], true);
    assert_eq!(x["direct"]["converged"], true);
    let (kn, kd) = (x["network"]["m2"].as_f64().unwrap(), x["direct"]["m2"].as_f64().unwrap());
    // The error is reported as computed from the two k (the physics bound on it is
    // tests/network_vs_lbm.rs' job).
    assert!((x["network_error"].as_f64().unwrap() - (kn / kd - 1.0)).abs() < 1e-12);
    assert!(x["network"]["time_s"].as_f64().unwrap() >= v["extraction_time_s"].as_f64().unwrap());
    let history = x["direct"]["history"].as_array().unwrap();
    assert_eq!(history.last().unwrap()["m2"].as_f64().unwrap(), kd);
    assert_eq!(x["throats"]["compared"], 1);
    assert_eq!(x["throats"]["without_resolved_conductance"], 0);

    assert_eq!(x["throats"]["face_contacts"], 2);

    let table = std::fs::read_to_string(dir.path().join("cmp_x_throats.csv")).unwrap();
    let mut lines = table.lines();
    let header = lines.next().unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let kinds: Vec<&str> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(kinds, ["throat", "inlet", "outlet"], "{table}");
    let value = |row: &[&str], name: &str| -> f64 { row[column(header, name)].parse().unwrap() };
    // All the flow passes the throat and each face contact. In the network that is its mass
    // balance (round-off, then the CSV's 7 significant digits: 1e-6). In the direct solve the interface flux (mean of
    // the two voxels' velocities on each face) and the face layer's flux equal the flux
    // through any cross-section at steady state; 0.5 % allows for the unconverged remainder
    // (tolerance 1e-5 on k) and the f32 field.
    for row in &rows {
        assert!((value(row, "network_flow_fraction") - 1.0).abs() < 1e-6, "{table}");
        assert!((value(row, "direct_flow_fraction") - 1.0).abs() < 5e-3, "{table}");
        // Pressure differences point downstream and lie within the drop across the sample.
        for name in ["network_dp_fraction", "direct_dp_fraction"] {
            let dp = value(row, name);
            assert!(dp > 0.0 && dp < 1.0, "{name} = {dp}: {table}");
        }
        assert!(value(row, "direct_size_factor_m3") > 0.0, "{table}");
    }
    // The network's drops along the three conduits in series add up to the drop across the
    // sample (to the CSV's 7 significant digits).
    let total: f64 = rows.iter().map(|r| value(r, "network_dp_fraction")).sum();
    assert!((total - 1.0).abs() < 1e-6, "{table}");

    let page = std::fs::read_to_string(&md).unwrap();
    assert!(page.contains("| x |"), "{page}");
    for png in ["cmp_x_error_vs_time.png", "cmp_x_throat_conductance.png"] {
        let bytes = std::fs::read(dir.path().join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{png}");
        assert!(page.contains(png));
    }
}

#[test]
fn text_summary_has_units_and_a_sealed_axis_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "hourglass", [20, 20, 48], Some(1e-6), hourglass);
    let out = compare(&[raw.to_str().unwrap(), "--axis", "y"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("y: not percolating (k = 0 m² in both models)"), "{text}");
}

#[test]
fn missing_voxel_size_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "hourglass", [20, 20, 48], None, hourglass);
    let out = compare(&[raw.to_str().unwrap(), "--axis", "x"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no voxel size") && err.contains("hourglass.raw"), "{err}");
}

/// `--refine 2`: the direct solve runs on 2³ nodes per voxel and its field is averaged back
/// onto the voxels. Its k must be the one `poresph lbm --refine 2` finds on the same lattice
/// (same settings, same threads: the same run, to round-off), the network must be the
/// image's own, and the averaged field must still carry the whole flow through the throat
/// and each face contact: a voxel's mean velocity is the flux through its layer averaged over
/// the layer's node planes (0.5 %, as above).
#[test]
fn refine_checks_the_network_against_a_finer_direct_solve() {
    let dir = tempfile::tempdir().unwrap();
    let h = 1e-6;
    let raw = write_sample(dir.path(), "hourglass", [20, 20, 48], Some(h), hourglass);
    let prefix = dir.path().join("fine");
    let json = dir.path().join("cmp.json");
    let run = |refine: &str| -> (serde_json::Value, String) {
        let out = compare(&[
            raw.to_str().unwrap(),
            "--axis",
            "x",
            "--refine",
            refine,
            "--json",
            json.to_str().unwrap(),
            "--csv",
            prefix.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        (
            serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    };
    let ((coarse, coarse_text), (fine, fine_text)) = (run("1"), run("2"));
    // The text summary says when the reference was refined.
    assert!(fine_text.contains("lattice Boltzmann on 2 nodes per voxel edge"), "{fine_text}");
    assert!(!coarse_text.contains("nodes per voxel edge"), "{coarse_text}");
    assert_eq!(fine["image"]["refine"], 2);
    assert_eq!(fine["image"]["dims"], serde_json::json!([20, 20, 48]));
    assert_eq!(fine["axes"]["x"]["network"]["m2"], coarse["axes"]["x"]["network"]["m2"]);
    let kd = fine["axes"]["x"]["direct"]["m2"].as_f64().unwrap();
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args([
            "lbm",
            raw.to_str().unwrap(),
            "--axis",
            "x",
            "--refine",
            "2",
            "--tolerance",
            "1e-5",
            "--json",
            "-",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lbm: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let kl = lbm["permeability"]["x"]["m2"].as_f64().unwrap();
    assert!((kd / kl - 1.0).abs() < 1e-12, "compare {kd:e} m², lbm {kl:e} m²");
    let kc = coarse["axes"]["x"]["direct"]["m2"].as_f64().unwrap();
    eprintln!("hourglass direct k: {kc:.5e} m² on one node per voxel, {kd:.5e} m² on two");

    let table = std::fs::read_to_string(dir.path().join("fine_x_throats.csv")).unwrap();
    let mut lines = table.lines();
    let header = lines.next().unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3, "{table}");
    for row in &rows {
        let q: f64 = row[column(header, "direct_flow_fraction")].parse().unwrap();
        assert!((q - 1.0).abs() < 5e-3, "{table}");
        let dp: f64 = row[column(header, "direct_dp_fraction")].parse().unwrap();
        assert!(dp > 0.0 && dp < 1.0, "{table}");
    }
}

/// `--refine 1,2,3`: a convergence study of the reference. Each level's k must be the one
/// `poresph lbm --refine 1,2,3` finds (same lattices, buffer in voxels and tolerance; to
/// round-off), the network's error against the extrapolation must be computed from the JSON's
/// own numbers, and the text must carry both. A duct two voxels wide between reservoirs, the
/// thinnest channel, where the levels differ by 10 %.
#[test]
fn refine_list_gives_the_network_error_against_the_extrapolated_reference() {
    let dir = tempfile::tempdir().unwrap();
    let raw =
        write_sample(dir.path(), "duct", [4, 4, 12], Some(1e-6), |z, y, _| (1..3).contains(&z) && (1..3).contains(&y));
    let json = dir.path().join("cmp.json");
    let out = compare(&[raw.to_str().unwrap(), "--axis", "x", "--refine", "1,2,3", "--json", json.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("direct solve on 1 / 2 / 3 nodes per voxel edge") && text.contains("against it"), "{text}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let a = &v["axes"]["x"];
    let study = &a["direct_convergence"];
    let levels: Vec<f64> = study["levels"].as_array().unwrap().iter().map(|l| l["m2"].as_f64().unwrap()).collect();
    assert_eq!(levels[2], a["direct"]["m2"].as_f64().unwrap());
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args([
            "lbm",
            raw.to_str().unwrap(),
            "--axis",
            "x",
            "--refine",
            "1,2,3",
            "--tolerance",
            "1e-5",
            "--json",
            "-",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lbm: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (i, l) in lbm["convergence"]["x"]["levels"].as_array().unwrap().iter().enumerate() {
        let k = l["m2"].as_f64().unwrap();
        assert!((levels[i] / k - 1.0).abs() < 1e-12, "level {i}: compare {:e} m², lbm {k:e} m²", levels[i]);
    }
    let limit = study["extrapolated"]["m2"].as_f64().unwrap();
    // The same extrapolation of the same levels, in m² here and in voxel² (then scaled) there.
    let lbm_limit = lbm["convergence"]["x"]["extrapolated"]["m2"].as_f64().unwrap();
    assert!((limit / lbm_limit - 1.0).abs() < 1e-12, "compare {limit:e} m², lbm {lbm_limit:e} m²");
    let err = a["network_error_extrapolated"].as_f64().unwrap();
    assert!((err - (a["network"]["m2"].as_f64().unwrap() / limit - 1.0)).abs() < 1e-12, "{err}");
    assert!(levels[0] > levels[1] && levels[1] > levels[2] && levels[2] > limit, "{levels:?} → {limit:e}");
    let out = compare(&[raw.to_str().unwrap(), "--refine", "2,2"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("must increase strictly"));
}

//! End-to-end `poresph compare`: the models side by side on one image under one set of
//! boundary conditions. The hourglass channel (two pores, one throat) has exact answers for the
//! throat-by-throat check: every unit of flow must pass the one throat. The hourglass and the
//! straight duct are mirror-symmetric along the flow, so their mirror-periodic direct solve is
//! the plain periodic one `poresph lbm --buffer 0` runs.

mod common;

use assert_cmd::Command;
use common::{duct_2x2, write_sample};

/// The hourglass of tests/network_vs_lbm.rs: radius 8 voxels at the faces, 3 at the middle,
/// 48 voxels along x in a 20 × 20 box.
fn hourglass(z: usize, y: usize, x: usize) -> bool {
    let t = ((x as f64 + 0.5) - 24.0).abs() / 24.0;
    let r = 3.0 + 5.0 * t;
    (y as f64 + 0.5 - 10.0).powi(2) + (z as f64 + 0.5 - 10.0).powi(2) < r * r
}

fn compare(args: &[&str]) -> std::process::Output {
    Command::cargo_bin("poresph").unwrap().arg("compare").args(args).output().unwrap()
}

fn lbm_periodic(raw: &str, refine: &str) -> serde_json::Value {
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args([
            "lbm",
            raw,
            "--axis",
            "x",
            "--buffer",
            "0",
            "--refine",
            refine,
            "--tolerance",
            "1e-5",
            "--json",
            "-",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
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
        "--models",
        "network,lbm",
        "--json",
        "-",
        "--csv",
        prefix.to_str().unwrap(),
        "--report",
        md.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let x = &v["axes"]["x"];
    assert_eq!(x["percolating"], true);
    let (network, lbm) = (&x["models"]["network"], &x["models"]["lbm"]);
    assert!(x["models"]["sph"].is_null(), "not asked for");
    assert_eq!(lbm["levels"][0]["converged"], true);
    let (kn, kd) = (network["m2"].as_f64().unwrap(), lbm["m2"].as_f64().unwrap());
    // One lattice: the reference is that solve, not shown converged, and says so.
    assert_eq!(x["reference"]["source"], "lbm-finest");
    assert_eq!(x["reference"]["m2"].as_f64().unwrap(), kd);
    assert!(v["caveats"].as_array().unwrap().iter().any(|c| c.as_str().unwrap().contains("not shown converged")));
    // The error is reported as computed from the two k (the physics bound on it is
    // tests/network_vs_lbm.rs' job).
    assert!((network["error"].as_f64().unwrap() - (kn / kd - 1.0)).abs() < 1e-12);
    assert!(network["wall_s"].as_f64().unwrap() > 0.0 && lbm["wall_s"].as_f64().unwrap() > 0.0);
    let history = lbm["history"].as_array().unwrap();
    assert_eq!(history.last().unwrap()["m2"].as_f64().unwrap(), kd);
    let t = &lbm["throats"];
    assert_eq!((t["compared"].as_u64(), t["face_contacts"].as_u64()), (Some(1), Some(2)));
    assert_eq!(t["without_resolved_conductance"], 0);
    // The direct field's pores balance: all the flow enters, passes the throat and leaves
    // (flows between regions in weak form: 0.5 % allows for the unconverged remainder and the
    // f32 field).
    assert!(t["mass_balance"]["max_imbalance"].as_f64().unwrap() < 5e-3, "{t}");

    let table = std::fs::read_to_string(dir.path().join("cmp_x_lbm_throats.csv")).unwrap();
    let mut lines = table.lines();
    let header = lines.next().unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let kinds: Vec<&str> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(kinds, ["throat", "inlet", "outlet"], "{table}");
    let value = |row: &[&str], name: &str| -> f64 { row[column(header, name)].parse().unwrap() };
    // All the flow passes the throat and each face contact. In the network that is its mass
    // balance (round-off, then the CSV's 7 significant digits: 1e-6). In the direct solve the
    // weak-form flow between two regions equals the flux through any cross-section at steady
    // state; 0.5 % allows for the unconverged remainder (tolerance 1e-5 on k) and the f32 field.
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
    // The hourglass is symmetric along x: its mirror-periodic solve is the periodic one of
    // `poresph lbm --buffer 0` (two periods against one, converged to 1e-5: 1e-4).
    let periodic = lbm_periodic(raw.to_str().unwrap(), "1");
    let kp = periodic["permeability"]["x"]["m2"].as_f64().unwrap();
    assert!((kd / kp - 1.0).abs() < 1e-4, "compare {kd:e} m², lbm --buffer 0 {kp:e} m²");

    let page = std::fs::read_to_string(&md).unwrap();
    assert!(page.contains("| x | lattice Boltzmann |"), "{page}");
    for png in ["cmp_x_error_vs_time.png", "cmp_x_lbm_throat_conductance.png"] {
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
    assert!(text.contains("y: not percolating (k = 0 m²)"), "{text}");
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

/// `--refine 1,2,3`: a convergence study of the direct solve. Each level's k must be the one
/// `poresph lbm --buffer 0 --refine 1,2,3` finds (a straight duct is uniform along the flow, so
/// the mirrored and the plain periodic lattices evolve alike: to round-off), the extrapolation
/// becomes the reference and every model's error is computed against it. A duct two voxels
/// wide, the thinnest channel, where the levels differ by 10 %.
#[test]
fn refine_list_gives_every_model_an_error_against_the_extrapolated_reference() {
    let dir = tempfile::tempdir().unwrap();
    let raw = duct_2x2(dir.path(), 12);
    let json = dir.path().join("cmp.json");
    let out = compare(&[
        raw.to_str().unwrap(),
        "--axis",
        "x",
        "--models",
        "network,lbm",
        "--refine",
        "1,2,3",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let a = &v["axes"]["x"];
    let lbm = &a["models"]["lbm"];
    let levels: Vec<f64> = lbm["levels"].as_array().unwrap().iter().map(|l| l["m2"].as_f64().unwrap()).collect();
    assert_eq!(levels[2], lbm["m2"].as_f64().unwrap());
    let periodic = lbm_periodic(raw.to_str().unwrap(), "1,2,3");
    for (i, l) in periodic["convergence"]["x"]["levels"].as_array().unwrap().iter().enumerate() {
        let k = l["m2"].as_f64().unwrap();
        assert!((levels[i] / k - 1.0).abs() < 1e-9, "level {i}: compare {:e} m², lbm {k:e} m²", levels[i]);
    }
    let limit = lbm["extrapolated"]["m2"].as_f64().unwrap();
    assert!((limit / periodic["convergence"]["x"]["extrapolated"]["m2"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    assert_eq!(a["reference"]["source"], "lbm-extrapolated");
    assert_eq!(a["reference"]["m2"].as_f64().unwrap(), limit);
    let net = &a["models"]["network"];
    let err = net["error"].as_f64().unwrap();
    assert!((err - (net["m2"].as_f64().unwrap() / limit - 1.0)).abs() < 1e-12, "{err}");
    for (i, l) in lbm["levels"].as_array().unwrap().iter().enumerate() {
        assert!((l["error"].as_f64().unwrap() - (levels[i] / limit - 1.0)).abs() < 1e-12);
    }
    assert!(levels[0] > levels[1] && levels[1] > levels[2] && levels[2] > limit, "{levels:?} → {limit:e}");
    let out = compare(&[raw.to_str().unwrap(), "--refine", "2,2"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("must increase strictly"));
}

/// All three models on a square duct 4 voxels wide (a generated sample with its exact k in the
/// sidecar): the analytic value is the reference, every model and resolution has an error
/// against it, SPH's two resolutions are listed with their particles and steps, and its
/// throat check is there.
#[test]
fn all_three_models_on_a_generated_duct_are_scored_against_its_analytic_k() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("duct.raw");
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .args([
            "generate",
            "duct",
            "--dims",
            "6,6,4",
            "--side",
            "4",
            "--axis",
            "x",
            "--voxel-size",
            "1e-6",
            "-o",
            raw.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let md = dir.path().join("all.md");
    let prefix = dir.path().join("all");
    let out = compare(&[
        raw.to_str().unwrap(),
        "--axis",
        "x",
        "--models",
        "network,sph,lbm",
        "--sph-per-voxel",
        "1,2",
        "--json",
        "-",
        "--report",
        md.to_str().unwrap(),
        "--csv",
        prefix.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let a = &v["axes"]["x"];
    assert_eq!(a["reference"]["source"], "analytic");
    let exact = a["reference"]["m2"].as_f64().unwrap();
    for m in ["network", "sph", "lbm"] {
        let r = &a["models"][m];
        let (k, e) = (r["m2"].as_f64().unwrap(), r["error"].as_f64().unwrap());
        assert!((e - (k / exact - 1.0)).abs() < 1e-12, "{m}: {r}");
        assert!(r["mD"].as_f64().unwrap() > 0.0 && r["wall_s"].as_f64().unwrap() > 0.0, "{m}");
    }
    let sph = &a["models"]["sph"];
    assert_eq!(sph["size_unit"], "particles");
    let levels = sph["levels"].as_array().unwrap();
    assert_eq!(levels.iter().map(|l| l["resolution"].as_u64().unwrap()).collect::<Vec<_>>(), [1, 2]);
    assert!(levels[1]["size"].as_u64().unwrap() > 4 * levels[0]["size"].as_u64().unwrap());
    assert!(levels.iter().all(|l| l["steps"].as_u64().unwrap() > 0 && l["converged"] == true));
    assert!(sph["throats"]["mass_balance"].is_object());
    assert_eq!(v["boundary"]["lateral"], "symmetry planes (free slip, no flow through the faces)");
    let page = std::fs::read_to_string(&md).unwrap();
    assert!(page.contains("| x | SPH | 2 |") && page.contains("all_x_error_vs_time.png"), "{page}");
    // SPH's throat check is written as the lattice Boltzmann's is: a CSV per conduit and the
    // conductance scatter plot, with the same conduits (the network's) in both tables.
    let conduits = |m: &str| -> Vec<String> {
        let table = std::fs::read_to_string(dir.path().join(format!("all_x_{m}_throats.csv"))).unwrap();
        table.lines().skip(1).map(|l| l.split(',').next().unwrap().to_string()).collect()
    };
    let sph_rows = conduits("sph");
    assert!(!sph_rows.is_empty());
    assert_eq!(sph_rows, conduits("lbm"));
    for png in ["all_x_sph_throat_conductance.png", "all_x_lbm_throat_conductance.png"] {
        let bytes = std::fs::read(dir.path().join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{png}");
        assert!(page.contains(png), "{page}");
    }
}

/// The sidecar's `default_crop` is the crop `compare` takes without `--crop` (named in the
/// JSON and the text), `--whole` and `--crop` override it, and one that does not parse is a
/// one-line error naming the sidecar.
#[test]
fn the_sidecar_default_crop_is_taken_unless_overridden() {
    let dir = tempfile::tempdir().unwrap();
    let raw = write_sample(dir.path(), "hourglass", [20, 20, 48], Some(1e-6), hourglass);
    let side = dir.path().join("hourglass.json");
    let mut sidecar: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
    sidecar["default_crop"] = "2:18,2:18,8:40".into();
    std::fs::write(&side, sidecar.to_string()).unwrap();
    let raw = raw.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec![raw, "--axis", "x", "--models", "network", "--json", "-"];
        args.extend_from_slice(extra);
        let out = compare(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()["image"].clone()
    };
    let default = run(&[]);
    assert_eq!(default["crop"], "2:18,2:18,8:40");
    assert_eq!(default["crop_from"], "sidecar");
    assert_eq!(default["dims"], serde_json::json!([16, 16, 32]));
    let whole = run(&["--whole"]);
    assert!(whole["crop"].is_null() && whole["crop_from"].is_null(), "{whole}");
    assert_eq!(whole["dims"], serde_json::json!([20, 20, 48]));
    let flag = run(&["--crop", "0:20,0:20,0:24"]);
    assert_eq!((flag["crop"].as_str(), flag["crop_from"].as_str()), (Some("0:20,0:20,0:24"), Some("flag")));
    let text = compare(&[raw, "--axis", "x", "--models", "network"]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("(crop 2:18,2:18,8:40: the sample's default_crop"));

    sidecar["default_crop"] = "2:18,2:18".into();
    std::fs::write(&side, sidecar.to_string()).unwrap();
    let bad = compare(&[raw, "--axis", "x", "--models", "network"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("hourglass.json: default_crop: crop '2:18,2:18' is not Z0:Z1"), "{err}");
}

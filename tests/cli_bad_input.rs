//! Every bad input gets a one-line error naming the file and the problem, exit code 2, and no
//! panic — checked through the library and through the `poresph` binary.

use assert_cmd::Command;
use poresph::io::raw::write_raw;
use poresph::io::sidecar::{write_sidecar, Sidecar};
use poresph::io::tiff::{write_stack, Compression, WriteOptions};
use poresph::io::{read_volume, ReadOptions};
use poresph::network::grid::{Dims, Grid};
use poresph::volume::Samples;
use std::fs::File;
use std::path::Path;
use tiff::encoder::{colortype, TiffEncoder};

mod common;

use common::fails;

/// Library-level: `read_volume` fails with a message containing every string of `expect`.
fn read_fails(path: &Path, opts: &ReadOptions, expect: &[&str]) {
    let msg = read_volume(path, opts).unwrap_err().to_string();
    for e in expect {
        assert!(msg.contains(e), "'{e}' missing from: {msg}");
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A minimal little-endian TIFF with the given (tag, value) SHORT/LONG entries and strip data.
fn handmade_tiff(path: &Path, entries: &[(u16, u32)], data: &[u8]) {
    let n = entries.len() + 2; // + StripOffsets, StripByteCounts
    let data_at = 8 + 2 + 12 * n as u32 + 4;
    let mut all: Vec<(u16, u32)> = entries.to_vec();
    all.push((273, data_at));
    all.push((279, data.len() as u32));
    all.sort();
    let mut b = b"II*\0".to_vec();
    b.extend(8u32.to_le_bytes());
    b.extend((n as u16).to_le_bytes());
    for (tag, v) in all {
        b.extend(tag.to_le_bytes());
        b.extend(4u16.to_le_bytes()); // LONG
        b.extend(1u32.to_le_bytes());
        b.extend(v.to_le_bytes());
    }
    b.extend(0u32.to_le_bytes());
    b.extend(data);
    std::fs::write(path, b).unwrap();
}

#[test]
fn truncated_tiff() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("cut.tif");
    let g = Grid::from_fn(Dims::new(4, 32, 32).unwrap(), |z, y, x| (z + y + x) as u8);
    write_stack(&p, &g, &WriteOptions { compression: Compression::None, voxel_size_m: None }).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    // Cut inside the pixel data of a later page (the IFDs of the tiff crate's writer follow
    // their page's data, so this also loses the later IFDs).
    std::fs::write(&p, &bytes[..bytes.len() * 3 / 5]).unwrap();
    read_fails(&p, &ReadOptions::default(), &["cut.tif", "TIFF"]);
    fails(&["info", s(&p)], &["cut.tif", "TIFF"]);
}

#[test]
fn garbage_with_tif_extension() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("junk.tif");
    std::fs::write(&p, b"definitely not a tiff file").unwrap();
    read_fails(&p, &ReadOptions::default(), &["junk.tif", "corrupt"]);
    fails(&["info", s(&p)], &["junk.tif", "corrupt"]);
}

#[test]
fn thirty_two_bit_int_tiff() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("i32.tif");
    let mut enc = TiffEncoder::new(File::create(&p).unwrap()).unwrap();
    enc.write_image::<colortype::GrayI32>(2, 2, &[1, -2, 3, 4]).unwrap();
    read_fails(&p, &ReadOptions::default(), &["i32.tif", "unsupported sample format", "32-bit signed integer"]);
    fails(&["info", s(&p)], &["i32.tif", "32-bit signed integer"]);
}

#[test]
fn rgb_tiff() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("colour.tif");
    let mut enc = TiffEncoder::new(File::create(&p).unwrap()).unwrap();
    enc.write_image::<colortype::RGB8>(2, 1, &[1, 2, 3, 4, 5, 6]).unwrap();
    read_fails(&p, &ReadOptions::default(), &["colour.tif", "RGB"]);
    fails(&["segment", s(&p), "-o", s(&dir.path().join("o.tif"))], &["colour.tif", "RGB", "grayscale"]);
}

#[test]
fn one_bit_tiff() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bilevel.tif");
    // 8×2 pixels, 1 bit each: one byte per row.
    handmade_tiff(&p, &[(256, 8), (257, 2), (258, 1), (259, 1), (262, 1), (277, 1), (278, 2)], &[0b1010_1010, 0xFF]);
    read_fails(&p, &ReadOptions::default(), &["bilevel.tif", "1-bit"]);
    fails(&["info", s(&p)], &["bilevel.tif", "1-bit"]);
}

#[test]
fn sidecar_byte_count_mismatch() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("odd.raw");
    std::fs::write(&p, vec![0u8; 999]).unwrap();
    let sc = Sidecar { dims: Some([10, 10, 10]), dtype: Some("uint8".into()), ..Default::default() };
    write_sidecar(&p, &sc).unwrap();
    read_fails(&p, &ReadOptions::default(), &["odd.raw", "999 bytes", "need 1000"]);
    fails(&["info", s(&p)], &["odd.raw", "999 bytes", "need 1000"]);
}

#[test]
fn zero_dims() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("flat.raw");
    std::fs::write(&p, vec![0u8; 16]).unwrap();
    let opts = ReadOptions { dims: Some([4, 0, 4]), ..Default::default() };
    read_fails(&p, &opts, &["flat.raw", "invalid dims"]);
    fails(&["info", s(&p), "--dims", "4,0,4"], &["flat.raw", "invalid dims [4, 0, 4]"]);
}

#[test]
fn missing_sidecar() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("alone.raw");
    std::fs::write(&p, vec![0u8; 8]).unwrap();
    read_fails(&p, &ReadOptions::default(), &["alone.raw", "alone.json", "--dims"]);
    fails(&["info", s(&p)], &["alone.raw", "alone.json", "--dims"]);
}

#[test]
fn missing_file() {
    fails(&["info", "/nonexistent/dir/none.tif"], &["none.tif", "no such file"]);
    // The OS reason is said once, not once per level of the error chain.
    let out = Command::cargo_bin("poresph").unwrap().args(["info", "/nonexistent/none.raw"]).output().unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stderr).matches("no such file").count(), 1);
}

#[test]
fn nan_in_float_data() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("holes.raw");
    let mut g = Grid::filled(Dims::new(2, 3, 4).unwrap(), 0.5f32);
    *g.get_mut(0, 1, 2) = f32::NAN;
    *g.get_mut(1, 2, 3) = f32::NAN;
    write_raw(&p, &Samples::F32(g)).unwrap();
    let sc = Sidecar { dims: Some([2, 3, 4]), dtype: Some("float32".into()), ..Default::default() };
    write_sidecar(&p, &sc).unwrap();
    read_fails(&p, &ReadOptions::default(), &["holes.raw", "2 NaN"]);
    fails(&["segment", s(&p), "-o", s(&dir.path().join("o.tif"))], &["holes.raw", "2 NaN", "z=0, y=1, x=2"]);
}

#[test]
fn all_solid_and_all_pore_results() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("gray.raw");
    let g = Grid::from_fn(Dims::new(4, 4, 4).unwrap(), |_, _, x| 100 + x as u8);
    write_raw(&p, &Samples::U8(g)).unwrap();
    write_sidecar(&p, &Sidecar { dims: Some([4, 4, 4]), ..Default::default() }).unwrap();
    let out = dir.path().join("o.tif");
    fails(&["segment", s(&p), "-o", s(&out), "--threshold", "10"], &["gray.raw", "all solid", "64 voxels"]);
    fails(&["segment", s(&p), "-o", s(&out), "--threshold", "250"], &["gray.raw", "all pore"]);
    assert!(!out.exists(), "no output written for a one-phase segmentation");
}

#[test]
fn constant_image_cannot_be_segmented_but_info_reports_it() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("blank.raw");
    write_raw(&p, &Samples::U8(Grid::filled(Dims::new(3, 3, 3).unwrap(), 0))).unwrap();
    write_sidecar(&p, &Sidecar { dims: Some([3, 3, 3]), pore_value: Some(1.0), ..Default::default() }).unwrap();
    fails(&["segment", s(&p), "-o", s(&dir.path().join("o.tif"))], &["blank.raw", "constant"]);
    let out = Command::cargo_bin("poresph").unwrap().args(["info", s(&p)]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("porosity     0.000000") && text.contains("all solid"), "{text}");
    assert!(text.contains("otsu         undefined"), "{text}");
}

#[test]
fn bad_flags_are_errors_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("v.raw");
    std::fs::write(&p, vec![0u8; 8]).unwrap();
    fails(&["info", s(&p), "--dims", "2,2,2", "--dtype", "int64"], &["v.raw", "unsupported dtype 'int64'"]);
    fails(&["info", s(&p), "--dims", "2,2,2", "--voxel-size", "0"], &["--voxel-size must be a positive length"]);
    fails(&["segment", s(&p), "--dims", "2,2,2", "-o", "out.png"], &["out.png", ".tif"]);
    fails(&["segment", s(&p), "--dims", "2,2,2", "-o", "o.tif", "--method", "threshold"], &["--threshold"]);
}

/// Regression: a sidecar voxel size of 0 or below was taken as it was (`info` printed a
/// negative extent, `pores` zero volumes, `lbm` k = 0 m²).
#[test]
fn non_positive_sidecar_voxel_size() {
    let dir = tempfile::tempdir().unwrap();
    for v in [0.0, -2e-6] {
        let p = common::write_sample(dir.path(), "flatvox", [2, 3, 4], Some(v), |_, _, x| x > 0);
        read_fails(&p, &ReadOptions::default(), &["flatvox.raw", "flatvox.json", "positive length"]);
        for cmd in ["info", "pores", "lbm", "segment"] {
            fails(
                &[cmd, s(&p), "-o", s(&dir.path().join("o.tif"))][..if cmd == "segment" { 4 } else { 2 }],
                &["flatvox.raw", "voxel_size_m", "positive length"],
            );
        }
        // The flag wins over the sidecar.
        Command::cargo_bin("poresph").unwrap().args(["info", s(&p), "--voxel-size", "1e-6"]).assert().success();
    }
}

/// Regression: `--pore-value nan` matched no voxel and was reported as an all-solid image.
#[test]
fn nan_pore_value_flag() {
    let dir = tempfile::tempdir().unwrap();
    let p = common::write_sample(dir.path(), "v", [2, 2, 2], Some(1e-6), |_, _, x| x > 0);
    fails(&["pores", s(&p), "--pore-value", "nan"], &["--pore-value", "finite", "NaN"]);
}

/// Regression: a gzip raw whose sidecar asks for 10¹² voxels aborted the process ("memory
/// allocation of 1000000000000 bytes failed"); the byte count of a gzip stream is only known
/// after decoding it, so the buffer is now reserved fallibly.
#[test]
fn gzip_raw_with_impossible_dims() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("huge.raw.gz");
    write_raw(&p, &Samples::U8(Grid::filled(Dims::new(2, 2, 2).unwrap(), 1))).unwrap();
    write_sidecar(&p, &Sidecar { dims: Some([10_000, 10_000, 10_000]), ..Default::default() }).unwrap();
    fails(&["info", s(&p)], &["huge.raw.gz", "cannot allocate", "[10000, 10000, 10000]"]);
    // Dims whose product overflows are named as such (they were said to have a zero extent).
    fails(&["info", s(&p), "--dims", "99999999999,99999999999,9999999999"], &["huge.raw.gz", "overflows"]);
}

/// Regression: `generate` with a box too large for the memory aborted the process, and blobs
/// with a tiny blobiness panicked ("capacity overflow") building a kernel wider than any box.
#[test]
fn generate_refuses_impossible_boxes_and_filters() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big.raw");
    fails(
        &["generate", "tube", "--dims", "100000,100000,100000", "--radius", "3", "-o", s(&out)],
        &["big.raw", "cannot allocate"],
    );
    fails(
        &["generate", "pack", "--dims", "100000,100000,100000", "--radius", "3", "--porosity", "0.5", "-o", s(&out)],
        &["big.raw", "cannot allocate"],
    );
    fails(
        &["generate", "blobs", "--dims", "10000,10000,10000", "--porosity", "0.3", "-o", s(&out)],
        &["big.raw", "cannot allocate"],
    );
    fails(
        &["generate", "blobs", "--dims", "8,8,8", "--porosity", "0.3", "--blobiness", "1e-300", "-o", s(&out)],
        &["big.raw", "blobiness 1e-300", "wider than the box"],
    );
    assert!(!out.exists());
}

/// Regressions of `poresph lbm`: `--buffer 100000000000` aborted the process allocating 28 TB,
/// `--tau 1e300` ran for minutes and printed a k of 10²⁸⁵ m², and an all-pore image (mirror
/// faces: nothing resists the flow) ran 200 000 steps to an unbounded k.
#[test]
fn lbm_refuses_huge_buffers_degenerate_tau_and_unbounded_flow() {
    let dir = tempfile::tempdir().unwrap();
    let channel = common::write_sample(dir.path(), "channel", [3, 3, 6], Some(1e-6), |z, y, _| z == 1 && y == 1);
    fails(&["lbm", s(&channel), "--axis", "x", "--buffer", "100000000000"], &["channel.raw", "buffer layers"]);
    fails(&["lbm", s(&channel), "--axis", "x", "--tau", "1e300"], &["channel.raw", "tau must be in (0.5, 1000]"]);
    let open = common::write_sample(dir.path(), "open", [1, 4, 4], Some(1e-6), |_, _, _| true);
    fails(&["lbm", s(&open), "--axis", "x"], &["open.raw", "no solid voxels", "lateral"]);
}

/// `poresph compare` passes its direct-solve settings to the lattice Boltzmann checks: a
/// negative tolerance (accepted as a value, not taken for a flag) or no steps are refused,
/// naming the file; so is an unknown network model.
#[test]
fn compare_refuses_bad_direct_solve_settings() {
    let dir = tempfile::tempdir().unwrap();
    let channel = common::write_sample(dir.path(), "channel", [3, 3, 6], Some(1e-6), |z, y, _| z == 1 && y == 1);
    fails(
        &["compare", s(&channel), "--axis", "x", "--models", "network,lbm", "--tolerance", "-1"],
        &["channel.raw", "tolerance must be finite and > 0, got -1"],
    );
    fails(
        &["compare", s(&channel), "--axis", "x", "--models", "lbm", "--max-steps", "0"],
        &["channel.raw", "max_steps"],
    );
    fails(
        &["compare", s(&channel), "--conductance", "poiseuille"],
        &["--conductance", "unknown conductance model 'poiseuille'"],
    );
    let solid = common::write_sample(dir.path(), "solid", [3, 3, 6], Some(1e-6), |_, _, _| false);
    fails(&["compare", s(&solid)], &["solid.raw"]);
}

/// Regression: a Deriche α so small that the filter is wider than the image left no gradient
/// maximum, which was reported as "image is constant (every voxel = 0)" for an image that is not.
#[test]
fn deriche_filter_wider_than_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ramp.raw");
    let g = Grid::from_fn(Dims::new(8, 10, 12).unwrap(), |z, y, x| ((x * 37 + y * 11 + z * 5) % 256) as u8);
    write_raw(&p, &Samples::U8(g)).unwrap();
    write_sidecar(&p, &Sidecar { dims: Some([8, 10, 12]), ..Default::default() }).unwrap();
    let out = dir.path().join("o.tif");
    fails(
        &["segment", s(&p), "-o", s(&out), "--edges", "--alpha", "0.01"],
        &["ramp.raw", "α = 0.01", "no local maximum", "raise --alpha"],
    );
    // Too small for the 3-voxel edge test at any α: said so, not "invalid parameter".
    let two = dir.path().join("two.raw");
    std::fs::write(&two, [0u8, 255]).unwrap();
    write_sidecar(&two, &Sidecar { dims: Some([1, 1, 2]), ..Default::default() }).unwrap();
    fails(
        &["segment", s(&two), "-o", s(&out), "--edges", "--alpha", "10"],
        &["two.raw", "no local maximum", "1x1x2", "larger image"],
    );
}

/// Regression: `--threads 100000` spent minutes starting the pool (4000 took 27 s).
#[test]
fn absurd_thread_count() {
    fails(&["--threads", "100000", "info", "/nonexistent.raw"], &["--threads must be between 1 and 1024, got 100000"]);
}

/// A TIFF header that claims a 10⁴ × 10⁴ page over 16 bytes of data is refused as truncated
/// at once: the volume buffer is reserved, not written, before decoding (zero-filling it first
/// would touch 10 GB).
#[test]
fn tiff_header_claiming_a_huge_page() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("claims.tif");
    handmade_tiff(
        &p,
        &[(256, 100_000), (257, 100_000), (258, 8), (259, 1), (262, 1), (277, 1), (278, 100_000)],
        &[1; 16],
    );
    read_fails(&p, &ReadOptions::default(), &["claims.tif", "truncated"]);
}

/// Regression: `generate -o sample.tif` wrote raw bytes under a TIFF name, which every other
/// subcommand then refused as a corrupt TIFF.
#[test]
fn generate_output_must_be_raw() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("duct.tif");
    fails(
        &["generate", "duct", "--dims", "8,8,8", "--side", "4", "-o", s(&out)],
        &["duct.tif", "must end in .raw, .raw.gz"],
    );
    assert!(!out.exists());
}

/// Regression: `sph bench couette --solid-fraction nan` ignored the flag and ran the whole
/// benchmark (half a minute).
#[test]
fn bench_solid_fraction_needs_an_array_case() {
    fails(&["sph", "bench", "couette", "--solid-fraction", "nan"], &["--solid-fraction", "array cases", "couette"]);
}

/// `sph bench --peclet` is for the solute cases with a flow, and takes positive numbers.
#[test]
fn bench_peclet_needs_a_solute_flow_case() {
    fails(&["sph", "bench", "diffusion-gaussian", "--peclet", "5"], &["--peclet does not apply", "diffusion-gaussian"]);
    fails(&["sph", "bench", "couette", "--peclet", "5"], &["--peclet applies to the solute cases", "couette"]);
    fails(&["sph", "bench", "taylor-aris-tube", "--peclet", "10,-1"], &["--peclet must be positive", "-1"]);
}

/// Regression: a negative number after a flag was taken for another flag ("unexpected argument
/// '-1' found"), so `--viscosity -1` got no reason and a float CT's `--threshold -0.5` could
/// not be given at all.
#[test]
fn negative_numbers_reach_the_range_checks() {
    let dir = tempfile::tempdir().unwrap();
    let p = common::write_sample(dir.path(), "d", [2, 2, 2], Some(1e-6), |_, _, x| x > 0);
    fails(&["network", s(&p), "--viscosity", "-1"], &["--viscosity must be a positive value", "-1"]);
    fails(&["info", s(&p), "--voxel-size", "-2e-6"], &["--voxel-size must be a positive length", "-2e-6"]);
    fails(&["lbm", s(&p), "--tau", "-1"], &["d.raw", "tau must be in (0.5, 1000], got -1"]);
    let f = dir.path().join("signed.raw");
    let g = Grid::from_fn(Dims::new(2, 2, 4).unwrap(), |_, _, x| if x < 2 { -1.0f32 } else { 1.0 });
    write_raw(&f, &Samples::F32(g)).unwrap();
    write_sidecar(&f, &Sidecar { dims: Some([2, 2, 4]), dtype: Some("float32".into()), ..Default::default() }).unwrap();
    let out = dir.path().join("seg.tif");
    let run = Command::cargo_bin("poresph")
        .unwrap()
        .args(["segment", s(&f), "-o", s(&out), "--threshold", "-0.5"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(String::from_utf8_lossy(&run.stdout).contains("porosity     0.500000"));
}

/// Regression: a slice directory with one odd slice said "page 0 is 4x3 uint8 but page 0 is
/// 4x4 uint8", without naming the slice it was compared with.
#[test]
fn mismatched_slices_name_both_files() {
    let dir = tempfile::tempdir().unwrap();
    let opts = WriteOptions { compression: Compression::None, voxel_size_m: None };
    write_stack(&dir.path().join("s1.tif"), &Grid::filled(Dims::new(1, 4, 4).unwrap(), 0u8), &opts).unwrap();
    write_stack(&dir.path().join("s2.tif"), &Grid::filled(Dims::new(1, 3, 4).unwrap(), 0u8), &opts).unwrap();
    read_fails(dir.path(), &ReadOptions::default(), &["s2.tif", "4x3 uint8", "page 0 of", "s1.tif", "4x4 uint8"]);
}

/// Regression: `--voxel-size 1e300` and `1e-300` passed the positivity check and ended in
/// solver errors that did not say why ("non-finite pressures", "pore 0 has no conductance"),
/// and `2.25` (µm typed without the unit) was taken as 2.25 m.
#[test]
fn implausible_voxel_sizes() {
    let dir = tempfile::tempdir().unwrap();
    let p = common::write_sample(dir.path(), "vox", [2, 2, 4], Some(1e-6), |_, y, _| y == 0);
    for v in ["1e300", "1e-300", "2.25"] {
        fails(
            &["network", s(&p), "--voxel-size", v],
            &["--voxel-size must be a positive length in metres, from 1e-12 to 1e0 m"],
        );
    }
    let q = common::write_sample(dir.path(), "microns", [2, 2, 4], Some(2.25), |_, y, _| y == 0);
    fails(
        &["network", s(&q)],
        &["microns.raw", "voxel_size_m in", "microns.json", "is 2.25e0 m", "from 1e-12 to 1e0 m"],
    );
}

/// Regression: an image one voxel long along the flow axis (too short a periodic box for the
/// kernel) was refused with the solver's problem printed twice ("invalid SPH config field
/// `domain`: … shorter than two kernel supports …: `domain`: … shorter than …"), the inner
/// error being both in the message and its `source`.
#[test]
fn a_box_too_short_for_the_kernel_is_named_once() {
    let dir = tempfile::tempdir().unwrap();
    let p = common::duct_2x2(dir.path(), 1);
    let out = Command::cargo_bin("poresph").unwrap().args(["sph", "image", s(&p), "--axis", "x"]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    fails(&["sph", "image", s(&p), "--axis", "x"], &["duct.raw", "invalid SPH config field `domain`"]);
    assert_eq!(err.matches("shorter than two kernel supports").count(), 1, "{err}");
}

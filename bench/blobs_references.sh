#!/usr/bin/env bash
# Benchmark (not a test): the pore network and PoreSpy SNOW2 + OpenPNM against the direct solve on
# crops of generated Gaussian-blob samples (`poresph generate blobs --porosity 0.3 --seed 1`,
# voxel 1e-6 m): [40:88]³ of the 128³ sample (feature size σ = 3.2 voxels) and [96:160]³ of the
# 256³ sample (σ = 6.4 voxels). The direct solve has isobaric flow faces (`--inlet mirror`, the
# network's face condition) and mirror lateral faces, one JSON per crop, axis and lattice level
# (`compare --models network,lbm --refine N`, with the per-conduit CSV for
# bench/conduit_diagnosis.py).
# Usage: bench/blobs_references.sh OUT_DIR [LEVELS] [AXES]   (default LEVELS "1", AXES "x y z";
#   needs `cargo build --release`; PYTHON overrides ~/venv-pnm/bin/python, REF ref_pnm.py).
# Cost on 2 loaded cores, one thread: level 1 30–130 s per crop-axis, level 2 15–35 min.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$1
levels=${2:-1}
axes=${3:-x y z}
mkdir -p "$out"
bin="$here/target/release/poresph"
py=${PYTHON:-$HOME/venv-pnm/bin/python}
ref=${REF:-$here/../shared/reference/ref_pnm.py}
for n in 128 256; do
  [ -f "$out/blobs$n.raw" ] || "$bin" -q generate blobs --dims $n,$n,$n --porosity 0.3 --seed 1 -o "$out/blobs$n.raw"
done
python3 "$here/bench/crop_cube.py" "$out/blobs128.raw" 128 40 48 "$out/b128c48" 1e-6 \
  "[40:88]^3 of generate blobs --dims 128,128,128 --porosity 0.3 --seed 1"
python3 "$here/bench/crop_cube.py" "$out/blobs256.raw" 256 96 64 "$out/b256c64" 1e-6 \
  "[96:160]^3 of generate blobs --dims 256,256,256 --porosity 0.3 --seed 1"
for s in b128c48 b256c64; do
  "$bin" -q network "$out/$s.raw" --axis all --json "$out/network_$s.json" > /dev/null
  if [ -x "$py" ] && [ -f "$ref" ]; then
    "$py" "$ref" "$out/$s.raw" --axes x,y,z --quiet --out "$out/openpnm_$s.json" > /dev/null 2>&1 || true
  fi
  for n in $levels; do
    for a in $axes; do
      "$bin" -q --threads 1 compare "$out/$s.raw" --models network,lbm --axis "$a" --refine "$n" --tolerance 1e-5 \
        --json "$out/cmp_${s}_${a}_$n.json" --csv "$out/cmp_${s}_$n" > /dev/null
    done
  done
done

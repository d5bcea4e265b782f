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
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
def crop(src, n_src, z0, n, dst, note):
    data = open(f"{out}/{src}.raw", "rb").read()
    vol = bytearray()
    for z in range(z0, z0 + n):
        for y in range(z0, z0 + n):
            i = (z * n_src + y) * n_src + z0
            vol += data[i:i + n]
    open(f"{out}/{dst}.raw", "wb").write(vol)
    json.dump({"dims": [n, n, n], "dtype": "uint8", "voxel_size_m": 1e-6, "pore_value": 1, "crop": note},
              open(f"{out}/{dst}.json", "w"))
crop("blobs128", 128, 40, 48, "b128c48", "[40:88]^3 of generate blobs --dims 128,128,128 --porosity 0.3 --seed 1")
crop("blobs256", 256, 96, 64, "b256c64", "[96:160]^3 of generate blobs --dims 256,256,256 --porosity 0.3 --seed 1")
PY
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

#!/usr/bin/env bash
# Benchmark (not a test): where a pore network can be trusted on simple-cubic sphere arrays.
# For each solid fraction c, `poresph generate spheres` writes 3³ cells of 24 voxels (spheres
# at the cell centres: the image faces cut through pore bodies and windows), and the same
# volume rolled by half a cell on every axis (faces through sphere centres). Both go through
# `poresph network` (every conductance model) and, when its venv exists, PoreSpy SNOW2 +
# OpenPNM (../shared/reference/ref_pnm.py, its default geometry). Errors are against Zick &
# Homsy (Sangani & Acrivos series up to c = 0.3, the ZH table above) at the *voxelised* c,
# taken from a second `poresph generate` at that c, so voxelising the spheres is not counted
# as model error (as in network/tests/sphere_arrays.rs).
# Usage: bench/sc_sweep.sh OUT_DIR [C ...]   (default C: 0.027 0.064 0.125 0.216 0.343 0.45;
#   needs `cargo build --release`; PYTHON overrides /work/venv-pnm/bin/python, REF ref_pnm.py).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$1; shift
fractions=${*:-0.027 0.064 0.125 0.216 0.343 0.45}
mkdir -p "$out"
bin="$here/target/release/poresph"
py=${PYTHON:-/work/venv-pnm/bin/python}
ref=${REF:-$here/../shared/reference/ref_pnm.py}
models="voxel-stokes-layers voxel-stokes-floor voxel-stokes hagen-poiseuille shape-factor"
for c in $fractions; do
  "$bin" -q generate spheres --solid-fraction "$c" --cells 3 --cell-voxels 24 --voxel-size 1e-5 -o "$out/sc_$c.raw"
  # Roll by 12 voxels along z, y and x (C order [z, y, x], x fastest): faces through sphere centres.
  python3 - "$out/sc_$c.raw" "$out/scc_$c.raw" <<'PY'
import sys
n, s = 72, 12
src = open(sys.argv[1], "rb").read()
dst = bytearray(len(src))
for z in range(n):
    for y in range(n):
        row = ((z + s) % n * n + (y + s) % n) * n
        line = src[row:row + n]
        dst[(z * n + y) * n:(z * n + y + 1) * n] = line[s:] + line[:s]
open(sys.argv[2], "wb").write(bytes(dst))
PY
  cp "$out/sc_$c.json" "$out/scc_$c.json"
  for geo in sc scc; do
    for m in $models; do
      "$bin" -q network "$out/${geo}_$c.raw" --axis x --conductance "$m" --json "$out/${geo}_$c.$m.json" > /dev/null
    done
    if [ -x "$py" ] && [ -f "$ref" ]; then
      /usr/bin/time -f "%e" -o "$out/${geo}_$c.openpnm.time" "$py" "$ref" "$out/${geo}_$c.raw" --axes x --out "$out/${geo}_$c.openpnm.json" > /dev/null 2>&1 || true
    fi
  done
  # Zick & Homsy at the voxelised solid fraction (one cell is enough for the sidecar's k).
  cv=$(python3 -c "import json; print(repr(1.0 - json.load(open('$out/sc_$c.json'))['porosity']))")
  "$bin" -q generate spheres --solid-fraction "$cv" --cells 1 --cell-voxels 24 --voxel-size 1e-5 -o "$out/ref_$c.raw"
done
python3 - "$out" $models -- $fractions <<'PY'
import json, os, sys
args = sys.argv[2:]
models, fractions = args[:args.index("--")], args[args.index("--") + 1:]
out = sys.argv[1]
def load(p):
    return json.load(open(p)) if os.path.exists(p) else None
def err(k, ref):
    return f"{100.0 * (k / ref - 1.0):+.1f} %" if k is not None else "—"
print("| image faces cut through | c (voxelised) | Zick & Homsy k/L² | " + " | ".join(f"poresph {m}" for m in models) + " | OpenPNM (pyramids_and_cuboids) |")
print("|---|---|---|" + "---|" * (len(models) + 1))
for geo, where in (("sc", "pore bodies"), ("scc", "sphere centres")):
    for c in fractions:
        ref = load(f"{out}/ref_{c}.json")
        k_ref = ref["analytic"]["per_axis_m2"]["x"]
        l2 = (24 * 1e-5) ** 2
        cv = 1.0 - load(f"{out}/sc_{c}.json")["porosity"]
        ours = [load(f"{out}/{geo}_{c}.{m}.json")["permeability"]["x"]["m2"] for m in models]
        pnm = load(f"{out}/{geo}_{c}.openpnm.json")
        k_pnm = pnm["permeability"]["x"]["k_m2"] if pnm else None
        print(f"| {where} | {c} ({cv:.4f}) | {k_ref / l2:.5f} | " + " | ".join(err(k, k_ref) for k in ours) + f" | {err(k_pnm, k_ref)} |")
PY

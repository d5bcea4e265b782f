#!/usr/bin/env bash
# Benchmark (not a test): the pore network on square arrays of parallel cylinders, flow along
# the cylinders (parallel, Sparrow & Loeffler) and across them (transverse, Sangani & Acrivos
# 1982 Table 1), against the tables at the *voxelised* solid fraction (taken from a second
# `poresph generate` at that fraction, as bench/sc_sweep.sh does for spheres), against the
# direct solve of the same voxels (`poresph lbm --buffer 0`: one period of the infinite array)
# and, across, against the lubrication bound of the same voxels: the sum over the slices
# normal to x of their exact parallel-flow resistance (each slice is a set of slits between
# cylinder voxels, h³/12 per unit depth; a slit cut by an image face is half of one twice as
# wide), a rigorous upper bound on the Stokes k.
# Geometry: 2 × 2 cells of 32 voxels, cylinders along z, 16 voxels long (the z faces are
# mirror planes). Prints one Markdown row per fraction and direction (default model), and the
# other models' errors against the direct solve.
# Usage: bench/cylinder_sweep.sh OUT_DIR [C ...]   (default C: 0.1 0.2 0.3 0.4 0.5 0.6;
#   needs `cargo build --release`; about 3 min, most of it the direct solves).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$1; shift
fractions=${*:-0.1 0.2 0.3 0.4 0.5 0.6}
mkdir -p "$out"
bin="$here/target/release/poresph"
models="voxel-stokes-layers voxel-stokes-floor voxel-stokes hagen-poiseuille shape-factor"
geometry="--cells 2 --cell-voxels 32 --length 16 --axis z --voxel-size 1e-6"
echo "| c (voxelised) | porosity | flow | table k (voxel²) | direct solve | network | network vs direct | lubrication bound | voxel-stokes, hagen-poiseuille, shape-factor vs direct |"
echo "|---|---|---|---|---|---|---|---|---|"
for c in $fractions; do
  "$bin" -q generate cylinders --solid-fraction "$c" $geometry -o "$out/cyl_$c.raw" > /dev/null
  for m in $models; do
    "$bin" -q network "$out/cyl_$c.raw" --axis x,z --conductance "$m" --json "$out/cyl_$c.$m.json" > /dev/null
  done
  "$bin" -q lbm "$out/cyl_$c.raw" --axis x,z --buffer 0 --json "$out/lbm_$c.json" > /dev/null
  cv=$(python3 -c "import json; print(1 - json.load(open('$out/cyl_$c.voxel-stokes-floor.json'))['image']['porosity'])")
  "$bin" -q generate cylinders --solid-fraction "$cv" $geometry -o "$out/ref_$c.raw" > /dev/null
  python3 - "$out" "$c" $models <<'PY'
import json, sys
out, c, models = sys.argv[1], sys.argv[2], sys.argv[3:]
nz, ny, nx = json.load(open(f"{out}/cyl_{c}.json"))["dims"]
raw = open(f"{out}/cyl_{c}.raw", "rb").read()  # z-invariant: the z = 0 plane is the geometry


def lubrication_bound():
    resistance = 0.0
    for x in range(nx):
        s, y, unbounded = 0.0, 0, False
        while y < ny:
            if raw[y * nx + x] != 1:
                y += 1
                continue
            y0 = y
            while y < ny and raw[y * nx + x] == 1:
                y += 1
            h, low, high = y - y0, y0 == 0, y == ny
            if low and high:
                unbounded = True
            elif low or high:
                s += (2 * h) ** 3 / 12 / 2
            else:
                s += h ** 3 / 12
        if not unbounded:
            resistance += 1 / s
    return nx / (resistance * ny)


k = lambda f, axis: json.load(open(f))["permeability"][axis]["m2"] / 1e-12
table = json.load(open(f"{out}/ref_{c}.json"))["analytic"]["per_axis_m2"]
porosity = json.load(open(f"{out}/cyl_{c}.{models[0]}.json"))["image"]["porosity"]
for axis, flow in (("z", "along"), ("x", "across")):
    t, direct = table[axis] / 1e-12, k(f"{out}/lbm_{c}.json", axis)
    net = {m: k(f"{out}/cyl_{c}.{m}.json", axis) for m in models}
    pct = lambda v: f"{100 * (v / direct - 1):+.1f} %"
    bound = f"{lubrication_bound():.4g} ({pct(lubrication_bound())})" if axis == "x" else "the direct value (exact slices)"
    others = ", ".join(pct(net[m]) for m in models[1:])
    print(f"| {c} ({1 - porosity:.4f}) | {porosity:.3f} | {flow} | {t:.4g} | {direct:.4g} ({100 * (direct / t - 1):+.1f} %) | {net[models[0]]:.4g} | **{pct(net[models[0]])}** | {bound} | {others} |")
PY
done

#!/usr/bin/env bash
# Benchmark (not a test): the pore network on one straight tube at an angle θ to the voxel axes.
# The tube (radius R = 6 voxels, axis through the box centre along (cos θ, sin θ, 0), tan θ =
# SLOPE) runs from the x− face to the x+ face of a box 40 voxels long; flow along x. Anchor: the
# smooth tube, k = π R⁴ cos θ / (8 A_box) (the drop along the tube is cos θ per unit length
# along x); the staircase tube along an axis (SLOPE 0) shows the voxelisation's own offset.
# Prints one Markdown row per slope: network / smooth tube for three conduit models.
# Usage: bench/oblique_tube.sh OUT_DIR [SLOPE ...]   (default 0 0.25 0.5 0.75 1; needs
#   `cargo build --release`; seconds).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$1; shift
slopes=${*:-0 0.25 0.5 0.75 1}
mkdir -p "$out"
bin="$here/target/release/poresph"
models="voxel-stokes-layers voxel-stokes-floor voxel-stokes"
echo "| tan θ | cos θ | smooth tube k (voxel²) | $(echo $models | sed 's/ / | /g') (network / smooth) |"
echo "|---|---|---|---|---|---|"
for s in $slopes; do
  k=$(python3 - "$out/tube_$s" "$s" <<'PY'
import json, math, sys
stem, slope, r, nx = sys.argv[1], float(sys.argv[2]), 6.0, 40
ny, nz = math.ceil(nx * slope + 2 * r + 6), math.ceil(2 * r + 6)
n = math.hypot(1.0, slope)
d = (1 / n, slope / n, 0.0)
c = (nx / 2 - 0.5, ny / 2 - 0.5, nz / 2 - 0.5 + 0.3)
vol = bytearray()
for z in range(nz):
    for y in range(ny):
        for x in range(nx):
            p = (x - c[0], y - c[1], z - c[2])
            t = sum(a * b for a, b in zip(p, d))
            vol.append(1 if sum((a - t * b) ** 2 for a, b in zip(p, d)) < r * r else 0)
open(stem + ".raw", "wb").write(vol)
json.dump({"dims": [nz, ny, nx], "dtype": "uint8", "voxel_size_m": 1.0, "pore_value": 1}, open(stem + ".json", "w"))
print(math.pi * r ** 4 * d[0] / 8 / (ny * nz), d[0])
PY
)
  set -- $k
  row="| $s | $(printf '%.3f' "$2") | $(printf '%.4f' "$1") |"
  for m in $models; do
    "$bin" -q network "$out/tube_$s.raw" --axis x --conductance "$m" --json "$out/tube_$s.$m.json" > /dev/null
    row="$row $(python3 -c "import json,sys; print(f\"{json.load(open(sys.argv[1]))['permeability']['x']['m2'] / float(sys.argv[2]):.3f}\")" "$out/tube_$s.$m.json" "$1") |"
  done
  echo "$row"
done

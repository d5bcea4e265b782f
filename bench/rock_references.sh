#!/usr/bin/env bash
# Benchmark (not a test): converged direct-solve references on real rock and a bead pack, with
# the pore network and PoreSpy SNOW2 + OpenPNM on the same crops.
# Crops: Ketton [104:152]³ of datasets/ketton_mosser (voxel 1e-5 m assumed), Leopard [0:50]³ of
# datasets/leopard_drp317 (2.25 µm), and the shipped Finney crop datasets/finney_pack/finney_40.raw.
# The direct solve has isobaric flow faces (`--inlet mirror`, the network's face condition) and
# mirror lateral faces; each lattice level is one run with its own JSON (levels written as they
# finish, so a study cut short keeps what it has).
# Usage: bench/rock_references.sh OUT_DIR [LEVELS] [AXES]   (default LEVELS "1 2 3", AXES "x y z";
#   needs `cargo build --release`; PYTHON overrides ~/venv-pnm/bin/python, REF ref_pnm.py).
# Cost: level N costs about N⁵ times level 1 (N³ nodes, ~N² steps); on 2 idle cores level 1 of all
# nine crop-axes takes ~3 min, level 2 ~1 h, level 3 many hours. Run it niced, in the background.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$1
levels=${2:-1 2 3}
axes=${3:-x y z}
mkdir -p "$out"
bin="$here/target/release/poresph"
py=${PYTHON:-$HOME/venv-pnm/bin/python}
ref=${REF:-$here/../shared/reference/ref_pnm.py}
gzip -dc "$here/datasets/ketton_mosser/ketton_256.raw.gz" > "$out/ketton_256.raw"
python3 "$here/bench/crop_cube.py" "$out/ketton_256.raw" 256 104 48 "$out/ketton48" 1e-5 \
  "[104:152]^3 of ketton_256, voxel assumed 1e-5 m"
python3 "$here/bench/crop_cube.py" "$here/datasets/leopard_drp317/leopard_100.raw" 100 0 50 "$out/leopard50" 2.25e-6 \
  "[0:50]^3 of leopard_100"
cp "$here/datasets/finney_pack/finney_40.raw" "$out/finney40.raw"
cp "$here/datasets/finney_pack/finney_40.json" "$out/finney40.json"
for s in ketton48 leopard50 finney40; do
  "$bin" -q network "$out/$s.raw" --axis all --json "$out/network_$s.json" > /dev/null
  if [ -x "$py" ] && [ -f "$ref" ]; then
    "$py" "$ref" "$out/$s.raw" --axes x,y,z --quiet --out "$out/openpnm_$s.json" > /dev/null 2>&1 || true
  fi
done
for n in $levels; do
  for s in ketton48 finney40 leopard50; do
    for a in $axes; do
      "$bin" -q --threads 2 lbm "$out/$s.raw" --axis "$a" --inlet mirror --refine "$n" --stop aitken \
        --tolerance 1e-5 --json "$out/lbm_${s}_${a}_$n.json" > /dev/null
    done
  done
done
python3 - "$out" $levels <<'PY'
import json, os, sys
out, levels = sys.argv[1], [int(n) for n in sys.argv[2:]]
def load(p):
    return json.load(open(p)) if os.path.exists(p) else None
print("| crop | axis | " + " | ".join(f"direct, {n} node(s)/voxel (mD)" for n in levels) + " | network (mD) | SNOW2 + OpenPNM (mD) |")
print("|---|---|" + "---|" * (len(levels) + 2))
for s in ("ketton48", "leopard50", "finney40"):
    net, pnm = load(f"{out}/network_{s}.json"), load(f"{out}/openpnm_{s}.json")
    for a in "xyz":
        ks = []
        for n in levels:
            r = load(f"{out}/lbm_{s}_{a}_{n}.json")
            ks.append(f"{r['permeability'][a]['mD']:.1f}" if r else "—")
        k_net = f"{net['permeability'][a]['mD']:.1f}" if net else "—"
        k_pnm = f"{pnm['permeability'][a]['k_mD']:.1f}" if pnm else "—"
        print(f"| {s} | {a} | " + " | ".join(ks) + f" | {k_net} | {k_pnm} |")
PY

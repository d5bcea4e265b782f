#!/usr/bin/env bash
# Benchmark (not a test): pore-network permeability (`poresph network`, and PoreSpy SNOW2 +
# OpenPNM via ../shared/reference/ref_pnm.py when its venv exists) against the direct lattice
# Boltzmann Stokes solve (`poresph lbm`) on the same raw files; prints one Markdown row per
# sample and axis with each network's error against the lattice Boltzmann k and the wall times.
# Usage: bench/network_vs_lbm.sh OUT_DIR SAMPLE.raw [SAMPLE.raw ...]
#   (needs `cargo build --release`; PYTHON overrides /work/venv-pnm/bin/python, REF the
#   ref_pnm.py path; LBM_ARGS adds flags to `poresph lbm`, default "--tolerance 1e-5").
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$1; shift
mkdir -p "$out"
bin="$here/target/release/poresph"
py=${PYTHON:-/work/venv-pnm/bin/python}
ref=${REF:-$here/../shared/reference/ref_pnm.py}
lbm_args=${LBM_ARGS:---tolerance 1e-5}
for img in "$@"; do
  name=$(basename "$img" .raw)
  /usr/bin/time -f "%e" -o "$out/$name.network.time" "$bin" -q network "$img" --axis all --json "$out/$name.network.json" > /dev/null
  # shellcheck disable=SC2086
  /usr/bin/time -f "%e" -o "$out/$name.lbm.time" "$bin" -q lbm "$img" --axis all $lbm_args --json "$out/$name.lbm.json" > /dev/null
  if [ -x "$py" ] && [ -f "$ref" ]; then
    /usr/bin/time -f "%e" -o "$out/$name.openpnm.time" "$py" "$ref" "$img" --out "$out/$name.openpnm.json" > /dev/null 2>&1 || true
  fi
done
python3 - "$out" "$@" <<'PY'
import json, os, sys
out, samples = sys.argv[1], sys.argv[2:]
def load(p):
    return json.load(open(p)) if os.path.exists(p) else None
def secs(p):
    return float(open(p).read().split()[-1]) if os.path.exists(p) else float("nan")
print("| sample | axis | lattice Boltzmann (mD) | poresph network (mD) | error | OpenPNM (mD) | error | wall s: LBM / network / OpenPNM |")
print("|---|---|---|---|---|---|---|---|")
for img in samples:
    n = os.path.basename(img)[:-4]
    lbm, net, pnm = (load(f"{out}/{n}.{t}.json") for t in ("lbm", "network", "openpnm"))
    times = " / ".join(f"{secs(f'{out}/{n}.{t}.time'):.1f}" for t in ("lbm", "network", "openpnm"))
    for ax in "xyz":
        k = lbm["permeability"][ax]["mD"]
        ours = net["permeability"][ax]["mD"]
        theirs = pnm["permeability"][ax]["k_mD"] if pnm else float("nan")
        err = lambda v: f"{100 * (v / k - 1):+.0f} %" if k > 0 else "n/a"
        print(f"| {n} | {ax} | {k:.4g} | {ours:.4g} | {err(ours)} | {theirs:.4g} | {err(theirs)} | {times} |")
PY

#!/usr/bin/env bash
# Benchmark (not a test): `poresph pores` (both phases labeled and classified, JSON to a file)
# against scipy.ndimage.label and cc3d (pore phase), 26-connectivity, on a 512³ Gaussian-blob
# sample (φ = 0.3). Each tool runs ROUNDS times, alternating, under /usr/bin/time -v; prints wall
# time and peak RSS per run and the medians.
# Usage: bench/pores_vs_python.sh [SAMPLE_DIR] [ROUNDS]   (needs `cargo build --release` and the
# venv described in bench/label_python.py; PYTHON overrides the interpreter.)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-/tmp/poresph-bench}
rounds=${2:-3}
py=${PYTHON:-/work/venv-label/bin/python}
bin="$here/target/release/poresph"
img="$dir/blobs512.raw"
mkdir -p "$dir"
if [ ! -f "$img" ]; then
  "$bin" --quiet generate blobs --dims 512,512,512 --porosity 0.3 --seed 1 -o "$img"
fi
declare -A wall rss
run() { # name, command...
  local name=$1; shift
  local log; log=$(mktemp)
  /usr/bin/time -v "$@" >"$log.out" 2>"$log"
  local w r
  w=$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,a,":"); s=0; for(i=1;i<=n;i++) s=s*60+a[i]; print s}' "$log")
  r=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2/1024}' "$log")
  printf '%-14s wall %7.2f s   peak RSS %6d MiB   %s\n' "$name" "$w" "$r" "$(grep -m1 -E '^  all |: [0-9]+ components' "$log.out" | tr -s ' ' | cut -c1-60)"
  wall[$name]+="$w "; rss[$name]+="$r "
  rm -f "$log" "$log.out"
}
for i in $(seq "$rounds"); do
  run poresph "$bin" --quiet pores "$img" --json "$dir/pores.json"
  run scipy "$py" "$here/bench/label_python.py" "$img" scipy
  run cc3d "$py" "$here/bench/label_python.py" "$img" cc3d
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "medians over $rounds runs:"
for name in poresph scipy cc3d; do
  printf '  %-10s wall %6.2f s   peak RSS %6s MiB\n' "$name" "$(echo "${wall[$name]}" | median)" "$(echo "${rss[$name]}" | median)"
done

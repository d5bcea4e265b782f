#!/usr/bin/env bash
# Benchmark (not a test): `poresph network --axis all` against PoreSpy SNOW2 + OpenPNM
# (`../shared/reference/ref_pnm.py`, three axes) on a Gaussian-blob sample (φ = 0.3, seed 1),
# interleaved: each round runs the reference once, then poresph three times, all under
# /usr/bin/time. Prints wall time, CPU time (user + system) and peak RSS per run, then the
# medians and the ratios reference / poresph. Then one poresph run on 512³ (wall, RSS).
# Usage: bench/network_speed.sh [SAMPLE_DIR] [ROUNDS]
#   needs `cargo build --release` and the venv of ../shared/reference/README.md
#   (PYTHON overrides its interpreter, REF the script's path).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-/tmp/poresph-bench}
rounds=${2:-3}
py=${PYTHON:-$HOME/venv-pnm/bin/python}
ref=${REF:-$here/../shared/reference/ref_pnm.py}
bin="$here/target/release/poresph"
mkdir -p "$dir"
for n in 256 512; do
  [ -f "$dir/blobs$n.raw" ] || "$bin" --quiet generate blobs --dims $n,$n,$n --porosity 0.3 --seed 1 -o "$dir/blobs$n.raw"
done
declare -A wall cpu rss
run() { # name, command...
  local name=$1; shift
  local t; t=$(mktemp)
  if ! /usr/bin/time -f '%e %U %S %M' -o "$t" "$@" >/dev/null 2>"$t.err"; then
    echo "$name failed:" >&2; tail -5 "$t.err" >&2; exit 1
  fi
  rm -f "$t.err"
  read -r w u s m <"$t"; rm -f "$t"
  local c; c=$(echo "$u + $s" | bc -l)
  printf '%-8s wall %7.2f s   CPU %7.2f s   peak RSS %6d MB   load %s\n' "$name" "$w" "$c" $((m / 1000)) \
    "$(cut -d' ' -f1 /proc/loadavg)"
  wall[$name]+="$w "; cpu[$name]+="$c "; rss[$name]+="$((m / 1000)) "
}
median() { tr ' ' '\n' <<<"$1" | grep . | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
cd "$dir"
for ((r = 1; r <= rounds; r++)); do
  run snow2 "$py" "$ref" blobs256.raw --axes x,y,z --quiet --out ref256.json
  for _ in 1 2 3; do run poresph "$bin" -q network blobs256.raw --axis all --json net256.json; done
done
for k in snow2 poresph; do
  printf '%-8s median wall %7.2f s   CPU %7.2f s   RSS %6.0f MB\n' "$k" "$(median "${wall[$k]}")" \
    "$(median "${cpu[$k]}")" "$(median "${rss[$k]}")"
done
printf 'ratio snow2/poresph: wall %.1fx  CPU %.1fx  memory %.2fx\n' \
  "$(echo "$(median "${wall[snow2]}") / $(median "${wall[poresph]}")" | bc -l)" \
  "$(echo "$(median "${cpu[snow2]}") / $(median "${cpu[poresph]}")" | bc -l)" \
  "$(echo "$(median "${rss[poresph]}") / $(median "${rss[snow2]}")" | bc -l)"
run p512 "$bin" -q network blobs512.raw --axis all --json net512.json

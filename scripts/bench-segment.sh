#!/usr/bin/env bash
# End-to-end timing of `hepatica-cli segment` (reading and writing included)
# on the 512x512x200 phantom (0.7 x 0.7 x 1.5 mm) of the issue's performance
# target, then its accuracy with `hepatica-cli evaluate`. Prints the wall
# time, peak memory and per-stage times of each run and the median of RUNS.
#   scripts/bench-segment.sh [BUILD_DIR=build-seg] [RUNS=3] [PRESET=best] [PARAMS.json]
# (PARAMS.json, optional, overrides preset keys, e.g. the first version:
#  {"voi": {"stride": 1}, "postProcessing": {"seedProtectionMM": -1}})
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build-seg}"
runs="${2:-3}"
preset="${3:-best}"
params=()
[[ -n "${4:-}" ]] && params=(--params "$4")
cli="$build/bin/hepatica-cli"
[[ -x "$cli" ]] || { echo "bench-segment: $cli not found (ninja -C $build hepatica_cli)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "preset $preset ${4:++ $4}; machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$cli" phantom --quiet --size 512,512,200 --spacing 0.7,0.7,1.5 --seed 1 --noise 20 \
  --output-ct "$work/ct.nrrd" --output-label "$work/ref.seg.nrrd" --seeds-out "$work/seeds.mrk.json"

times=()
for i in $(seq 1 "$runs"); do
  start=$(date +%s.%N)
  "$cli" segment --quiet --preset "$preset" "${params[@]}" --ct "$work/ct.nrrd" --seeds "$work/seeds.mrk.json" \
    --output "$work/liver.seg.nrrd" --surface "$work/liver.vtp" --report "$work/report$i.json"
  end=$(date +%s.%N)
  t=$(echo "$end - $start" | bc -l)
  times+=("$t")
  python3 - "$work/report$i.json" "$t" "$i" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
stages = ", ".join(f"{s['stage']} {s['seconds']:.2f}" for s in r["timings"])
print(f"run {sys.argv[3]}: wall {float(sys.argv[2]):.2f} s, peak RSS {r['peakMemoryMB']:.0f} MB; {stages}")
PY
done
median=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
printf 'median wall time of %d runs: %.2f s (load average now %s)\n' "$runs" "$median" "$(cut -d' ' -f1-3 /proc/loadavg)"
"$cli" evaluate --reference "$work/ref.seg.nrrd" --segmentation "$work/liver.seg.nrrd"

#!/usr/bin/env bash
# End-to-end timing of `hepatica-cli segment` (reading and writing included)
# on the 512x512x200 phantom (0.7 x 0.7 x 1.5 mm) of the issue's performance
# target, then its accuracy with `hepatica-cli evaluate`. Prints the wall
# time, peak memory and per-stage times of each run and the median of RUNS.
#   scripts/bench-segment.sh [BUILD_DIR=build-seg] [RUNS=3] [PRESET=best] [PARAMS.json]
# (PARAMS.json, optional, overrides preset keys, e.g. the first version:
#  {"voi": {"stride": 1}, "postProcessing": {"seedProtectionMM": -1}})
# BUILD_DIR may list several builds separated by commas (e.g. a copy of the
# old bin/ + lib/ and the current build): their runs alternate on the same
# phantom, so the medians are taken at the same machine load. Each build runs
# with its own lib/ first on the library path.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
IFS=, read -r -a builds <<<"${1:-$here/build-seg}"
runs="${2:-3}"
preset="${3:-best}"
params=()
[[ -n "${4:-}" ]] && params=(--params "$4")
for b in "${builds[@]}"; do
  [[ -x "$b/bin/hepatica-cli" ]] || { echo "bench-segment: $b/bin/hepatica-cli not found (ninja -C $b hepatica_cli)" >&2; exit 2; }
done
cli() { LD_LIBRARY_PATH="$1/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$1/bin/hepatica-cli" "${@:2}"; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "preset $preset ${4:++ $4}; machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
cli "${builds[0]}" phantom --quiet --size 512,512,200 --spacing 0.7,0.7,1.5 --seed 1 --noise 20 \
  --output-ct "$work/ct.nrrd" --output-label "$work/ref.seg.nrrd" --seeds-out "$work/seeds.mrk.json"

declare -A times
for i in $(seq 1 "$runs"); do
  for k in "${!builds[@]}"; do
    b="${builds[$k]}"
    start=$(date +%s.%N)
    cli "$b" segment --quiet --preset "$preset" "${params[@]}" --ct "$work/ct.nrrd" --seeds "$work/seeds.mrk.json" \
      --output "$work/liver$k.seg.nrrd" --surface "$work/liver$k.vtp" --report "$work/report$k-$i.json"
    end=$(date +%s.%N)
    t=$(echo "$end - $start" | bc -l)
    times[$k]+="$t "
    python3 - "$work/report$k-$i.json" "$t" "$i" "$b" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
stages = ", ".join(f"{s['stage']} {s['seconds']:.2f}" for s in r["timings"])
print(f"{sys.argv[4]} run {sys.argv[3]}: wall {float(sys.argv[2]):.2f} s, peak RSS {r['peakMemoryMB']:.0f} MB; {stages}")
PY
  done
done
for k in "${!builds[@]}"; do
  median=$(printf '%s\n' ${times[$k]} | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  printf '%s: median wall time of %d runs: %.2f s\n' "${builds[$k]}" "$runs" "$median"
done
echo "load average now $(cut -d' ' -f1-3 /proc/loadavg)"
# Same labels = same header and same voxels once inflated (builds may
# compress differently).
same_labels() {
  python3 - "$1" "$2" <<'PY'
import gzip, sys
def load(p):
    head, _, data = open(p, "rb").read().partition(b"\n\n")
    return head, gzip.decompress(data) if b"encoding: gzip" in head else data
sys.exit(0 if load(sys.argv[1]) == load(sys.argv[2]) else 1)
PY
}
for k in "${!builds[@]}"; do
  if [[ $k -gt 0 ]] && same_labels "$work/liver0.seg.nrrd" "$work/liver$k.seg.nrrd"; then
    echo "${builds[$k]}: the same labels as ${builds[0]}"
    continue
  fi
  echo "${builds[$k]}:"
  cli "${builds[$k]}" evaluate --reference "$work/ref.seg.nrrd" --segmentation "$work/liver$k.seg.nrrd" 2>/dev/null
done

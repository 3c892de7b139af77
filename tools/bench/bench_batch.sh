#!/usr/bin/env bash
# Throughput of volray batch against one `volray render` process per image: an N-view orbit
# (default 100) of the CT's default scene at 512 x 512, --jobs 1 and --jobs 2, in one sitting.
#   tools/bench/bench_batch.sh [N]
set -euo pipefail
cd "$(dirname "$0")/../.."
n=${1:-100}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scene=data/scenes/cranium_ct.json
for jobs in 1 2; do
  start=$(date +%s.%N)
  ./build/volray batch --scene "$scene" --orbit "$n" -o "$tmp/j$jobs/{name}_{frame:03}.png" \
    --jobs "$jobs" --progress none data/cranium_ct.vti | tail -1 | sed "s/^/batch --jobs $jobs: /"
done
start=$(date +%s.%N)
for ((k = 0; k < n; k++)); do
  ./build/volray render "$scene" --azimuth "$(python3 -c "print(180 + 360 * $k / $n)")" \
    -o "$tmp/render_$k.png" >/dev/null
done
end=$(date +%s.%N)
python3 -c "t = $end - $start; print(f'{$n} render processes: {t:.1f} s ({$n / t:.2f} images/s)')"

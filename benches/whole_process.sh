#!/usr/bin/env bash
# Whole-process timings of stallfit on fixed inputs (issue 15): each command run N times
# (default 20), the median and the fastest wall time in milliseconds, beside /bin/true (the
# process floor, which here includes the two `date` calls around each run). Compare two builds by running it with STALLFIT=path/to/other/stallfit.
#   bash benches/whole_process.sh [N]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-20}
sf=${STALLFIT:-target/release/stallfit}
if [[ -z "${STALLFIT:-}" ]]; then
  cargo build --release --quiet
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A fixed time history of 100 000 rows (100 cycles, noise 0.01) for the reader.
"$sf" synth --alpha0-deg 9.8 --alphav-deg 9.9 --k 0.104 --layout time --semichord-m 0.305 \
  --speed-mps 12 --cycles 100 --samples-per-cycle 1000 --noise 0.01 --out "$work/t.csv"

time_ms() {
  local times=()
  for _ in $(seq "$n"); do
    local t0 t1
    t0=$(date +%s%N)
    "$@" > /dev/null 2>&1
    t1=$(date +%s%N)
    times+=($(( (t1 - t0) / 1000 )))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk -v name="$*" '
    { v[NR] = $1 }
    END { printf "%-80s median %8.2f ms  fastest %8.2f ms\n", substr(name, 1, 80), v[int((NR + 1) / 2)] / 1000, v[1] / 1000 }'
}

time_ms /bin/true
time_ms "$sf" --version
time_ms "$sf" model --alpha0-deg 10 --alphav-deg 10 --k 0.1
time_ms "$sf" flutter linear
time_ms "$sf" flutter lco --root-angle-deg 5 --max-amplitude-deg 12 --step-deg 0.1 --no-stability
time_ms "$sf" flutter boundary --family both --root-angles-deg 0:15:0.25 --no-stability
time_ms "$sf" harmonics "$work/t.csv"

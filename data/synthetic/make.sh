#!/usr/bin/env bash
# Regenerates the synthetic loops in this folder from fits/chen1993-table5.toml with
# `stallfit synth`. Run from the repository root: bash data/synthetic/make.sh
set -euo pipefail
sf="cargo run --release --quiet --"
out=data/synthetic
# The six Table 6 cases (thesis Appendix B) as phase histories: 4 cycles, 48 samples per cycle
# with phase jitter 0.3 of a step, Gaussian noise 0.005 on cl and cm, seed = case number.
i=0
while read -r a0 av k; do
  i=$((i + 1))
  $sf synth --alpha0-deg "$a0" --alphav-deg "$av" --k "$k" --cycles 4 --samples-per-cycle 48 \
    --jitter 0.3 --noise 0.005 --seed "$i" --out "$out/table6_case$i.csv" --force
done <<CASES
9.8 9.9 0.104
9.8 9.9 0.151
9.8 9.9 0.253
14.9 9.9 0.104
14.9 9.9 0.153
14.7 14.0 0.104
CASES
# Case 1 as an exact phase history (3 cycles, uniform: the FFT path).
$sf synth --alpha0-deg 9.8 --alphav-deg 9.9 --k 0.104 --cycles 3 --samples-per-cycle 64 \
  --out "$out/case1_phase_exact.csv" --force
# Case 6 as a time history: semi-chord 0.305 m, 12 m/s, 6 cycles, noise 0.01.
$sf synth --alpha0-deg 14.7 --alphav-deg 14.0 --k 0.104 --layout time --semichord-m 0.305 \
  --speed-mps 12 --cycles 6 --samples-per-cycle 100 --noise 0.01 --seed 6 \
  --out "$out/case6_time_noisy.csv" --force
# Case 2 as a traced loop: 80 unevenly spaced points, noise 0.005.
$sf synth --alpha0-deg 9.8 --alphav-deg 9.9 --k 0.151 --layout traced --samples-per-cycle 80 \
  --jitter 0.5 --noise 0.005 --seed 2 --out "$out/case2_traced.csv" --force

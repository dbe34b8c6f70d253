#!/usr/bin/env bash
# Regenerates the README figures in docs/figures/ (run from the repository root):
#   B=build/release docs/figures/make_figures.sh
# needs a build with the gustmc and beal_tradeoff targets (B), /usr/bin/python3 with numpy, h5py
# and matplotlib (.ci/setup.sh), ~3.8 GB of scratch space in W, and about 2 minutes on 2 cores.
set -euo pipefail
B=${B:-build/release}
W=${W:-/tmp/gustmc_figures}
PY=${PY:-/usr/bin/python3}
G=$B/gustmc
mkdir -p "$W"
common=(--set run.realizations=2000 --set run.length_ft=100000 --set run.threads=2
        --set output.fsync=false --force)
# von Karman, sos-rotation (the default method when these were drawn; sos-reinsch, the default
# now, makes the same process to 2e-6 A), K = 100 equal-power terms: MIL-F-8785C
# moderate (probability of exceedance 1e-3) at 5,000 ft, V = 500 ft/s, Dx = 4 ft, all six
# components and the example-747 loads model (all defaults of gustmc run)
$G run "${common[@]}" --set generator.method=sos-rotation -o "$W/vk.h5"
# Dryden with the exact discrete filter; p, q, r by their own filters (no tail arms needed)
$G run "${common[@]}" --set turbulence.model=dryden --set generator.method=dryden-exact \
       --set generator.rate_method=filter -o "$W/dryden.h5"
# von Karman SoS with only K = 16 terms, u and w: where the SoS tail leaves the Gaussian one
$G run "${common[@]}" --set generator.terms=16 '--set=run.components=["u","w"]' \
       --set loads.model=none -o "$W/vk_k16.h5"
# Welch segments of 16384 samples reach Omega = 2 pi / (16384 x 4 ft) = 9.6e-5 rad/ft < 1/L
for f in vk dryden vk_k16; do
  $G analyze "$W/$f.h5" --set analysis.welch_segment=16384 > "$W/$f.analysis.txt"
done
taskset -c 0 "$B/bench/beal_tradeoff" 15 5 > "$W/beal_tradeoff.txt"
cp "$W/beal_tradeoff.txt" docs/figures/beal_tradeoff.txt  # what fig2_4 was drawn from
# the numbers the figures show (bins inside the chi-square band, Monte Carlo / prediction ratios,
# the PSD method vs Monte Carlo for every loads output) go to plot_gustmc.txt beside them;
# --check-layout fails on a text outside its canvas or a legend over the data
"$PY" examples/plot_gustmc.py "$W/vk.h5" "$W/dryden.h5" "$W/vk_k16.h5" --out docs/figures \
      --beal-csv "$W/beal_tradeoff.txt" --exceedance-components u,w --check-layout |
  tee docs/figures/plot_gustmc.txt

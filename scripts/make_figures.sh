#!/bin/bash
# Regenerates every figure of the paper's Section 3 and Table 1 (PNG + CSV) into $OUT (default
# out/figures/), with the sweep binary from $SWEEP (default build/sweep).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
for s in fig2_mtf_speed.py fig3_bokeh_profiles.py fig5_psf_profiles.py table1.py; do
  echo "== $s"
  /usr/bin/python3 "$here/$s"
done

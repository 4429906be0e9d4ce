#!/usr/bin/env bash
# Segment-length convergence study on the paper baseline (55 kN, 1000 m, level 3),
# 60 s at dt = 2 ms: tension extremes and load heave range against segment length
# and rapier's substeps (line_solver = "rapier"), with the realistic AHC (wire taut) and with AHC off (slack and snap).
# usage: scripts/convergence.sh AHCSIM_BINARY > docs/convergence.md
set -euo pipefail
bin=$1
cd "$(dirname "$0")/.."
base=scenes/paper/table5-level3-55kN-1000m-ahc-on.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| AHC | segment (m) | segments | substeps | max tension (kN) | min tension (kN) | load heave (m) | wall time for 60 s (s) |"
echo "|---|---|---|---|---|---|---|---|"
for mode in realistic off; do
  for cfg in "40 8" "20 8" "10 8" "5 8" "20 32" "10 32" "5 32" "5 64"; do
    set -- $cfg
    [ "$mode" = off ] && [ "$2" != 8 ] && continue
    sed -e 's/^duration_s = 600.0/duration_s = 60.0/' \
        -e "s/^fine_length_m = 20.0/fine_length_m = $1.0/" \
        -e "s/^coarse_length_m = 20.0/coarse_length_m = $1.0/" \
        -e "s/^mode = \"ideal\"/mode = \"$mode\"/" \
        -e "s/^line_solver = \"generalized-alpha\".*/line_solver = \"rapier\"\nsubsteps = $2/" \
        -e "s#../../assets#$PWD/assets#" "$base" > "$tmp/s.toml"
    start=$(date +%s.%N)
    # A run that stops on numerical trouble still writes its (incomplete) summary.
    "$bin" run "$tmp/s.toml" --out "$tmp/run" > /dev/null 2>&1 || true
    end=$(date +%s.%N)
    python3 - "$tmp/run/summary.json" "$mode" "$1" "$2" "$start" "$end" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
q = s["quantities"]
t, l = q["rope_tension_n"], q["load_displacement_z_m"]
mode, seg, sub, a, b = sys.argv[2:7]
if s["status"] != "complete":
    print(f"| {mode} | {seg} | {1000 // int(seg)} | {sub} | stopped: {s['error'].split('. Likely')[0]} | | | {float(b) - float(a):.1f} |")
else:
    print(f"| {mode} | {seg} | {1000 // int(seg)} | {sub} | {t['max']/1e3:.1f} | {t['min']/1e3:.1f} | "
          f"{l['min']:+.3f} to {l['max']:+.3f} | {float(b) - float(a):.1f} |")
PY
  done
done

#!/usr/bin/env bash
# Where rapier's iterative solver stops holding the rope (docs/contact.md,
# "Numerical findings"): short segments under the line's tension, through the CLI.
#   1. The contact model with rapier's joints and contacts, with and without its
#      segment mass scaling (2 s of the sea state 3 contact scene).
#   2. A still 1000 m line graded from 0.25 m segments (over the top 20 m) to 20 m,
#      at several substep counts: the top tension after 1 s, or the stop.
# usage: scripts/solver_limits.sh AHCSIM_BINARY
set -euo pipefail
bin=$1
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
summary() {  # run folder -> "max top tension" or the stop message
  python3 - "$1" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
if s["status"] != "complete":
    print("stopped: " + s["error"].split(". Likely")[0])
else:
    t = s["quantities"]["rope_tension_n"]
    print(f"complete: top tension {t['min']/1e3:.1f} to {t['max']/1e3:.1f} kN (static {s['metrics']['static_top_tension_n']/1e3:.1f})")
PY
}
echo "| Case | Result |"
echo "|---|---|"
for ms in 1 100; do
  sed -e 's/^duration_s = 120.0/duration_s = 2.0/' \
      -e 's/^line_solver = "direct".*/line_solver = "rapier"/' scenes/contact/ss3-55kN-ahc-contact.toml > "$tmp/c.toml"
  printf 'mass_scale = %s\n' "$ms" >> "$tmp/c.toml"
  "$bin" run "$tmp/c.toml" --out "$tmp/c$ms" > /dev/null 2>&1 || true
  echo "| contact model, 0.1 m segments, mass_scale = $ms | $(summary "$tmp/c$ms") |"
done
for ss in 8 32 128; do
  sed -e 's/^duration_s = 20.0/duration_s = 1.0/' \
      -e 's/^fine_length_m = 20.0/fine_length_m = 0.25/' \
      -e 's/^fine_span_m = 0.0/fine_span_m = 20.0/' \
      -e 's/^growth_ratio = 1.0/growth_ratio = 1.3/' \
      -e "s/^water_density_kg_m3 = 1025.0$/&\nline_solver = \"rapier\"\nsubsteps = $ss/" \
      scenes/bare/line-1000m-still.toml > "$tmp/g.toml"
  "$bin" run "$tmp/g.toml" --out "$tmp/g$ss" > /dev/null 2>&1 || true
  echo "| still line graded from 0.25 m, $ss substeps | $(summary "$tmp/g$ss") |"
done

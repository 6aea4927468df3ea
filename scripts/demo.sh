#!/usr/bin/env bash
# `make demo`: the main job on the shipped Malin case:
#   runout map scenarios/malin-site.toml --out out/malin-site
# It simulates three cross-sections of the SYNTHETIC Malin site (data/malin-site/: the
# reconstructed section, inferred from published facts and not surveyed, extruded with a
# lateral hollow; no public DEM of Malin exists), each packed, settled, bonded with the
# paper's Table 3 parallel bonds, saturated and run out (runout run), then maps them to
# GeoTIFF hazard rasters and checks them against the village observation (7 m, 6-8 m) and
# a synthetic deposit footprint (runout validate); the scenario's [ensemble] runs two more
# trigger strengths and maps the probability of each intensity class. See docs/malin.md.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${DEMO_OUT:-out/malin-site}
mkdir -p "$out"
echo "demo: runout map scenarios/malin-site.toml --out $out"
if ! build/bin/runout map scenarios/malin-site.toml --out "$out" > "$out/demo.log" 2>&1; then
  tail -n 30 "$out/demo.log"
  echo "demo: failed (full log: $out/demo.log)"
  exit 1
fi
grep -E "^(depth at|  village|deposit extent)" "$out/demo.log" || true
grep -E "exceedance_.*\.tif" "$out/demo.log" | sed "s|^$out/|  |" || true
for t in "$out"/*/transect.json; do
  id=$(basename "$(dirname "$t")")
  echo "  $id: $(grep -o '"stands_dry": [a-z]*' "$t" | head -1), $(grep -o '"stop_reason": "[^"]*"' "$t")"
done
echo "demo: maps in $out/ (deposit_depth.tif, max_flow_height.tif, max_velocity.tif,"
echo "      max_pressure.tif, arrival_time.tif, intensity_class.tif, support.tif, map.png)"
echo "demo: ensemble over the trigger's bond weakening (0.7, 0.8, 0.9): $out/exceedance_*.tif,"
echo "      $out/ensemble.json; members' runs in $out/ensemble/<member>/<id>/"
echo "demo: validation in $out/validation.json and $out/validation.md"
echo "demo: per transect (run.h5 + run.xdmf for ParaView, envelopes.csv, figures) in $out/<id>/"

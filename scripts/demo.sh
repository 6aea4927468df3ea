#!/usr/bin/env bash
# `make demo`: the most complete end-to-end case the project has today. It takes the
# reconstructed Malin cross-section (data/malin_profile_inferred.csv: inferred from published
# facts, not surveyed), builds the soil body of the failed zone (x = 0-210 m, 1.6 m vertical,
# GSI's failure depth), packs it with 0.6-1.0 m disks (the paper's field resolution), settles
# it dry under gravity with the paper's Table 3 contact parameters (without the parallel
# bond, which is not modelled yet) and reports whether the dry slope stands.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${DEMO_OUT:-out/demo-malin}
echo "demo: runout prepare on the reconstructed Malin section -> $out"
build/bin/runout prepare --profile data/malin_profile_inferred.csv --out "$out" \
  --from 0 --to 210 --soil-thickness 1.6 --dmin 0.6 --dmax 1.0 > "$out.log" 2>&1 || {
  cat "$out.log"; exit 1; }
python3 - "$out/prepare.json" <<'PY' 2>/dev/null || cat "$out/prepare.json"
import json, sys
r = json.load(open(sys.argv[1]))
p, s = r["packing"], r.get("settle", {})
print(f"  soil body: {r['soil_body']['area_m2']:.0f} m2 per m of width, {p['particles']} disks, "
      f"porosity {p['porosity']:.3f} (target {p['target_porosity']})")
if s:
    print(f"  settled dry: converged={s['converged']} stands={s['stands_dry']} after "
          f"{s['simulated_s']:.1f} s simulated, largest displacement {s['max_displacement_m']:.2f} m")
PY
echo "demo: wrote $out/walls.csv, $out/particles.csv, $out/prepare.json"

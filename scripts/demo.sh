#!/usr/bin/env bash
# `make demo`: the most complete end-to-end case the project has today:
#   runout prepare scenarios/malin.toml
# It takes the reconstructed Malin cross-section (data/malin_profile_inferred.csv: inferred
# from published facts, not surveyed), builds the soil body of the failed zone and the
# erodible bed below it, packs them with disks over a rough base, bonds them with the paper's
# Table 3 parallel bonds, settles them dry under gravity and reports whether the dry slope
# stands (today it does not: see docs/profiles.md).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${DEMO_OUT:-out/demo-malin}
mkdir -p "$(dirname "$out")"
echo "demo: runout prepare scenarios/malin.toml --out $out"
if ! build/bin/runout prepare scenarios/malin.toml --out "$out" > "$out.log" 2>&1; then
  cat "$out.log"
  exit 1
fi
python3 - "$out/prepare.json" <<'PY' 2>/dev/null || cat "$out/prepare.json"
import json, sys
r = json.load(open(sys.argv[1]))
p, s = r["packing"], r.get("settle", {})
print(f"  soil body: {r['soil_body']['area_m2']:.0f} m2 per m of width, {p['particles']} disks, "
      f"porosity {p['porosity']:.3f} (target {p['target_porosity']})")
if r.get("material_parts_not_modelled"):
    print("  material parts not modelled yet: " + ", ".join(r["material_parts_not_modelled"]))
if s:
    b = s.get("bond_breaks", {})
    print(f"  bonds: {s['bonds_installed']} installed, {s['bonds_intact']} intact "
          f"({b.get('shear', 0)} broke in shear, {b.get('tension', 0)} in tension)")
    print(f"  settled dry: converged={s['converged']} stands={s['stands_dry']} after "
          f"{s['simulated_s']:.1f} s simulated, largest displacement {s['max_displacement_m']:.2f} m")
PY
echo "demo: outputs in $out/ (walls.csv, particles.csv, walls.gpkg, slope.h5, slope.png, prepare.json)"

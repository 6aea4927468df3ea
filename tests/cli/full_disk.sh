#!/usr/bin/env bash
# A full disk gives a clear error naming the file, a non-zero exit, no file that looks
# complete and no temporary left behind (issue 8). Without root or a mount, a full disk is
# imitated with RLIMIT_FSIZE: under `ulimit -f N` (N KiB) with SIGXFSZ ignored, a write past
# N KiB in any one file fails with EFBIG, as a write to a full disk fails with ENOSPC. Each
# limit below lets the smaller outputs through and stops a larger one, so that each kind of
# writer meets the error: streams (write_atomically: CSV, JSON), HDF5 (run.h5), Cairo (PNG),
# GDAL/SQLite (GeoPackage) and GDAL/GTiff (COG rasters).
# Found and fixed with it (docs/reliability.md): run.h5 was left truncated under its final
# name and the process crashed at exit (HDF5 1.10); runout_extent.gpkg was left truncated
# with exit status 0; GDAL messages gave a follow-on error instead of the cause.
# Usage: full_disk.sh RUNOUT DATA_DIR OUTDIR
set -uo pipefail
runout=$1 data=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

# limited KIB LOG CMD...: CMD with at most KIB KiB per file written. Its stderr goes through
# a pipe (the limit applies to regular files only), so the message itself is never cut.
limited() {
  local kib=$1 log=$2; shift 2
  ( trap '' XFSZ; ulimit -f "$kib"; exec "$@" ) 2>&1 >/dev/null | cat > "$log"
  return "${PIPESTATUS[0]}"
}

# check NAME REF DIR KIB LOG RC: the failed command against its reference outputs REF.
check() {
  local name=$1 ref=$2 dir=$3 kib=$4 log=$5 rc=$6
  [[ $rc -ne 0 ]] || fail "$name: exit status 0 with files limited to $kib KiB"
  # The message names a file the limit stops (one larger than the limit in the reference).
  local named=0 f
  while IFS= read -r f; do
    local rel=${f#"$ref"/}
    if (( $(stat -c %s "$f") > kib * 1024 )) && grep -qF "$rel: " "$log"; then named=1; fi
  done < <(find "$ref" -type f)
  [[ $named -eq 1 ]] || fail "$name: the message does not name a file over $kib KiB: $(cat "$log")"
  # No temporary is left.
  if find "$dir" -name '*.tmp-*' | grep -q .; then
    fail "$name: temporaries left: $(find "$dir" -name '*.tmp-*')"
  fi
  # Every file that exists is complete: the same as in the reference run (same inputs, seed
  # and one thread). Files that store times are compared by what times cannot change: HDF5
  # (object creation times) by size, as it is written whole from memory and then renamed
  # (app/io/hdf5_file.hpp); GeoPackage (last_change) by size, layers and feature counts. The
  # JSON reports hold wall times and are checked by the callers.
  while IFS= read -r f; do
    local rel=${f#"$dir"/} r="$ref/${f#"$dir"/}"
    [[ $rel == *.json ]] && continue
    [[ $(basename "$rel") == outputs.incomplete ]] && continue  # the mark of a stopped run: below
    [[ -f $r ]] || fail "$name: $rel exists but the reference run has no such file"
    case $rel in
      *.h5)
        [[ $(stat -c %s "$f") -eq $(stat -c %s "$r") ]] || fail "$name: $rel is not complete" ;;
      *.gpkg)
        [[ $(stat -c %s "$f") -eq $(stat -c %s "$r") ]] || fail "$name: $rel is not complete"
        diff <(ogrinfo -ro -so -al "$f" | grep -E 'Layer name|Feature Count') \
             <(ogrinfo -ro -so -al "$r" | grep -E 'Layer name|Feature Count') > /dev/null \
          || fail "$name: $rel does not hold the layers and features of the complete one" ;;
      *)
        cmp -s "$f" "$r" || fail "$name: $rel differs from the complete one: a partial file" ;;
    esac
  done < <(find "$dir" -type f)
  echo "$name ($kib KiB per file): exit $rc, $(head -c 200 "$log")"
}

# --- runout run: tiny_run.toml, one transect ---------------------------------------------
cp "$data/tiny_run.toml" "$data/tiny_run_slope.csv" "$out/"
"$runout" run "$out/tiny_run.toml" --out "$out/run_ref" --threads 1 --quiet > /dev/null 2>&1 \
  || fail "the reference run failed"
# 4 KiB: envelopes.csv (~6 kB); 100 KiB: run.h5 (~140 kB); 150 KiB: the first figure (~160 kB).
for kib in 4 100 150; do
  d="$out/run_$kib" rc=0
  limited "$kib" "$d.err" "$runout" run "$out/tiny_run.toml" --out "$d" --threads 1 --quiet || rc=$?
  check "run" "$out/run_ref" "$d" "$kib" "$d.err" "$rc"
  [[ ! -e $d/tiny/transect.json ]] || fail "run ($kib KiB): transect.json, the mark of a finished transect, was written"
  # The outputs it did write are marked as a stopped run's, so that `runout map` runs the
  # transect again instead of taking its envelopes.csv as made by another tool.
  [[ -f $d/tiny/outputs.incomplete ]] || fail "run ($kib KiB): no outputs.incomplete beside the partial outputs"
  [[ ! -e $out/run_ref/tiny/outputs.incomplete ]] || fail "the complete run left outputs.incomplete"
  # summary.json (small: it gets through) is complete and reports the failure, no result.
  [[ -f $d/summary.json ]] || fail "run ($kib KiB): no summary.json reporting the failure"
  grep -q '"transects": \[\]' "$d/summary.json" || fail "run ($kib KiB): summary.json lists a result"
  grep -q '"transect": "tiny"' "$d/summary.json" || fail "run ($kib KiB): summary.json does not report the failure"
done

# A checkpoint (HDF5, ~140 kB) that cannot be written: the transect fails, none is left.
d="$out/ckpt_20" rc=0
limited 20 "$d.err" "$runout" run "$out/tiny_run.toml" --out "$d" --threads 1 --quiet --stop-after-steps 100 || rc=$?
[[ $rc -ne 0 && $rc -ne 3 ]] || fail "checkpoint (20 KiB): exit $rc, not a failure"
grep -qF "tiny/checkpoint.h5: write failed" "$d.err" || fail "checkpoint (20 KiB): the message does not name checkpoint.h5: $(cat "$d.err")"
[[ -z $(find "$d/tiny" -type f) ]] || fail "checkpoint (20 KiB): files left: $(find "$d/tiny" -type f)"
echo "checkpoint (20 KiB per file): exit $rc, $(head -c 200 "$d.err")"

# --- runout prepare: walls.csv, particles.csv, walls.gpkg, slope.h5, slope.png ------------
"$runout" prepare "$out/tiny_run.toml" --out "$out/prep_ref" --no-settle > /dev/null 2>&1 \
  || fail "the reference prepare failed"
# 8 KiB: particles.csv (~9 kB); 20 KiB: walls.gpkg (~100 kB, SQLite); 100 KiB: slope.png (~220 kB).
for kib in 8 20 100; do
  d="$out/prep_$kib" rc=0
  limited "$kib" "$d.err" "$runout" prepare "$out/tiny_run.toml" --out "$d" --no-settle || rc=$?
  check "prepare" "$out/prep_ref" "$d" "$kib" "$d.err" "$rc"
  [[ ! -e $d/prepare.json ]] || fail "prepare ($kib KiB): prepare.json, written last, exists"
done

# --- runout map: COG rasters through GDAL ------------------------------------------------
# A flat 1 km DEM (EPSG:32643) at 2 m, one line down its middle, a synthetic envelope.
m="$out/map"
mkdir -p "$m/env/a"
gdal_create -q -of GTiff -outsize 500 500 -bands 1 -ot Float32 -burn 1000 -a_srs EPSG:32643 \
  -a_ullr 500000 2121000 501000 2120000 "$m/dem.tif" || fail "gdal_create failed"
cat > "$m/lines.geojson" <<'JSON'
{"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32643"}},
 "features": [{"type": "Feature", "properties": {"name": "a"},
   "geometry": {"type": "LineString", "coordinates": [[500500, 2120900], [500500, 2120100]]}}]}
JSON
awk 'BEGIN {
  print "# synthetic envelope (tests/cli/full_disk.sh)"
  print "# arrival_threshold_m = 0.5"
  print "station_m,ground_z_m,max_flow_height_m,max_velocity_m_s,deposit_depth_m,arrival_time_s,max_pressure_pa"
  for (s = 0; s <= 798; s += 2) print s ",1000," 2 - 0.002 * s ",3," 0.001 * s "," 0.1 * s ",10000"
}' > "$m/env/a/envelopes.csv"
cat > "$m/map.toml" <<'TOML'
[site]
name = "full disk test"
crs = "EPSG:32643"
[[transects]]
id = "a"
dem = "dem.tif"
lines = "lines.geojson"
spacing_m = 2.0
[materials.soil]
dmin_m = 0.1
dmax_m = 0.2
[slope]
material = "soil"
source_from_m = 0.0
source_to_m = 10.0
soil_thickness_m = 1.0
erodible_bed_m = 0.0
lateral_convergence = 1.0
[map]
cell_size_m = 1.0
support_distance_m = 40.0
TOML
cp -r "$m/env" "$m/ref"
"$runout" map "$m/map.toml" --out "$m/ref" --no-run > /dev/null 2>&1 || fail "the reference map failed"
# 32 KiB: the first raster, deposit_depth.tif (~56 kB, GTiff); 100 KiB: all rasters pass,
# runout_extent.gpkg (~143 kB, SQLite) fails when GDAL commits it at closing: before the fix
# in maps/vectors.cpp that failure went unseen, and a truncated GeoPackage that still opened
# was renamed as complete, with exit status 0.
for kib in 32 100; do
  d="$m/out_$kib" rc=0
  cp -r "$m/env" "$d"
  limited "$kib" "$d.err" "$runout" map "$m/map.toml" --out "$d" --no-run || rc=$?
  check "map" "$m/ref" "$d" "$kib" "$d.err" "$rc"
  [[ ! -e $d/map.json ]] || fail "map ($kib KiB): map.json, written last, exists"
done
echo "full disk: clear errors, non-zero exits, no partial files"

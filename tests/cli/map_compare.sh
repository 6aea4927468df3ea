# Sourced by the map tests (map_mpi.sh, map_jobs.sh): same_maps REF OTHER WHAT compares the
# rasters, every envelopes.csv and run.h5 (the ensemble members' too) and map.json (but its
# wall times)
# of two `runout map` folders byte for byte, and fails naming the first difference and WHAT
# the other run was; it sets `compared` to the number of files compared. Needs fail().
same_maps() {
  local ref=$1 other=$2 what=$3 f g
  compared=0
  for f in "$ref"/*.tif "$ref"/*/envelopes.csv "$ref"/ensemble/*/*/envelopes.csv \
           "$ref"/*/run.h5 "$ref"/ensemble/*/*/run.h5; do
    g=$other/${f#"$ref"/}
    [[ -f $g ]] || fail "the $what has no ${g#"$other"/}"
    cmp -s "$f" "$g" || fail "${f#"$ref"/} differs in the $what"
    compared=$((compared + 1))
  done
  [[ $compared -ge 17 ]] || fail "only $compared files compared (expected 9 rasters, 4 envelopes and 4 run.h5 at least)"
  diff <(grep -v '"wall_s"' "$ref/map.json") <(grep -v '"wall_s"' "$other/map.json") \
    || fail "map.json differs in the $what"
}

#!/usr/bin/env bash
# Site-scale cost rows (issue #37, docs/benchmarks.md#site-scale): one mission per process,
# `sar run --json`, wall time, real-time factor and peak RSS (GNU time's %M, KiB).
#
#   scripts/bench-site.sh GEN_BIN RUN_BIN CASES... > rows.tsv
#
# GEN_BIN makes the scenarios (`sar scenario generate --arena-size S --rocks N`), RUN_BIN
# runs them (so an older binary can run the same files). A case is
# `side:rocks:team:time_limit_s[:victims]`, e.g. `64:1229:uav_ugv:21600:4`. Prints one
# tab-separated row per case: side, rocks, team, outcome, sim_time_s, wall_s, rtf,
# peak_mb, ugv_collisions.
set -euo pipefail
gen=$1
run=$2
shift 2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
printf 'side\trocks\tteam\toutcome\tsim_s\twall_s\trtf\tpeak_mb\tcollisions\n'
for case in "$@"; do
  IFS=: read -r side rocks team limit victims <<<"$case"
  victims=${victims:-4}
  f="$dir/s${side}-r${rocks}-v${victims}.json"
  [[ -f $f ]] || "$gen" scenario generate --seed 1 --arena-size "$side" --rocks "$rocks" \
    --victims "$victims" >"$f" 2>/dev/null
  if ! /usr/bin/time -f '%e %M' -o "$dir/time" "$run" run --scenario-file "$f" --team "$team" \
    --seed 1 --time-limit "$limit" --json >"$dir/out.json" 2>"$dir/err"; then
    printf '%s\t%s\t%s\terror: %s\n' "$side" "$rocks" "$team" "$(tail -1 "$dir/err")"
    continue
  fi
  read -r wall kib <"$dir/time"
  python3 - "$dir/out.json" "$side" "$rocks" "$team" "$wall" "$kib" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
side, rocks, team, wall, kib = sys.argv[2:]
sim = r["sim_time_s"]
print(f"{side}\t{rocks}\t{team}\t{r['outcome']}\t{sim:.0f}\t{float(wall):.2f}\t{sim / max(float(wall), 0.01):.0f}\t{int(kib) / 1024:.0f}\t{r['ugv_collisions']}")
PY
done

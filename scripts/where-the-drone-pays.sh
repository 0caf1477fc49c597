#!/usr/bin/env bash
# The runs behind docs/where-the-drone-pays.md, one command each:
#   scripts/where-the-drone-pays.sh size           # (a) along arena side, 4–40 m, vs explorer_ugv and slam_ugv
#   scripts/where-the-drone-pays.sh size-explorer  # (a) the explorer with and without the drone
#   scripts/where-the-drone-pays.sh size-lane      # (a) the drone team on the UAV lane law (uav_flight: lane)
#   scripts/where-the-drone-pays.sh clutter        # (b) along rocks per m² at 16 m
#   scripts/where-the-drone-pays.sh sites          # (c) site reports on three imported public sites
# Each writes its JSON view to $OUT (default a temporary directory) and prints the text.
set -euo pipefail
cd "$(dirname "$0")/.."
SAR=${SAR:-target/release/sar}
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"
what=${1:?usage: $0 size|size-explorer|size-lane|clutter|sites}
case "$what" in
  size|size-explorer|size-lane|clutter)
    "$SAR" sweep "scripts/drone-pays/$what.json" --json >"$OUT/$what.json"
    python3 - "$OUT/$what.json" <<'PY'
import json, sys
v = json.load(open(sys.argv[1]))
for c in v["crossovers"]:
    print(f"{c['first']} ÷ {c['second']} along {c['axis']}: {c['sentence']}")
    for w in c["warnings"]:
        print(f"  warning {w['code']}: {w['message']}")
    for p in c["points"]:
        f = lambda w: "—" if w is None else f"{w['probability']:.2f} [{w['ci95'][0]:.2f}, {w['ci95'][1]:.2f}]"
        ci = p["ratio_ci95"]
        print(f"  {p['x']:>6} ratio {p['ratio'] if p['ratio'] is None else round(p['ratio'], 3)}"
              f" {'' if ci is None else f'[{ci[0]:.2f}, {ci[1]:.2f}]'}"
              f"  P(all within {c['deadline_s']:.0f} s) {f(p['first_within'])} vs {f(p['second_within'])}")
PY
    ;;
  sites)
    for entry in "aws_small_house|aws_small_house/map.yaml" "nav2_depot|nav2_depot/depot.yaml" "hunav_office|hunav_office/office.yaml"; do
      IFS='|' read -r name file <<<"$entry"
      "$SAR" scenario import "tests/data/sites/$file" --victims 4 --seed 1 --name "$name" >"$OUT/$name.site.json" 2>/dev/null
      "$SAR" report --scenario-file "$OUT/$name.site.json" \
        --compositions explorer_ugv,explorer_2ugv,uav_ugv,uav_explorer_ugv \
        --layouts "${LAYOUTS:-5}" --victims 4 --rocks 0 --seeds 0..1 --time-limit 3600 --deadline 1800 \
        --level 0.9 ${JSON:+--json} | tee "$OUT/$name.report.txt"
    done
    ;;
  *) echo "usage: $0 size|size-explorer|size-lane|clutter|sites" >&2; exit 2 ;;
esac

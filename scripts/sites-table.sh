#!/usr/bin/env bash
# The table of docs/sites.md, from one command: each public site of tests/data/sites is
# imported (`sar scenario import`, the victims placed by seed) and the drone team
# (uav_ugv) is compared with each ground-only team (slam_ugv, explorer_ugv) by
# `sar compare --layouts` (every team on the same layouts with the same seeds: paired).
# Prints a Markdown table (success, RMST with its 95 % CI, the paired RMST ratio with its
# CI, the warnings' codes) on stdout; progress on stderr. Nothing is tuned: the options
# are the defaults of `sar compare` but for the protocol below.
#
#   scripts/sites-table.sh                     # target/release/sar, the protocol below
#   SAR=target/debug/sar LAYOUTS=2 SEEDS=0..1 TIME_LIMIT=300 scripts/sites-table.sh
set -euo pipefail
cd "$(dirname "$0")/.."
SAR=${SAR:-target/release/sar}
LAYOUTS=${LAYOUTS:-3}          # layouts per site (victims drawn anew, walls kept)
SEEDS=${SEEDS:-0..1}           # seeds per layout and team (half-open)
VICTIMS=${VICTIMS:-3}          # victims per layout
TIME_LIMIT=${TIME_LIMIT:-1800} # s, per mission
LAYOUT_SEED=${LAYOUT_SEED:-0}
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"

# name | kind | file under tests/data/sites
SITES=(
  "aws_small_house|house (ROS map)|aws_small_house/map.yaml"
  "hunav_office|office floor (ROS map)|hunav_office/office.yaml"
  "nav2_depot|depot (ROS map)|nav2_depot/depot.yaml"
  "room-64-64-8|benchmark room map (MovingAI, 0.25 m cells)|movingai/room-64-64-8.map"
)
[ -n "${ONLY:-}" ] && SITES=("${SITES[@]:0:$ONLY}")

for entry in "${SITES[@]}"; do
  IFS='|' read -r name kind file <<<"$entry"
  "$SAR" scenario import "tests/data/sites/$file" --victims "$VICTIMS" --seed 1 --name "$name" \
    >"$OUT/$name.json" 2>"$OUT/$name.import.txt"
  for ground in slam_ugv explorer_ugv; do
    echo "sites-table: $name: uav_ugv vs $ground ($LAYOUTS layouts, seeds $SEEDS, ${TIME_LIMIT} s)" >&2
    "$SAR" compare --scenario-file "$OUT/$name.json" --teams "uav_ugv,$ground" \
      --layouts "$LAYOUTS" --rocks 0 --victims "$VICTIMS" --layout-seed "$LAYOUT_SEED" \
      --seeds "$SEEDS" --time-limit "$TIME_LIMIT" --json >"$OUT/$name.$ground.json"
  done
done

python3 - "$OUT" "$LAYOUTS" "$SEEDS" "$VICTIMS" "$TIME_LIMIT" "${SITES[@]}" <<'PY'
import json, sys
out, layouts, seeds, victims, limit = sys.argv[1:6]
sites = [s.split("|") for s in sys.argv[6:]]

def ci(v, d=1):
    return "—" if v is None else f"[{v[0]:.{d}f}, {v[1]:.{d}f}]"

def team(t):
    r = t.get("full_rescue_rmst")
    rm = "—" if r is None else f"{r['value']:.0f} {ci(r['ci95'], 0)}"
    return f"{t['successes']}/{t['n']}", rm

print(f"Protocol: {layouts} layouts per site ({victims} victims each, placed by layout seed on "
      f"reachable floor, no extra rocks), seeds {seeds} per layout and team, time limit {limit} s, "
      "noise on, the study's options otherwise; RMST: restricted mean time to full rescue, s, "
      "95 % CI; ratio: paired RMST ratio drone team / ground team (< 1: the drone team is "
      "sooner), 95 % CI bootstrapped over layouts.")
print()
print("| site | kind | arena m | ground team | drone team success | drone team RMST s | ground team success | ground team RMST s | RMST ratio (95 % CI) | warnings |")
print("|---|---|--:|---|--:|--:|--:|--:|--:|---|")
for name, kind, _ in sites:
    spec = json.load(open(f"{out}/{name}.json"))
    a = spec["arena"]["size"]
    for ground in ("slam_ugv", "explorer_ugv"):
        r = json.load(open(f"{out}/{name}.{ground}.json"))
        c = r["comparison"]
        ds, dr = team(c["uav_ugv"])
        gs, gr = team(c["slam_ugv"])
        p = r.get("paired") or {}
        ratio = p.get("ratio")
        rt = "—" if ratio is None else f"{ratio:.2f} {ci(p.get('ratio_ci95'), 2)}"
        if p.get("ground_never_done"):
            rt += " (a bound)"
        warns = ", ".join(sorted({w["code"] for w in r["warnings"]})) or "—"
        print(f"| {name} | {kind} | {a[0]:.1f} × {a[1]:.1f} | {ground} | {ds} | {dr} | {gs} | {gr} | {rt} | {warns} |")
PY
echo "sites-table: the runs' JSON is in $OUT" >&2

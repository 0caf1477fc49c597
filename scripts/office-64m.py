#!/usr/bin/env python3
"""The imported office-size site of docs/benchmarks.md#site-scale (issue #37): the MovingAI
room-64-64-8 map (tests/data/sites/movingai/, 1 m cells: a 64 x 64 m floor of 8 x 8 m rooms,
its walls merged into 146 boxes) with 2,000 rocks of the study's size from the generator
scattered on its floor (none within 0.45 m of a wall, nor within 1 m of the start or a
victim). Prints the scenario JSON.

    python3 scripts/office-64m.py target/release/sar > /tmp/office64.json
"""
import json
import subprocess
import sys

sar = sys.argv[1] if len(sys.argv) > 1 else "target/release/sar"
site = json.loads(subprocess.check_output([
    sar, "scenario", "import", "tests/data/sites/movingai/room-64-64-8.map",
    "--cell-m", "1.0", "--victims", "4", "--seed", "1", "--name", "office-64m-rocks"]))
rocks = json.loads(subprocess.check_output([
    sar, "scenario", "generate", "--seed", "2", "--arena-size", "64", "--rocks", "4000",
    "--victims", "4"]))
boxes = [o for o in site["obstacles"] if o["kind"] == "box"]


def box_distance(p, o):
    (cx, cy), (sx, sy) = o["position"][:2], o["size"][:2]
    dx, dy = max(abs(p[0] - cx) - sx / 2, 0.0), max(abs(p[1] - cy) - sy / 2, 0.0)
    return (dx * dx + dy * dy) ** 0.5


# The boxes by 2 m square, each in every square within 1 m of it.
near = {}
for o in boxes:
    (cx, cy), (sx, sy) = o["position"][:2], o["size"][:2]
    for i in range(int((cx - sx / 2 - 1) // 2), int((cx + sx / 2 + 1) // 2) + 1):
        for j in range(int((cy - sy / 2 - 1) // 2), int((cy + sy / 2 + 1) // 2) + 1):
            near.setdefault((i, j), []).append(o)
keep_off = [site["ugv_start"]["position"]] + [v["position"][:2] for v in site["victims"]]
kept = []
for r in rocks["obstacles"]:
    p = r["position"]
    if r["kind"] != "rock" or len(kept) == 2000:
        continue
    if any(box_distance(p, o) < 0.45 for o in near.get((int(p[0] // 2), int(p[1] // 2)), [])):
        continue
    if any(((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) ** 0.5 < 1.0 for q in keep_off):
        continue
    kept.append(r)
site["obstacles"] = boxes + kept
site["description"] = (
    f"MovingAI room-64-64-8 at 1 m cells ({len(boxes)} boxes: walls and the pad) with "
    f"{len(kept)} rocks of the study's size on its floor (scripts/office-64m.py)")
json.dump(site, sys.stdout)

#!/usr/bin/env python3
"""What each field-noise source does to the study's table (docs/fidelity.md).

Runs `sar compare --noise --seeds 0..N --json` on both built-in scenarios with the study's
protocol and the `frame` detector: without field noise, with the study's IR noise alone and
with each other sensor source left out; then with every sensor source and field noise off
(the study's models as we run them), each field source alone, tracks and gusts, and all
three (the service's default). Prints a Markdown table: each team's
success, the drone team's mean mission time with its 95 % CI and standard deviation (how
much repeated runs now differ), each team's RMST and their ratio.

Usage: python3 scripts/field_noise.py [--sar target/release/sar] [--seeds 100] > table.md
"""
import argparse
import json
import subprocess
import sys

ALL_SENSORS = "ir,gps,compass,imu"
# (sensor-noise label, --sensor-noise, field-noise label, --field-noise)
SOURCES = [("IR only (the study's Webots noise)", "ir", "none", "none"),
           ("all but GPS", "ir,compass,imu", "none", "none"),
           ("all but compass", "ir,gps,imu", "none", "none"),
           ("all but IMU", "ir,gps,compass", "none", "none"),
           ("all (default)", ALL_SENSORS, "none (the study's models)", "none"),
           ("all (default)", ALL_SENSORS, "tracks", "tracks"),
           ("all (default)", ALL_SENSORS, "gusts", "gusts"),
           ("all (default)", ALL_SENSORS, "camera", "camera"),
           ("all (default)", ALL_SENSORS, "tracks, gusts", "tracks,gusts"),
           ("all (default)", ALL_SENSORS, "tracks, gusts, camera (default)", "tracks,gusts,camera")]


def mean(s):
    if not s or s.get("mean") is None:
        return "–"
    ci = s.get("ci95")
    return f"{s['mean']:.1f} [{ci[0]:.1f}, {ci[1]:.1f}]" if ci else f"{s['mean']:.1f}"


def std(s):
    return "–" if not s or s.get("std") is None else f"{s['std']:.2f}"


def rmst(t):
    r = t.get("full_rescue_rmst")
    return "–" if not r else f"{r['value']:.1f} [{r['ci95'][0]:.1f}, {r['ci95'][1]:.1f}]"


def ratio(c):
    r = c.get("uav_slam_rmst")
    return "–" if not r else f"{r['ratio']:.3f} [{r['ratio_ci95'][0]:.3f}, {r['ratio_ci95'][1]:.3f}]"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sar", default="target/release/sar")
    ap.add_argument("--seeds", type=int, default=100)
    args = ap.parse_args()
    print("| scenario | sensor noise | field noise | uav_ugv success | uav_ugv mission s | uav_ugv std s | "
          "slam_ugv success | uav_ugv RMST s | slam_ugv RMST s | UAV/SLAM RMST |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for scenario in ["scenario-1", "scenario-2"]:
        for sensor_label, sensors, label, flag in SOURCES:
            cmd = [args.sar, "compare", "--scenario", scenario, "--seeds", f"0..{args.seeds}",
                   "--noise", "--sensor-noise", sensors, "--field-noise", flag, "--json"]
            c = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
            c = c["comparison"]
            u, s = c["uav_ugv"], c["slam_ugv"]
            print(f"| {scenario} | {sensor_label} | {label} | {u['successes']}/{u['n']} | {mean(u['mission_time_s'])} | "
                  f"{std(u['mission_time_s'])} | {s['successes']}/{s['n']} | {rmst(u)} | {rmst(s)} | "
                  f"{ratio(c)} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

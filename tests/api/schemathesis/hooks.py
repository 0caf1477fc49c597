"""Schemathesis hooks for `tests/api/schemathesis.rs`: give schema-valid bodies what no schema can state.

`openapi.yaml` states every rule of a request that JSON Schema can express. Some it cannot:
which scenario names exist (that is state), where things lie in an arena (each position is
checked against other fields), the products scenarios x teams x seeds <= 10,000 and
points x teams x seeds <= 100,000 (with `seed_start + count - 1` inside 64 bits), that
`max_count` is at least the first seeds, that a sweep axis's values are valid for the
field it sets (that depends on the axis's name), and the recording budget
(`frame_rate_hz` x `time_limit_s`, with the grid's share, per mission and per batch;
stated in the descriptions). For positive (schema-valid) cases only, the hook below
replaces exactly those parts with values that satisfy them, so that the check
`positive_data_acceptance` still holds the server to every other field. Negative cases
are sent as generated.
"""

import json
import math
import pathlib
import re

import schemathesis

ROOT = pathlib.Path(__file__).resolve().parents[3]
BUILTINS = ["scenario-1", "scenario-2"]
# The built-in arena as data: valid geometry for scenarios sent inline or stored.
ARENA = json.loads((ROOT / "sim-core" / "data" / "scenario-1.json").read_text())
MAX_BATCH_MISSIONS = 10_000
MAX_SWEEP_MISSIONS = 100_000
U64_MAX = 2**64 - 1
# Two valid values for each sweep axis (its field's type and range).
AXIS_VALUES = {
    "approach_limit_m": [0.5, None],
    "avoid_timeout_s": [4.0, None],
    "detector": ["frame", "center_pixel"],
    "generator.arena_size_m": [4, 5.5],
    "generator.rocks": [0, 3],
    "generator.seed": [0, 7],
    "generator.victims": [1, 2],
    "generator.rocks_per_m2": [0.0, 0.3],
    "generator.victims_per_100m2": [5.0, 10.0],
    "layouts.arena_size_m": [4, 5.5],
    "layouts.rocks_per_m2": [0.0, 0.3],
    "layouts.victims_per_100m2": [5.0, 10.0],
    "noise": [False, True],
    "radio.latency_steps": [0, 3],
    "radio.loss": [0.0, 0.25],
    "radio.range_m": [2.0, None],
    "scenario": BUILTINS,
    "spotting": ["reference", "ranged"],
    "time_limit_s": [0.5, 1.0],
    "ugv_planner": ["reference", "grid_astar"],
    "uav_flight": ["reference", "lane"],
    "ugv_start": ["on_report", "after_search"],
    "visit_order": ["fifo", "nearest"],
    "share_sightings": [True, False],
    "uavs": [1, 2],
    "ugvs": [1, 2],
    "field_noise.tracks": [False, True],
    "field_noise.gusts": [True, False],
    "field_noise.camera": [False, True],
    "sensor_noise.ir": [False, True],
    "sensor_noise.gps": [True, False],
    "sensor_noise.compass": [False, True],
    "sensor_noise.imu": [True, False],
    "layouts.count": [1, 2],
    "layouts.rocks": [[0, 2], [1, 3]],
    "layouts.seed": [0, 1],
    "layouts.victims": [[1, 1], [1, 2]],
    "explorer.visit": ["immediate", "after_search"],
    "ugv_controller": ["slam", "explorer"],
    "endurance": ["none", {"flight_s": 1860}],
    "endurance.flight_s": [1860, 900],
    "endurance.reserve_fraction": [0.2, 0.3],
    "endurance.swap_s": [120, 60],
}
# Each explorer parameter's axis: its default and a value 10 % above it (within range;
# `seen_min_m` stays below `seen_range_m`'s default and its own).
EXPLORER_DEFAULTS = {
    "cell_m": 0.05, "seen_range_m": 2.0, "seen_min_m": 0.2, "fov_margin_rad": 0.1,
    "min_blob_px": 100.0, "look_period_s": 0.1, "map_period_s": 0.2, "inflation_m": 0.08,
    "gate_chi2": 9.21, "min_sightings": 2, "bearing_sigma_rad": 0.03, "range_sigma_frac": 0.25,
    "extent_sigma_m": 0.05, "near_edge_offset_m": 0.04, "bearing_prior_m": 0.6,
    "bearing_prior_sigma_m": 1.0, "min_frontier_cells": 3, "cost_offset_m": 0.5,
    "replan_s": 2.0, "replan_min_s": 0.5, "stuck_s": 15.0, "visit_tolerance_m": 0.05,
}
for _k, _v in EXPLORER_DEFAULTS.items():
    AXIS_VALUES[f"explorer.{_k}"] = [_v, _v + 1 if isinstance(_v, int) else round(_v * 1.1, 6)]
# The server's default recording budgets (--max-frames-per-mission, --max-frames-per-batch),
# in frame units (a frame per two robots, and a SLAM grid's share: `_units`).
MAX_FRAMES_PER_MISSION = 400_000
MAX_FRAMES_PER_BATCH = 100_000_000


def _robots(team):
    """(UAVs, UGVs) of a team as requested: a name or a composition."""
    if isinstance(team, dict):
        # JSON numbers: 3.0 is the integer 3 (the server reads it so).
        return int(team.get("uavs", 1)), int(team.get("ugvs", 1))
    if team in ("uav_ugv", "uav_explorer_ugv"):
        return 1, 1
    m = re.fullmatch(r"(\d)uav_explorer_(\d)ugv", team or "")
    if m:
        return int(m.group(1)), int(m.group(2))
    m = re.fullmatch(r"(?:slam|explorer)_(\d?)ugv", team or "")
    if m:
        return 0, int(m.group(1) or 1)
    m = re.fullmatch(r"(\d)uav_(\d)ugv", team or "")
    return (int(m.group(1)), int(m.group(2))) if m else (1, 1)


def _explorer(team):
    """Whether the team's ground robots are explorers (with drones or without)."""
    if isinstance(team, dict):
        return team.get("ugv_controller") == "explorer"
    return isinstance(team, str) and "explorer_" in team


def _name(team):
    """The team's name (what the server records; two spellings of one team are one)."""
    k, m = _robots(team)
    if (k, m) == (1, 1) and not _explorer(team):
        return "uav_ugv"
    if k == 0:
        kind = "explorer" if _explorer(team) else "slam"
        return f"{kind}_ugv" if m == 1 else f"{kind}_{m}ugv"
    if _explorer(team):
        return "uav_explorer_ugv" if (k, m) == (1, 1) else f"{k}uav_explorer_{m}ugv"
    return f"{k}uav_{m}ugv"


def _grid_share(side=None):
    """Frame units per frame of a SLAM grid snapshot every 10th frame: the built-in floor's
    grid is 20 x 20 cells (4 units), another floor's ceil(side / 0.195) cells a side."""
    if side is None:
        return 0.4
    n = math.ceil(side / 0.195)
    return math.ceil(n * n / 100) / 10


def _explorer_share(side, cell):
    """Frame units per frame of an explorer's grid every 10th frame: ceil(side / cell)
    cells a side (the built-in floor: 4 m)."""
    n = math.ceil((side or 4.0) / cell)
    return math.ceil(n * n / 100) / 10


def _units(teams, side=None, cell=0.05):
    """Frame units per frame of the largest team (one per two robots) with the grid's
    share, and room for rounding."""
    robots = max((sum(_robots(t)) for t in teams), default=2)
    grid = max(
        (_explorer_share(side, cell) if _explorer(t) else _grid_share(side) for t in teams),
        default=_grid_share(side),
    )
    return math.ceil(robots / 2) + grid + 0.1


def _distinct_teams(body, one_per_kind=False, most_robots=8):
    """`teams` without two spellings of one team (and, for a sweep, one of each kind)."""
    if not _given(body, "teams"):
        return
    seen, kinds, out = set(), set(), []
    for t in body["teams"]:
        name, kind = _name(t), _robots(t)[0] > 0
        if name in seen or (one_per_kind and kind in kinds):
            continue
        if sum(_robots(t)) > most_robots:
            t = "uav_ugv" if kind else "slam_ugv"
            name = _name(t)
            if name in seen or (one_per_kind and kind in kinds):
                continue
        seen.add(name)
        kinds.add(kind)
        out.append(t)
    body["teams"] = out


def _explorer_options(body):
    """An explorer object with its one cross-field rule kept (seen_min_m < seen_range_m);
    the smallest cell an axis or the body may set, for the budget."""
    ex = body.get("explorer")
    if isinstance(ex, dict):
        lo, hi = ex.get("seen_min_m"), ex.get("seen_range_m")
        if lo is not None and lo >= (hi if hi is not None else 2.0):
            ex["seen_min_m"] = 0.0
    cell = (ex or {}).get("cell_m") if isinstance(ex, dict) else None
    return cell or 0.05


def _floor_and_densities(d, least_side):
    """A small square floor (`arena_size_m` within [least_side, 6] m) and densities given
    instead of counts, not beside them (the server refuses both), small enough to fit."""
    if d.get("arena_size_m") is not None:
        d["arena_size_m"] = max(least_side, min(d["arena_size_m"], 6.0))
    for count, density, most in (("rocks", "rocks_per_m2", 0.3),
                                 ("victims", "victims_per_100m2", 10.0)):
        if d.get(density) is not None:
            d.pop(count, None)
            d[density] = min(d[density], most)


def _generator(body):
    _floor_and_densities(body, 2.0)


def _layouts(body):
    """Small layouts (a few rocks, ranges low to high); their count multiplies the missions."""
    lay = body.get("layouts")
    if not isinstance(lay, dict):
        return 1
    # The scenario's start poses must stay on a floor kept at its north-west corner.
    _floor_and_densities(lay, 4.0)
    lay["count"] = min(lay.get("count") or 1, 3)
    if lay.get("rocks") is not None:
        lay["rocks"] = sorted(min(r, 6) for r in lay["rocks"])
    if lay.get("victims") is not None:
        lay["victims"] = sorted(min(max(v, 1), 3) for v in lay["victims"])
    return lay["count"]


def _endurance(body):
    """A battery that reaches every waypoint of the small floors used here and comes back
    with its reserve (else 422 naming `endurance.flight_s`): at least 600 s, at most half
    kept in reserve."""
    e = body.get("endurance")
    if isinstance(e, dict):
        if e.get("flight_s") is not None:
            e["flight_s"] = max(e["flight_s"], 600.0)
        if e.get("reserve_fraction") is not None:
            e["reserve_fraction"] = min(e["reserve_fraction"], 0.5)


def _fit_budget(body, missions, teams=(), side=None):
    """Lower `frame_rate_hz` (only if need be) so that `missions` such missions fit (with a
    percent of room for the server's rounding); the battery kept in reach (every body
    with mission options passes here)."""
    _endurance(body)
    limit = body.get("time_limit_s") or 600.0
    per_mission = min(MAX_FRAMES_PER_MISSION, MAX_FRAMES_PER_BATCH / max(missions, 1))
    cell = min(_explorer_options(body), 0.05)
    most_frames = 0.99 * per_mission / _units(teams, side, cell) - 2
    rate = body.get("frame_rate_hz") or 10.0
    if rate * limit > most_frames:
        body["frame_rate_hz"] = most_frames / limit


def _builtin(text):
    """A built-in scenario name chosen by the generated one (deterministic per case)."""
    return BUILTINS[len(text) % len(BUILTINS)] if isinstance(text, str) else BUILTINS[0]


def _given(body, key):
    """Present and not null (null is taken as absent)."""
    return body.get(key) is not None


def _mission(body):
    if _given(body, "scenario"):
        body["scenario"] = _builtin(body["scenario"])
    if _given(body, "scenario_spec"):
        # The built-in itself: an inline scenario may reuse a name only with its content.
        body["scenario_spec"] = json.loads(json.dumps(ARENA))
    _fit_budget(body, 1, [body.get("team")])


def _seeds(body, max_seeds):
    """Seeds within `max_seeds` (and 64 bits), and a `max_count` that holds them."""
    # JSON numbers: a count of 3.0 is the integer 3, and so is what it divides.
    max_seeds = int(max_seeds)
    if _given(body, "seeds"):
        body["seeds"] = body["seeds"][:max_seeds]
    if _given(body, "count"):
        body["count"] = min(body["count"], max_seeds)
        start = body.get("seed_start") or 0
        if start + body["count"] - 1 > U64_MAX:
            body["seed_start"] = U64_MAX - body["count"] + 1
    if _given(body, "max_count"):
        first = len(body["seeds"]) if _given(body, "seeds") else body.get("count") or 1
        body["max_count"] = max(first, min(body["max_count"], max_seeds))


def _sweep(body):
    base = body["base"]
    axes = body.get("axes") or {}
    for name in list(axes):
        axes[name] = list(AXIS_VALUES[name])
    generated = any(n.startswith("generator.") for n in axes) or _given(base, "generator")
    if "scenario" in axes:
        base.pop("scenario", None)
    elif _given(base, "scenario") or not generated:
        base["scenario"] = _builtin(base.get("scenario"))
    if _given(body, "axes"):
        body["axes"] = axes
    # One composition of each kind; small teams on generated floors (room to start).
    _distinct_teams(body, one_per_kind=True, most_robots=4 if generated else 8)
    if "uavs" in axes or "ugvs" in axes:
        # The axes set sizes up to 2 + 2 at a point.
        body["teams"] = ["uav_ugv", "slam_ugv"] if _given(body, "teams") else None
        if body["teams"] is None:
            body.pop("teams")
    if any(n.startswith("layouts.") for n in axes) and "layouts.count" not in axes:
        # A layouts axis sets a member of `layouts`, which needs its count.
        if not isinstance(base.get("layouts"), dict):
            base["layouts"] = {}
        base["layouts"].setdefault("count", 1)
        if base["layouts"]["count"] is None:
            base["layouts"]["count"] = 1
    floors = _layouts(base)
    if "layouts.count" in axes:
        floors = max(floors, max(AXIS_VALUES["layouts.count"]))
    points = 1
    for values in axes.values():
        points *= len(values)
    teams = len(body["teams"]) if _given(body, "teams") else 2
    _seeds(body, MAX_SWEEP_MISSIONS // (points * teams * floors))
    # The budget's grid share grows with the floor: keep generated floors small.
    if _given(base, "generator") and (base["generator"].get("arena_size_m") or 0) > 6:
        base["generator"]["arena_size_m"] = 6.0
    if isinstance(base.get("generator"), dict):
        _generator(base["generator"])
    # A density axis replaces its count (in the base and as an axis).
    for part in ("generator", "layouts"):
        for count, density in (("rocks", "rocks_per_m2"), ("victims", "victims_per_100m2")):
            if f"{part}.{density}" in axes:
                axes.pop(f"{part}.{count}", None)
                if isinstance(base.get(part), dict):
                    base[part].pop(count, None)
    seeds = len(body["seeds"]) if _given(body, "seeds") else (body.get("count") or 1)
    sizes = body.get("teams") or ["uav_ugv"]
    if "uavs" in axes or "ugvs" in axes:
        sizes = ["2uav_2ugv"]
    if "ugv_controller" in axes:
        # An explorer at some point: its finer grid's share.
        sizes = list(sizes) + ["explorer_ugv"]
    # A generated floor's grid (at most 6 m a side, above) is larger than the built-in's.
    side = 6.0 if generated or any(n.startswith("layouts.") for n in axes) or (
        isinstance(base.get("layouts"), dict) and base["layouts"].get("arena_size_m")) else None
    _fit_budget(base, points * teams * seeds * floors, sizes, side)
    if _given(body, "deadline_s"):
        # At most the smallest time limit of the sweep's points (else 422 naming it).
        limits = [base.get("time_limit_s") or 600.0] + list(axes.get("time_limit_s") or [])
        body["deadline_s"] = min(body["deadline_s"], min(limits))
    if _given(body, "crossover_axis"):
        # The crossover's axis is one of the sweep's numeric axes with two values or more,
        # not a layout seed (else 422 naming `crossover_axis`); none such: no axis asked.
        numeric = [n for n, v in axes.items()
                   if n not in ("generator.seed", "layouts.seed") and len(v) >= 2
                   and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)]
        if numeric:
            body["crossover_axis"] = sorted(numeric)[0]
        else:
            body.pop("crossover_axis")
    if _given(body, "reference"):
        # The reference is one of the sweep's teams (else 422 naming `reference`).
        body["reference"] = (body.get("teams") or ["uav_ugv", "slam_ugv"])[0]


def _extend(body):
    # Seeds that no batch of this run has used (the linked batch's seeds are state).
    if _given(body, "seeds"):
        body["seeds"] = [U64_MAX - 1000 - i for i in range(min(len(body["seeds"]), 3))]
    if _given(body, "count"):
        body["count"] = min(body["count"], 3)


def _batch(body):
    _distinct_teams(body)
    if _given(body, "scenario"):
        body["scenario"] = _builtin(body["scenario"])
    if _given(body, "scenarios"):
        body["scenarios"] = BUILTINS[: min(len(body["scenarios"]), len(BUILTINS))]
    scenarios = len(body["scenarios"]) if _given(body, "scenarios") else 1
    teams = len(body["teams"]) if _given(body, "teams") else 2
    floors = scenarios * _layouts(body)
    _seeds(body, MAX_BATCH_MISSIONS // (floors * teams))
    seeds = len(body["seeds"]) if _given(body, "seeds") else (body.get("count") or 1)
    lay = body.get("layouts")
    side = 6.0 if isinstance(lay, dict) and lay.get("arena_size_m") else None
    _fit_budget(body, floors * teams * seeds, body.get("teams") or ["uav_ugv"], side)


def _scenario(body):
    # Keep the generated name and description; take the geometry of a valid arena.
    for key, value in ARENA.items():
        if key not in ("name", "description"):
            body[key] = json.loads(json.dumps(value))
    for key in list(body):
        if key not in ARENA and key not in ("name", "description"):
            del body[key]
    # Generated floors' names are the generator's (409 name_taken when stored).
    name = body.get("name")
    if isinstance(name, str) and (name.startswith("generated-") or "-gen-s" in name):
        body["name"] = "s" + name.replace("-gen-s", "-g-s")[:63]


def _report(body):
    """A report's site (one of `scenario`, `scenario_spec`, `generator`; a built-in name or
    the built-in itself), distinct compositions with room to start, a deadline within the
    time limit, small layouts, seeds and the budget as for a sweep."""
    if _given(body, "scenario_spec"):
        body.pop("scenario", None)
        body["scenario_spec"] = json.loads(json.dumps(ARENA))
    elif _given(body, "scenario") or not _given(body, "generator"):
        body["scenario"] = _builtin(body.get("scenario"))
    generated = _given(body, "generator")
    if generated:
        if (body["generator"].get("arena_size_m") or 0) > 6:
            body["generator"]["arena_size_m"] = 6.0
        _generator(body["generator"])
    if _given(body, "compositions"):
        holder = {"teams": body["compositions"]}
        _distinct_teams(holder, most_robots=4 if generated else 8)
        body["compositions"] = holder["teams"] or ["uav_ugv"]
    limit = body.get("time_limit_s") or 600.0
    if _given(body, "deadline_s"):
        body["deadline_s"] = min(body["deadline_s"], limit)
    floors = _layouts(body)
    teams = len(body["compositions"]) if _given(body, "compositions") else 5
    _seeds(body, MAX_SWEEP_MISSIONS // (floors * teams))
    seeds = len(body["seeds"]) if _given(body, "seeds") else 1
    lay = body.get("layouts")
    side = 6.0 if generated or (isinstance(lay, dict) and lay.get("arena_size_m")) else None
    sizes = body.get("compositions") or ["2uav_2ugv", "explorer_2ugv"]
    _fit_budget(body, floors * teams * seeds, sizes, side)


REPAIRS = {
    ("POST", "/api/missions"): _mission,
    ("POST", "/api/generator"): _generator,
    ("POST", "/api/batches"): _batch,
    ("POST", "/api/scenarios"): _scenario,
    ("POST", "/api/sweeps"): _sweep,
    ("POST", "/api/sweeps/preview"): _sweep,
    ("POST", "/api/batches/{id}/extend"): _extend,
    ("POST", "/api/sweeps/{id}/extend"): _extend,
    ("POST", "/api/reports"): _report,
    ("POST", "/api/reports/preview"): _report,
    ("POST", "/api/reports/{id}/extend"): _extend,
}


@schemathesis.hook
def before_call(context, case, kwargs):
    repair = REPAIRS.get((case.operation.method.upper(), case.operation.path))
    meta = case.meta
    if repair is None or meta is None or not meta.generation.mode.is_positive:
        return
    if isinstance(case.body, dict):
        repair(case.body)

#!/usr/bin/env python3
"""Reference values for server/src/domain/stats/crossover.rs, from independent code.

Synthetic sweeps along one numeric axis: at each axis value, pairs (layout, seed, drone
(time, done), ground (time, done)) of two teams on the same layouts; a run not done is
censored at its time limit. Computed here with numpy from the definitions in
docs/experiments.md ("The crossover"): per point the restriction tau (the shortest limit
among censored runs, else the latest time), the paired RMST ratio sum(min(T1, tau)) /
sum(min(T2, tau)), each side's Kaplan-Meier probability of being done by the deadline;
the crossings of g = ln(ratio) and of g = P1 - P2 through 0 (points with g undefined or
exactly 0 set aside; linear interpolation in g between consecutive points of opposite
signs); the layout bootstrap (each point's layouts drawn with replacement, independently,
40,000 resamples from numpy's generator) of the single crossing's 95 % interval (the
resample's crossing of the estimate's direction nearest the estimate; numpy's default
quantiles) and the share of resamples without one. Run:

    python3 -m venv /tmp/v && /tmp/v/bin/pip install numpy
    /tmp/v/bin/python scripts/crossover_fixtures.py > server/src/domain/stats/crossover_fixtures.json
"""
import json
import math

import numpy as np

RESAMPLES = 40_000
LIMIT = 3000.0


def km_done_by(obs, deadline):
    """1 - S(deadline), the Kaplan-Meier estimate (events before censorings at a tie)."""
    s = 1.0
    times = sorted({t for t, e in obs if e and t <= deadline})
    for t in times:
        at_risk = sum(1 for u, _ in obs if u >= t)
        events = sum(1 for u, e in obs if e and u == t)
        s *= 1.0 - events / at_risk
    return 1.0 - s


def restriction(pairs):
    cens = [o[0] for p in pairs for o in (p["drone"], p["ground"]) if not o[1]]
    if cens:
        return min(cens)
    return max(o[0] for p in pairs for o in (p["drone"], p["ground"]))


def layout_sums(pairs, deadline):
    tau = restriction(pairs)
    r = lambda o: min(o[0], tau) if o[1] else tau
    by = {}
    for p in pairs:
        s = by.setdefault(p["layout"], np.zeros(5))
        s += [r(p["drone"]), r(p["ground"]), 1,
              p["drone"][1] and p["drone"][0] <= deadline,
              p["ground"][1] and p["ground"][0] <= deadline]
    return np.array([by[k] for k in sorted(by)])


def g_ratio(s):
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((s[..., 0] > 0) & (s[..., 1] > 0), np.log(s[..., 0] / s[..., 1]), np.nan)


def g_deadline(s):
    return (s[..., 3] - s[..., 4]) / s[..., 2]


def crossings(x, g):
    kept = [(a, b) for a, b in zip(x, g) if np.isfinite(b) and b != 0.0]
    out = []
    for (x1, g1), (x2, g2) in zip(kept, kept[1:]):
        if (g1 < 0) != (g2 < 0):
            out.append((x1 + (x2 - x1) * g1 / (g1 - g2), g2 > 0))
    return out


def crossing(x, sums, gfun, seed):
    est = [float(gfun(s.sum(axis=0))) for s in sums]
    found = crossings(x, est)
    single = found[0] if len(found) == 1 else None
    rng = np.random.default_rng(seed)
    per_point = []
    for s in sums:
        idx = rng.integers(0, len(s), size=(RESAMPLES, len(s)))
        per_point.append(gfun(s[idx].sum(axis=1)))
    g = np.stack(per_point, axis=1)
    hits, misses = [], 0
    for row in g:
        b = crossings(x, row)
        if single is not None:
            cands = [c for c, up in b if up == single[1]]
            pick = min(cands, key=lambda c: abs(c - single[0])) if cands else None
        else:
            pick = b[0][0] if b else None
        if pick is None:
            misses += 1
        else:
            hits.append(pick)
    ci = None
    if single is not None and len(hits) >= 2:
        ci = [float(np.quantile(hits, 0.025)), float(np.quantile(hits, 0.975))]
    return {"crossings": [c for c, _ in found], "ci95": ci,
            "no_crossing_share": misses / RESAMPLES}


def case(name, xs, drone_time, ground_time, layouts, seeds, deadline, spread, seed):
    rng = np.random.default_rng(seed)
    points = []
    for x in xs:
        pairs = []
        for l in range(layouts):
            effect = float(rng.normal(0.0, spread))
            for s in range(seeds):
                d = drone_time(x) * math.exp(effect + float(rng.normal(0, 0.05)))
                g = ground_time(x) * math.exp(-effect + float(rng.normal(0, 0.05)))
                pairs.append({"layout": f"x{x}-L{l}", "seed": s,
                              "drone": [min(d, LIMIT), d < LIMIT],
                              "ground": [min(g, LIMIT), g < LIMIT]})
        points.append({"x": x, "pairs": pairs})
    sums = [layout_sums(p["pairs"], deadline) for p in points]
    expected_points = []
    for p, s in zip(points, sums):
        t = s.sum(axis=0)
        expected_points.append({
            "ratio": t[0] / t[1],
            "p_first": km_done_by([tuple(q["drone"]) for q in p["pairs"]], deadline),
            "p_second": km_done_by([tuple(q["ground"]) for q in p["pairs"]], deadline),
        })
    return {
        "name": name, "deadline_s": deadline, "points": points,
        "expected": {
            "points": expected_points,
            "rmst_ratio": crossing(xs, sums, g_ratio, seed + 1),
            "deadline": crossing(xs, sums, g_deadline, seed + 2),
        },
    }


cases = [
    # The drone team's time grows with the side, the ground team's with the area: the
    # ratio crosses 1 near 12 m; some ground runs hit the 3,000 s limit at 32 m.
    case("one_crossing", [4.0, 8.0, 16.0, 32.0], lambda x: 150 + 40 * x,
         lambda x: 60 + 3.5 * x * x, 15, 2, 1500.0, 0.15, 11),
    # The deadline probabilities cross too: the drone team's time is flat, the ground
    # team's grows past the 600 s deadline between 4 and 16 m.
    case("deadline_crossing", [4.0, 8.0, 16.0, 32.0], lambda x: 480.0,
         lambda x: 40 + 2.2 * x * x, 16, 2, 600.0, 0.2, 41),
    # The drone team is slower everywhere.
    case("no_crossing", [4.0, 8.0, 16.0], lambda x: 200 + 30 * x,
         lambda x: 100 + 20 * x, 12, 2, 900.0, 0.1, 21),
    # Close to 1 throughout with a wide spread between layouts: uncertain crossings.
    case("noisy", [4.0, 8.0, 12.0, 16.0, 24.0], lambda x: 400 + 2 * x,
         lambda x: 380 + 4 * x, 10, 1, 500.0, 0.35, 31),
]
print(json.dumps({"generator": "scripts/crossover_fixtures.py", "cases": cases}, indent=1))

#!/usr/bin/env python3
"""Reference values for server/src/domain/stats/survival.rs, from independent code.

Kaplan-Meier curve and its 95 % band (log(-log), Greenwood) and the RMST value from
lifelines; A12 from scipy's Mann-Whitney U; its DeLong interval and the RMST variance
(Klein & Moeschberger 4.5.3) written here in numpy from the textbook formulas. Run:

    python3 -m venv /tmp/v && /tmp/v/bin/pip install lifelines==0.30.0
    /tmp/v/bin/python scripts/stats_fixtures.py > server/src/domain/stats/survival_fixtures.json
"""
import json

import lifelines
import numpy as np
import scipy
from lifelines import KaplanMeierFitter
from lifelines.utils import restricted_mean_survival_time
from scipy.stats import mannwhitneyu, norm

Z = norm.ppf(0.975)
LATE = 1e12  # a censored run ranks after every event


def case(name, x, y, tau):
    t = np.array([o[0] for o in x], float)
    e = np.array([o[1] for o in x], bool)
    kmf = KaplanMeierFitter().fit(t, e)
    sf = kmf.survival_function_["KM_estimate"]
    ci = kmf.confidence_interval_survival_function_
    table = kmf.event_table
    steps = []
    for time in table.index[table["observed"] > 0]:
        s = float(sf.loc[time])
        lo, hi = (float(v) for v in ci.loc[time])
        band = not (np.isnan(lo) or np.isnan(hi)) and s > 0
        steps.append({"t": float(time), "survival": s,
                      "lower": lo if band else None, "upper": hi if band else None})
    rmst = float(restricted_mean_survival_time(kmf, t=tau))
    # Klein & Moeschberger: sum over event times <= tau of A_j^2 d_j / (n_j (n_j - d_j)).
    ev = table[(table["observed"] > 0) & (table.index <= tau)]
    times = list(ev.index) + [tau]
    svals = [float(sf.loc[u]) for u in ev.index]
    var = 0.0
    for j, u in enumerate(ev.index):
        area = sum(svals[k] * (times[k + 1] - times[k]) for k in range(j, len(svals)))
        n, d = float(ev.loc[u, "at_risk"]), float(ev.loc[u, "observed"])
        if n > d:
            var += area * area * d / (n * (n - d))
    # A12 = P(X < Y) + P(X = Y) / 2, censored ranked last.
    kx = np.array([o[0] if o[1] else LATE for o in x])
    ky = np.array([o[0] if o[1] else LATE for o in y])
    u_x = mannwhitneyu(kx, ky, alternative="two-sided").statistic  # pairs x > y, ties 1/2
    a12 = 1.0 - u_x / (len(kx) * len(ky))
    psi = (kx[:, None] < ky[None, :]) + 0.5 * (kx[:, None] == ky[None, :])
    v10, v01 = psi.mean(axis=1), psi.mean(axis=0)
    se = np.sqrt(v10.var(ddof=1) / len(kx) + v01.var(ddof=1) / len(ky))
    return {"name": name, "x": x, "y": y, "tau": tau, "km_x": steps, "rmst_x": rmst,
            "rmst_x_variance": var, "a12": float(a12),
            "a12_ci95": [max(0.0, a12 - Z * se), min(1.0, a12 + Z * se)]}


rng = np.random.default_rng(7)
uav = [[round(float(v), 3), True] for v in rng.normal(62.0, 4.0, 20)]
uav[3] = [600.0, False]
slam = [[round(float(v), 3), True] for v in rng.uniform(150.0, 590.0, 6)] + [[600.0, False]] * 10 \
    + [[round(float(v), 3), False] for v in rng.uniform(100.0, 400.0, 4)]
cases = [
    case("textbook", [[1, True], [2, False], [3, True], [3, True], [4, False], [6, True], [7, False]],
         [[2, True], [5, True], [5, False], [8, True]], 8.0),
    case("all done, ties", [[5, True], [5, True], [7, True], [9, True], [9, True], [9, True]],
         [[5, True], [6, True], [9, True]], 10.0),
    case("mission times", uav, slam, 600.0),
]
print(json.dumps({"generator": "scripts/stats_fixtures.py",
                  "lifelines": lifelines.__version__, "scipy": scipy.__version__,
                  "numpy": np.__version__, "cases": cases}, indent=1))

//! The crossover: along one numeric axis of a sweep (arena side, rocks per m², victims, …),
//! where the paired RMST ratio of two teams (first ÷ second, the drone team's times
//! divided when one side flies drones) crosses 1, with its uncertainty; and the same for
//! the probability of reaching everyone within a deadline.
//!
//! # Method
//! - **Per point** (one axis value): the pairs of the two teams' runs on the same layouts
//!   with the same seeds (`super::pairs_of`), their paired RMST ratio
//!   `mean(min(T₁, τ)) / mean(min(T₂, τ))` with its layout-bootstrap interval
//!   ([`super::paired::paired`]; τ is the point's own restriction), and each side's
//!   probability of full rescue within the deadline ([`super::deadline::within`]).
//! - **Crossings of a curve** `g(x)` through 0 — `g = ln ratio` for the RMST ratio,
//!   `g = P₁ − P₂` for the deadline probabilities — between consecutive axis values: points
//!   where `g` is undefined or exactly 0 are set aside, and wherever two consecutive
//!   remaining points have opposite signs the crossing is interpolated linearly in `g`
//!   between them (`x₁ + (x₂ − x₁) · g₁ / (g₁ − g₂)`). Its **direction** is the side on
//!   which the first team is better (faster: `g < 0` for the ratio; likelier: `g > 0` for
//!   the deadline): `above` or `below` the crossing.
//! - **Its interval, by resampling layouts**: [`super::paired::BOOTSTRAP_RESAMPLES`] times
//!   from a fixed seed, each point's layouts are drawn with replacement (independently per
//!   point, every pair of a drawn layout with it; τ kept), `g` is recomputed at every point
//!   and so are its crossings. A resample's crossing is the one of the estimate's
//!   direction nearest the estimate; a resample with none counts in `no_crossing_share`.
//!   The interval is the 2.5 % and 97.5 % quantiles of the resamples' crossings (numpy's
//!   default quantiles). For the deadline the resampled `P` is the share of pairs done by
//!   the deadline, which is the Kaplan–Meier estimate whenever no run stopped before the
//!   deadline (what the requests enforce).
//! - What a single number would hide is said in words and as a warning code: no crossing
//!   in the range (`no_crossover`), more than one (`several_crossovers`), both points
//!   beside the crossing with ratio intervals that include 1 (`crossover_uncertain`),
//!   points without a ratio (`points_without_ratio`), points where the second side never
//!   rescued everyone (`ratio_is_a_bound`).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::deadline::{Within, within};
use super::paired::{
    BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, Pair, paired, quantile, restricted, restriction,
};
use super::verdict::Warning;

/// Which side of a crossing the first team is better on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Better above the crossing (at larger axis values).
    Above,
    /// Better below it.
    Below,
}

/// Where a curve crosses (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Crossing {
    /// The axis value of the crossing when the estimate crosses exactly once in the range.
    pub value: Option<f64>,
    /// Its 95 % layout-bootstrap interval (null without a single crossing, or when fewer
    /// than 2 resamples cross).
    pub ci95: Option<[f64; 2]>,
    /// The side on which the first team is better, with a single crossing.
    pub direction: Option<Direction>,
    /// Every crossing of the estimate in the range, ascending.
    pub crossings: Vec<f64>,
    /// Share of the resamples with no crossing (of the estimate's direction, when it has
    /// a single crossing; of any, otherwise); null when no point could be resampled.
    pub no_crossing_share: Option<f64>,
}

/// One axis value's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisPoint {
    /// The axis value.
    pub x: f64,
    /// Pairs (layout, seed) of the two teams.
    pub pairs: usize,
    /// Distinct layouts among them.
    pub layouts: usize,
    /// Paired RMST ratio first ÷ second; null without pairs or with a second side of 0.
    pub ratio: Option<f64>,
    /// Its 95 % layout-bootstrap interval (null with one layout).
    pub ratio_ci95: Option<[f64; 2]>,
    /// Whether no run of the second side rescued everyone (the ratio is then a bound).
    pub second_never_done: bool,
    /// The first side's probability of full rescue within the deadline.
    pub first_within: Option<Within>,
    /// The second side's.
    pub second_within: Option<Within>,
}

/// The crossover of two teams along an axis (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Crossover {
    /// Per axis value, ascending.
    pub points: Vec<AxisPoint>,
    /// Where the RMST ratio crosses 1.
    pub rmst_ratio: Crossing,
    /// The deadline of the deadline view, s.
    pub deadline_s: f64,
    /// Where the two probabilities of full rescue within the deadline cross.
    pub deadline: Crossing,
    /// What the reader must know (module docs).
    pub warnings: Vec<Warning>,
    /// The finding in words, first thing a reader sees.
    pub sentence: String,
}

/// How the sentences name things.
#[derive(Debug, Clone, Copy)]
pub struct Words<'a> {
    /// The two sides (e.g. "the drone team (uav_ugv)", "the ground team (explorer_ugv)").
    pub sides: [&'a str; 2],
    /// The axis in words ("arena side").
    pub axis: &'a str,
    /// Its unit ("m"; "" for none).
    pub unit: &'a str,
}

/// Per layout of a point: (first's restricted times, second's, pairs, first done by the
/// deadline, second done by it).
#[derive(Debug, Clone, Copy, Default)]
struct LayoutSums {
    first: f64,
    second: f64,
    pairs: usize,
    first_done: usize,
    second_done: usize,
}

impl std::ops::AddAssign for LayoutSums {
    fn add_assign(&mut self, o: Self) {
        self.first += o.first;
        self.second += o.second;
        self.pairs += o.pairs;
        self.first_done += o.first_done;
        self.second_done += o.second_done;
    }
}

impl LayoutSums {
    /// `ln(first ÷ second)`, undefined when either side is 0.
    fn log_ratio(&self) -> Option<f64> {
        (self.first > 0.0 && self.second > 0.0).then(|| (self.first / self.second).ln())
    }
    /// `P₁ − P₂` of the shares done by the deadline.
    fn deadline_gap(&self) -> Option<f64> {
        (self.pairs > 0)
            .then(|| (self.first_done as f64 - self.second_done as f64) / self.pairs as f64)
    }
}

fn layout_sums(pairs: &[Pair], deadline_s: f64) -> Vec<LayoutSums> {
    let tau = restriction(pairs);
    let by = |o: super::survival::Observation| usize::from(o.event && o.time <= deadline_s);
    let mut out: std::collections::BTreeMap<&str, LayoutSums> = Default::default();
    for p in pairs {
        *out.entry(&p.layout).or_default() += LayoutSums {
            first: restricted(p.drone, tau),
            second: restricted(p.ground, tau),
            pairs: 1,
            first_done: by(p.drone),
            second_done: by(p.ground),
        };
    }
    out.into_values().collect()
}

/// Every crossing of `g` through 0 along ascending `x` (module docs), each with the sign
/// of `g` after it (`true`: positive above).
fn crossings(x: &[f64], g: &[Option<f64>]) -> Vec<(f64, bool)> {
    let kept: Vec<(f64, f64)> = x
        .iter()
        .zip(g)
        .filter_map(|(&x, g)| g.filter(|g| *g != 0.0 && g.is_finite()).map(|g| (x, g)))
        .collect();
    kept.windows(2)
        .filter(|w| (w[0].1 < 0.0) != (w[1].1 < 0.0))
        .map(|w| {
            let ((x1, g1), (x2, g2)) = (w[0], w[1]);
            (x1 + (x2 - x1) * g1 / (g1 - g2), g2 > 0.0)
        })
        .collect()
}

/// The crossing of one curve, `g` of each point's summed layouts; `better_positive`:
/// the first team is better where `g > 0`.
fn crossing_of(
    x: &[f64],
    sums: &[Vec<LayoutSums>],
    g: fn(&LayoutSums) -> Option<f64>,
    better_positive: bool,
    salt: u64,
) -> Crossing {
    let total = |v: &[LayoutSums]| {
        v.iter().fold(LayoutSums::default(), |mut a, s| {
            a += *s;
            a
        })
    };
    let estimate: Vec<Option<f64>> = sums.iter().map(|v| g(&total(v))).collect();
    let found = crossings(x, &estimate);
    let single = match found.as_slice() {
        [(c, positive_above)] => Some((*c, *positive_above)),
        _ => None,
    };
    let direction = single.map(|(_, positive_above)| {
        if positive_above == better_positive {
            Direction::Above
        } else {
            Direction::Below
        }
    });
    let resampled = sums.iter().any(|v| !v.is_empty());
    let (mut hits, mut misses) = (Vec::with_capacity(BOOTSTRAP_RESAMPLES), 0usize);
    if resampled {
        let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED ^ salt);
        let mut g_b = vec![None; sums.len()];
        for _ in 0..BOOTSTRAP_RESAMPLES {
            for (slot, v) in g_b.iter_mut().zip(sums) {
                let mut s = LayoutSums::default();
                for _ in 0..v.len() {
                    s += v[rng.random_range(0..v.len())];
                }
                *slot = if v.is_empty() { None } else { g(&s) };
            }
            let b = crossings(x, &g_b);
            let pick = match single {
                Some((c, up)) => b
                    .iter()
                    .filter(|(_, u)| *u == up)
                    .map(|(v, _)| *v)
                    .min_by(|a, b| (a - c).abs().total_cmp(&(b - c).abs())),
                None => b.first().map(|(v, _)| *v),
            };
            match pick {
                Some(v) => hits.push(v),
                None => misses += 1,
            }
        }
    }
    hits.sort_by(f64::total_cmp);
    let ci95 = match (single, hits.len() >= 2) {
        (Some(_), true) => Some([
            quantile(&hits, 0.025).unwrap_or(f64::NAN),
            quantile(&hits, 0.975).unwrap_or(f64::NAN),
        ]),
        _ => None,
    };
    Crossing {
        value: single.map(|(c, _)| c),
        ci95,
        direction,
        crossings: found.iter().map(|(c, _)| *c).collect(),
        no_crossing_share: resampled.then(|| misses as f64 / BOOTSTRAP_RESAMPLES as f64),
    }
}

fn fmt_x(x: f64, unit: &str) -> String {
    let v = if x.abs() >= 100.0 || x.fract() == 0.0 {
        format!("{x:.0}")
    } else if x.abs() >= 10.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.2}")
    };
    if unit.is_empty() {
        v
    } else {
        format!("{v} {unit}")
    }
}

fn pct(p: f64) -> String {
    format!("{:.0} %", 100.0 * p)
}

/// The crossover of `points` (axis value, the pairs there: `drone` the first side,
/// `ground` the second), the deadline view at `deadline_s` (module docs).
pub fn crossover(points: &[(f64, Vec<Pair>)], deadline_s: f64, words: Words<'_>) -> Crossover {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    let x: Vec<f64> = order.iter().map(|&i| points[i].0).collect();
    let sums: Vec<Vec<LayoutSums>> = order
        .iter()
        .map(|&i| layout_sums(&points[i].1, deadline_s))
        .collect();
    let figures: Vec<AxisPoint> = order
        .iter()
        .zip(&sums)
        .map(|(&i, s)| {
            let (x, pairs) = (&points[i].0, &points[i].1);
            let p = paired(pairs);
            let side = |f: fn(&Pair) -> super::survival::Observation| {
                within(&pairs.iter().map(f).collect::<Vec<_>>(), deadline_s)
            };
            AxisPoint {
                x: *x,
                pairs: pairs.len(),
                layouts: s.len(),
                ratio: p.as_ref().and_then(|p| p.ratio),
                ratio_ci95: p.as_ref().and_then(|p| p.ratio_ci95),
                second_never_done: p.as_ref().is_some_and(|p| p.ground_never_done),
                first_within: side(|p| p.drone),
                second_within: side(|p| p.ground),
            }
        })
        .collect();
    let rmst_ratio = crossing_of(&x, &sums, LayoutSums::log_ratio, false, 1);
    let deadline = crossing_of(&x, &sums, LayoutSums::deadline_gap, true, 2);
    let (warnings, sentence) = describe(&figures, &rmst_ratio, &deadline, deadline_s, words);
    Crossover {
        points: figures,
        rmst_ratio,
        deadline_s,
        deadline,
        warnings,
        sentence,
    }
}

fn describe(
    points: &[AxisPoint],
    ratio: &Crossing,
    deadline: &Crossing,
    deadline_s: f64,
    w: Words<'_>,
) -> (Vec<Warning>, String) {
    let [first, second] = w.sides;
    let x = |v: f64| fmt_x(v, w.unit);
    let mut warnings = Vec::new();
    let mut warn = |code: &str, message: String| {
        warnings.push(Warning {
            code: code.into(),
            message,
        })
    };
    let missing: Vec<String> = points
        .iter()
        .filter(|p| p.ratio.is_none())
        .map(|p| x(p.x))
        .collect();
    if !missing.is_empty() {
        warn(
            "points_without_ratio",
            format!(
                "No paired RMST ratio at {} {} (no pairs of the two teams there yet): \
                 the curve skips them.",
                w.axis,
                missing.join(", ")
            ),
        );
    }
    let bounds: Vec<String> = points
        .iter()
        .filter(|p| p.ratio.is_some() && p.second_never_done)
        .map(|p| x(p.x))
        .collect();
    if !bounds.is_empty() {
        warn(
            "ratio_is_a_bound",
            format!(
                "At {} {} {second} never rescued everyone within the time limit: the ratio \
                 there is a bound (its times are the limit), not an estimate.",
                w.axis,
                bounds.join(", ")
            ),
        );
    }
    let with: Vec<&AxisPoint> = points.iter().filter(|p| p.ratio.is_some()).collect();
    let range = match (with.first(), with.last()) {
        (Some(a), Some(b)) => format!("from {} to {}", x(a.x), x(b.x)),
        _ => String::new(),
    };
    let sentence = if with.len() < 2 {
        warn(
            "no_crossover",
            format!(
                "Fewer than two values of {} have a ratio: no crossover can be located.",
                w.axis
            ),
        );
        format!(
            "Not enough points yet to say where {first} starts to pay off along {}.",
            w.axis
        )
    } else if let (Some(c), Some(dir)) = (ratio.value, ratio.direction) {
        let (better, worse) = match dir {
            Direction::Above => ("above", "below"),
            Direction::Below => ("below", "above"),
        };
        let ci = ratio.ci95.map_or(String::new(), |[lo, hi]| {
            format!(" (95 % interval {}–{})", fmt_x(lo, ""), x(hi))
        });
        let share = ratio
            .no_crossing_share
            .filter(|s| *s > 0.0)
            .map_or(String::new(), |s| {
                format!(
                    "; in {} of layout resamples it does not cross in the range",
                    pct(s)
                )
            });
        // The points beside the crossing: both intervals including 1 leave it unresolved.
        let beside: Vec<&&AxisPoint> = with
            .windows(2)
            .find(|p| p[0].x <= c && c <= p[1].x)
            .map(|p| vec![&p[0], &p[1]])
            .unwrap_or_default();
        if beside.len() == 2
            && beside
                .iter()
                .all(|p| p.ratio_ci95.is_some_and(|[lo, hi]| lo <= 1.0 && 1.0 <= hi))
        {
            warn(
                "crossover_uncertain",
                format!(
                    "Both points beside the crossover ({} {} and {}) have ratio intervals \
                     that include 1: these layouts do not resolve where it crosses.",
                    w.axis,
                    x(beside[0].x),
                    x(beside[1].x)
                ),
            );
        }
        format!(
            "{} is faster than {second} {better} {} {}{ci}, and slower {worse} it{share}.",
            capitalise(first),
            w.axis,
            x(c)
        )
    } else if ratio.crossings.is_empty() {
        let faster = with.iter().all(|p| p.ratio.is_some_and(|r| r <= 1.0));
        let (lo, hi) = with
            .iter()
            .filter_map(|p| p.ratio)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
                (a.min(r), b.max(r))
            });
        warn(
            "no_crossover",
            format!(
                "The RMST ratio stays {} 1 at every {} {range}: no crossover in the range.",
                if faster { "at or below" } else { "above" },
                w.axis
            ),
        );
        format!(
            "{} is {} than {second} at every {} {range} (RMST ratio {:.2} to {:.2}): \
             no crossover in this range.",
            capitalise(first),
            if faster { "faster" } else { "slower" },
            w.axis,
            lo,
            hi
        )
    } else {
        let at: Vec<String> = ratio.crossings.iter().map(|&c| x(c)).collect();
        warn(
            "several_crossovers",
            format!(
                "The RMST ratio crosses 1 {} times along {} (at {}): no single crossover.",
                at.len(),
                w.axis,
                at.join(", ")
            ),
        );
        format!(
            "The RMST ratio of {first} to {second} crosses 1 {} times along {} (at {}): \
             no single value where {first} starts to pay off.",
            at.len(),
            w.axis,
            at.join(", ")
        )
    };
    let deadline_words = match (deadline.value, deadline.direction) {
        (Some(c), Some(dir)) => format!(
            " Within {}, {first} is likelier to reach everyone {} {} {}{}.",
            fmt_x(deadline_s, "s"),
            match dir {
                Direction::Above => "above",
                Direction::Below => "below",
            },
            w.axis,
            x(c),
            deadline.ci95.map_or(String::new(), |[lo, hi]| format!(
                " (95 % interval {}–{})",
                fmt_x(lo, ""),
                x(hi)
            ))
        ),
        _ => String::new(),
    };
    (warnings, format!("{sentence}{deadline_words}"))
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests;

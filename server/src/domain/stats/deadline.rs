//! The deadline view: the probability that a team reaches everyone within a deadline
//! (`deadline_s`, e.g. 3,600 s for the golden hour), with its interval.
//!
//! # Method
//! Every run is one observation of its time to full rescue (`super::full_rescue`: done at
//! its mission time, or not done by its time limit). The probability of being done by
//! the deadline `d` is the Kaplan–Meier estimate `F(d) = 1 − S(d)` of those observations
//! ([`super::survival::kaplan_meier`]), `S(d)` the curve's value at its last step at or
//! before `d` (1 before the first). Its 95 % interval is the curve's own (log(−log)
//! transform, Greenwood's variance: `[1 − S_hi, 1 − S_lo]`).
//!
//! Where that band is undefined — no run done by `d` (`S = 1`) or every run done
//! (`S = 0`) — the interval is the Wilson interval of the count done by `d` among the
//! runs ([`super::wilson`]). With every run's limit at or after `d` (what the requests
//! enforce: a deadline is at most the time limit) nobody is censored before `d`, the
//! Kaplan–Meier estimate *is* that count's proportion, and Wilson's is the usual
//! interval of a proportion at its edges.
//!
//! A deadline beyond some run's time limit asks what the runs cannot say (a run stopped
//! before it): the estimate is then still the curve's, and [`Within::beyond_limits`]
//! is set so callers can say so.

use serde::{Deserialize, Serialize};

use super::survival::{Observation, kaplan_meier};
use super::wilson;

/// The probability of full rescue within a deadline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Within {
    /// The deadline, s.
    pub deadline_s: f64,
    /// Runs counted.
    pub n: usize,
    /// Runs that reached everyone by the deadline.
    pub done: usize,
    /// Kaplan–Meier probability of reaching everyone by the deadline.
    pub probability: f64,
    /// Its 95 % interval (module docs).
    pub ci95: [f64; 2],
    /// Whether some run stopped (its time limit) before the deadline without reaching
    /// everyone: the estimate then leans on the runs that went on.
    pub beyond_limits: bool,
}

/// The probability of full rescue within `deadline_s` of `obs` (module docs); `None`
/// without finite observations or with a deadline that is not a positive number.
pub fn within(obs: &[Observation], deadline_s: f64) -> Option<Within> {
    if !(deadline_s.is_finite() && deadline_s > 0.0) {
        return None;
    }
    let obs: Vec<Observation> = obs.iter().filter(|o| o.time.is_finite()).copied().collect();
    if obs.is_empty() {
        return None;
    }
    let n = obs.len();
    let done = obs
        .iter()
        .filter(|o| o.event && o.time <= deadline_s)
        .count();
    let curve = kaplan_meier(&obs);
    let step = curve.iter().take_while(|s| s.t <= deadline_s).last();
    let survival = step.map_or(1.0, |s| s.survival);
    let band = step
        .and_then(|s| s.ci95)
        .filter(|_| survival > 0.0 && survival < 1.0)
        .map(|[lo, hi]| [1.0 - hi, 1.0 - lo]);
    let ci95 = band.or_else(|| wilson(done, n))?;
    Some(Within {
        deadline_s,
        n,
        done,
        probability: 1.0 - survival,
        ci95,
        beyond_limits: obs.iter().any(|o| !o.event && o.time < deadline_s),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(v: &[(f64, bool)]) -> Vec<Observation> {
        v.iter()
            .map(|&(time, event)| Observation { time, event })
            .collect()
    }

    /// Six runs, limit 600 s: done at 100, 200, 300, 400; two not done (censored at 600).
    /// By 250 s: 2 of 6 → 1/3, the curve's band; by 50 s: none → Wilson(0, 6); by 600 s:
    /// 4 of 6.
    #[test]
    fn within_a_deadline_by_hand() {
        let o = obs(&[
            (100.0, true),
            (200.0, true),
            (300.0, true),
            (400.0, true),
            (600.0, false),
            (600.0, false),
        ]);
        let w = within(&o, 250.0).unwrap();
        assert_eq!((w.n, w.done), (6, 2));
        assert!((w.probability - 1.0 / 3.0).abs() < 1e-12);
        let step = kaplan_meier(&o)[1];
        let [lo, hi] = step.ci95.unwrap();
        assert_eq!(w.ci95, [1.0 - hi, 1.0 - lo]);
        assert!(w.ci95[0] < w.probability && w.probability < w.ci95[1]);
        assert!(!w.beyond_limits);

        let none = within(&o, 50.0).unwrap();
        assert_eq!((none.done, none.probability), (0, 0.0));
        assert_eq!(Some(none.ci95), wilson(0, 6));

        let all = within(&o, 600.0).unwrap();
        assert!((all.probability - 4.0 / 6.0).abs() < 1e-12);
        // Beyond the runs' limits the estimate stays the curve's, and says so.
        let past = within(&o, 900.0).unwrap();
        assert!(past.beyond_limits && (past.probability - all.probability).abs() < 1e-12);
    }

    #[test]
    fn every_run_done_has_the_wilson_interval_and_bad_deadlines_have_none() {
        let o = obs(&[(10.0, true), (20.0, true), (30.0, true)]);
        let w = within(&o, 30.0).unwrap();
        assert_eq!((w.done, w.probability), (3, 1.0));
        assert_eq!(Some(w.ci95), wilson(3, 3));
        assert_eq!(within(&o, 0.0), None);
        assert_eq!(within(&o, f64::NAN), None);
        assert_eq!(within(&[], 10.0), None);
    }

    /// With censoring before the deadline the estimate is Kaplan–Meier's, not the count's:
    /// done at 10; censored at 15; done at 20; censored at 30 (of 4): S(20) = (3/4)(1/2)
    /// = 3/8, so 5/8 where the count says 2/4.
    #[test]
    fn censoring_before_the_deadline_is_kaplan_meier() {
        let o = obs(&[(10.0, true), (15.0, false), (20.0, true), (30.0, false)]);
        let w = within(&o, 25.0).unwrap();
        assert!(
            (w.probability - 5.0 / 8.0).abs() < 1e-12,
            "{}",
            w.probability
        );
        assert_eq!(w.done, 2);
        assert!(w.beyond_limits);
    }
}

//! The UAV's battery (docs/model.md §3.5): usable flight time per battery, a reserve, the
//! return to the take-off pad when what is left falls to the time home, the swap on the
//! pad and the resumption of the coverage path where it broke off.
//!
//! # The model
//! - A battery lasts [`Battery::flight_s`] seconds of flight, whatever the manoeuvre
//!   (default 1,860 s: the DJI Mavic 2 Pro's published maximum flight time, 31 min at a
//!   steady 25 km/h without wind; DJI, *Mavic 2 Pro/Zoom User Manual* v2.0, 2018,
//!   "Specifications: Aircraft: Max Flight Time (no wind) 31 minutes"). It drains while
//!   the motors run (from the first step) and not on the pad with the motors off.
//! - The UAV must land with [`Battery::reserve_fraction`] of a battery left (default 0.2:
//!   the common practice of landing a lithium-polymer pack at 20–30 %, for the pack's
//!   life and because the spec's figure is for still air; the Mavic's own hover time is
//!   29 min, 6 % less, well inside it).
//! - Each step of its path (and while it hovers after it), it estimates the time home from
//!   its GPS position ([`time_home_s`]: the horizontal distance to its pad at
//!   [`RETURN_SPEED_M_S`], the descent at [`DESCENT_SPEED_M_S`], both from this
//!   airframe's simulated flight, times [`RETURN_MARGIN`], plus [`LANDING_S`]); when the
//!   battery left above the reserve falls to it, it breaks off (`battery_low_return`).
//! - Home: it flies to the point above its take-off point at the altitude of the
//!   waypoint it was flying to, descends onto the take-off point (only while within
//!   [`LAND_XY`] of it horizontally: arriving at cruise speed it overshoots, and holds its
//!   altitude until it is back), and with the horizontal error below [`LAND_XY`] and the
//!   altitude error below [`LAND_Z`] it stops its motors
//!   (`landed_for_swap`). The battery is swapped in [`Battery::swap_s`] (default 120 s:
//!   motors off, the pack out and a fresh one in, power up and the pre-flight checks of a
//!   field crew; a choice, not a published figure), then (`swap_done`) it climbs to that
//!   altitude over the pad, flies back to the point where it broke off, and goes on to
//!   the waypoint it was flying to, so no part of its lane is skipped.
//! - After its path is flown it hovers at the last waypoint as before; when its battery
//!   runs low there it goes home and lands for good (`landed`).
//! - [`check_path`] refuses a battery too short to reach the farthest waypoint of a path
//!   and come back with the reserve left (a UAV that could never get past it).
//!
//! With `endurance: "none"` ([`Endurance::Unlimited`]) none of this runs: the study's
//! model, whose flights last about 71 s.

use serde::{Deserialize, Serialize};

use crate::world::STEP_S;

/// The DJI Mavic 2 Pro's published maximum flight time, s (31 min, no wind, 25 km/h).
pub const MAVIC_2_PRO_FLIGHT_S: f64 = 1860.0;
/// Default share of a battery left on landing.
pub const DEFAULT_RESERVE_FRACTION: f64 = 0.2;
/// Default battery swap on the pad, s.
pub const DEFAULT_SWAP_S: f64 = 120.0;
/// Longest `flight_s`, s (six hours: the longest mission).
pub const MAX_FLIGHT_S: f64 = 21_600.0;
/// Largest `reserve_fraction`.
pub const MAX_RESERVE_FRACTION: f64 = 0.9;
/// Longest `swap_s`, s.
pub const MAX_SWAP_S: f64 = 3600.0;
/// Horizontal speed the time home is planned with, m/s: three quarters of the simulated
/// airframe's cruise on a long leg (about 1.3 m/s), so that the estimate errs long
/// (`tests/endurance.rs` checks it).
pub const RETURN_SPEED_M_S: f64 = 1.0;
/// Descent speed the time home is planned with, m/s: about the simulated airframe's own
/// from 2 m onto the pad, settling included (the same check).
pub const DESCENT_SPEED_M_S: f64 = 0.3;
/// Factor on the flight home (gusts, the turn towards home, braking).
pub const RETURN_MARGIN: f64 = 1.25;
/// Added to the time home for stopping over the pad and settling onto it, s (the damped
/// approach's last metres, which the speed alone does not count, and the landing).
pub const LANDING_S: f64 = 20.0;
/// Integral gain of the landing's horizontal error, s⁻¹: the position law alone holds a
/// gust's push as an offset of some 0.15–0.3 m (it has no integral); over 4 s the landing
/// leans into it.
pub const LAND_HOLD_K: f64 = 0.25;
/// The landing integrates only within this distance of the take-off point, m.
pub const LAND_HOLD_ZONE_M: f64 = 0.6;
/// Largest correction of the landing's integral, m.
pub const LAND_HOLD_MAX_M: f64 = 0.5;
/// Horizontal tolerance of the points over the pad (the end of the flight home, where
/// the landing's own test takes over, and of the climb), m.
pub const OVER_PAD_XY: f64 = 0.5;
/// Horizontal tolerance of the landing test, m; it descends only within it. Gusts push
/// the hovering airframe about by some 0.15 m (its position law has no integral); within
/// 0.25 m of the take-off point it is still on the study's 0.6 m pad (whose centre is
/// 0.1 m from it).
pub const LAND_XY: f64 = 0.25;
/// Altitude tolerance of the landing test, m.
pub const LAND_Z: f64 = 0.05;

/// One battery of a UAV: what `endurance` holds when it is on. Absent members take the
/// Mavic 2 Pro defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Battery {
    /// Flight time of a full battery, s (default 1,860: the Mavic 2 Pro's 31 min).
    /// Range > 0 to 21,600.
    pub flight_s: f64,
    /// Share of a battery the UAV keeps for landing (default 0.2). Range 0 to 0.9.
    pub reserve_fraction: f64,
    /// Time on the pad to swap the battery, s (default 120). Range 0 to 3,600.
    pub swap_s: f64,
}

impl Battery {
    /// The study's airframe, DJI Mavic 2 Pro: 31 min, a 20 % reserve, a 120 s swap.
    pub const MAVIC_2_PRO: Battery = Battery {
        flight_s: MAVIC_2_PRO_FLIGHT_S,
        reserve_fraction: DEFAULT_RESERVE_FRACTION,
        swap_s: DEFAULT_SWAP_S,
    };

    /// The reserve, s.
    pub fn reserve_s(&self) -> f64 {
        self.reserve_fraction * self.flight_s
    }

    /// `Err((field, message))` naming the first out-of-range member (`endurance.flight_s`,
    /// …).
    pub fn check(&self) -> Result<(), (String, String)> {
        let bad = |f: &str, m: String| Err((format!("endurance.{f}"), m));
        if !(self.flight_s.is_finite() && self.flight_s > 0.0 && self.flight_s <= MAX_FLIGHT_S) {
            return bad(
                "flight_s",
                format!("must be a finite number > 0 and at most {MAX_FLIGHT_S} s"),
            );
        }
        if !(self.reserve_fraction.is_finite()
            && (0.0..=MAX_RESERVE_FRACTION).contains(&self.reserve_fraction))
        {
            return bad(
                "reserve_fraction",
                format!("must be a finite number from 0 to {MAX_RESERVE_FRACTION}"),
            );
        }
        if !(self.swap_s.is_finite() && (0.0..=MAX_SWAP_S).contains(&self.swap_s)) {
            return bad(
                "swap_s",
                format!("must be a finite number from 0 to {MAX_SWAP_S} s"),
            );
        }
        Ok(())
    }
}

impl Default for Battery {
    fn default() -> Self {
        Battery::MAVIC_2_PRO
    }
}

/// The UAVs' endurance (`MissionOptions::endurance`): in JSON `"none"` (unlimited) or a
/// [`Battery`] object, each member optional.
///
/// ```
/// use sim_core::{Battery, Endurance};
/// let e: Endurance = serde_json::from_str(r#"{"flight_s": 600}"#).unwrap();
/// assert_eq!(e, Endurance::Battery(Battery { flight_s: 600.0, ..Battery::MAVIC_2_PRO }));
/// assert_eq!(serde_json::from_str::<Endurance>(r#""none""#).unwrap(), Endurance::Unlimited);
/// assert_eq!(serde_json::to_string(&Endurance::Unlimited).unwrap(), r#""none""#);
/// assert_eq!(Endurance::default(), Endurance::Battery(Battery::MAVIC_2_PRO));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Endurance {
    /// An unlimited battery (`"none"`): the study's model.
    Unlimited,
    /// Every UAV flies on batteries like this one, each its own.
    Battery(Battery),
}

impl Default for Endurance {
    fn default() -> Self {
        Endurance::Battery(Battery::MAVIC_2_PRO)
    }
}

impl Endurance {
    /// The battery, if one is modelled.
    pub fn battery(&self) -> Option<Battery> {
        match self {
            Endurance::Unlimited => None,
            Endurance::Battery(b) => Some(*b),
        }
    }

    /// `Err((field, message))` naming the first bad member.
    pub fn check(&self) -> Result<(), (String, String)> {
        match self {
            Endurance::Unlimited => Ok(()),
            Endurance::Battery(b) => b.check(),
        }
    }
}

impl Serialize for Endurance {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Endurance::Unlimited => s.serialize_str("none"),
            Endurance::Battery(b) => b.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Endurance {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Endurance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "\"none\" (an unlimited battery) or an object {\"flight_s\", \
                     \"reserve_fraction\", \"swap_s\"}",
                )
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Endurance, E> {
                if v == "none" {
                    Ok(Endurance::Unlimited)
                } else {
                    Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
                }
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<Endurance, A::Error> {
                Battery::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(Endurance::Battery)
            }
        }
        d.deserialize_any(V)
    }
}

/// The time a UAV at `p` needs to reach its take-off point `pad` and land, s, as it plans
/// it: horizontal distance at [`RETURN_SPEED_M_S`] and descent at [`DESCENT_SPEED_M_S`],
/// times [`RETURN_MARGIN`], plus [`LANDING_S`].
pub fn time_home_s(p: [f64; 3], pad: [f64; 3]) -> f64 {
    let d = (p[0] - pad[0]).hypot(p[1] - pad[1]);
    let dz = (p[2] - pad[2]).max(0.0);
    RETURN_MARGIN * (d / RETURN_SPEED_M_S + dz / DESCENT_SPEED_M_S) + LANDING_S
}

/// Can a UAV taking off at `pad` fly `path` on `battery`? `Err(message)` when a waypoint
/// is too far to reach on a fresh battery and come back with the reserve left (the time
/// out taken as the time home).
pub fn check_path(battery: &Battery, pad: [f64; 3], path: &[[f64; 3]]) -> Result<(), String> {
    let Some((far, need)) = path
        .iter()
        .map(|&w| (w, 2.0 * time_home_s(w, pad)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return Ok(());
    };
    let reserve = battery.reserve_s();
    if need + reserve < battery.flight_s {
        return Ok(());
    }
    let d = (far[0] - pad[0]).hypot(far[1] - pad[1]);
    Err(format!(
        "a battery of {} s is too short: the waypoint ({:.2}, {:.2}, {:.2}) is {d:.1} m from \
         the take-off point, about {:.0} s out and back (planned at {RETURN_SPEED_M_S} m/s \
         with a {RETURN_MARGIN}× margin), and the reserve is {reserve:.0} s; give more than \
         {:.0} s, or endurance \"none\"",
        battery.flight_s,
        far[0],
        far[1],
        far[2],
        need,
        (need / (1.0 - battery.reserve_fraction)).ceil()
    ))
}

/// Where a UAV is in its battery's cycle. `resume`: the point where it broke off its
/// path (`None`: the path was flown, it goes home for good).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sortie {
    /// On its path (or hovering after it): the waypoint follower flies.
    Coverage,
    /// Battery low: flying to the point above its take-off point.
    Returning {
        /// Where to resume.
        resume: Option<[f64; 3]>,
    },
    /// Descending onto its take-off point.
    Landing {
        /// Where to resume.
        resume: Option<[f64; 3]>,
    },
    /// On the pad, motors off, the battery being swapped.
    Swapping {
        /// Where to resume.
        resume: [f64; 3],
        /// Steps of the swap still to go.
        left: u64,
    },
    /// A fresh battery: climbing over the pad to the altitude of `resume`.
    TakingOff {
        /// Where to resume.
        resume: [f64; 3],
    },
    /// Flying back to where it broke off.
    Resuming {
        /// Where to resume.
        resume: [f64; 3],
    },
    /// Landed for good after its path, motors off.
    Landed,
}

/// What the flight stack does this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Follow the coverage path (the waypoint follower's step).
    Follow,
    /// Fly to this target, the follower paused.
    FlyTo([f64; 3]),
    /// Motors off (on the pad).
    MotorsOff,
}

/// A change of the battery cycle worth an event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Transition {
    /// The battery left fell to the time home: going home (`battery_low_return`).
    LowReturn,
    /// Landed with the motors off for a swap (`landed_for_swap`).
    LandedForSwap,
    /// A fresh battery in (`swap_done`).
    SwapDone,
}

/// One UAV's battery and its cycle.
#[derive(Debug, Clone)]
pub struct BatteryCycle {
    battery: Battery,
    /// Take-off point (the start position), where it lands.
    pad: [f64; 3],
    /// Steps flown on the battery in use.
    used_steps: u64,
    sortie: Sortie,
    swaps: u32,
    pad_steps: u64,
    min_soc: f64,
    /// The landing's integral of the horizontal error, m·s.
    landing_sum: [f64; 2],
}

impl BatteryCycle {
    /// A full battery, the UAV on its take-off point `pad`.
    pub fn new(battery: Battery, pad: [f64; 3]) -> Self {
        Self {
            battery,
            pad,
            used_steps: 0,
            sortie: Sortie::Coverage,
            swaps: 0,
            pad_steps: 0,
            min_soc: 1.0,
            landing_sum: [0.0; 2],
        }
    }

    /// Battery left, s of flight.
    pub fn left_s(&self) -> f64 {
        self.battery.flight_s - self.used_steps as f64 * STEP_S
    }

    /// State of charge, 0–1 (the share of a full battery left).
    pub fn soc(&self) -> f64 {
        (self.left_s() / self.battery.flight_s).max(0.0)
    }

    /// The phase of the cycle.
    pub fn sortie(&self) -> Sortie {
        self.sortie
    }

    /// Swaps so far.
    pub fn swaps(&self) -> u32 {
        self.swaps
    }

    /// Time on the pad for swaps so far, s.
    pub fn pad_s(&self) -> f64 {
        self.pad_steps as f64 * STEP_S
    }

    /// The lowest state of charge so far.
    pub fn min_soc(&self) -> f64 {
        self.min_soc
    }

    /// The phase's name for frames and events, `None` on the path (the follower's own).
    pub fn state_name(&self) -> Option<&'static str> {
        match self.sortie {
            Sortie::Coverage => None,
            Sortie::Returning { .. } => Some("returning"),
            Sortie::Landing { .. } => Some("landing"),
            Sortie::Swapping { .. } => Some("swapping"),
            Sortie::TakingOff { .. } => Some("taking_off"),
            Sortie::Resuming { .. } => Some("resuming"),
            Sortie::Landed => Some("landed"),
        }
    }

    /// Is the UAV on the ground with its motors off?
    pub fn grounded(&self) -> bool {
        matches!(self.sortie, Sortie::Swapping { .. } | Sortie::Landed)
    }

    /// Low on battery at `p`: the battery left above the reserve is no more than the time
    /// home.
    fn low(&self, p: [f64; 3]) -> bool {
        self.left_s() - self.battery.reserve_s() <= time_home_s(p, self.pad)
    }

    /// One step at GPS position `p`, the follower flying to `target` (`None`: its path is
    /// flown and it hovers): the phase's transition, what to do this step, and the
    /// transition worth an event. The battery drains for the step when the motors run.
    pub fn step(&mut self, p: [f64; 3], target: Option<[f64; 3]>) -> (Command, Option<Transition>) {
        let reached = |t: [f64; 3], xy: f64, z: f64| {
            (t[0] - p[0]).hypot(t[1] - p[1]) < xy && (t[2] - p[2]).abs() < z
        };
        let over_pad = |alt: f64| [self.pad[0], self.pad[1], alt];
        let cruise = |resume: Option<[f64; 3]>| resume.map_or(p[2], |r| r[2]).max(self.pad[2]);
        let mut event = None;
        self.sortie = match self.sortie {
            Sortie::Coverage if self.low(p) => {
                event = Some(Transition::LowReturn);
                let resume = target.map(|t| [p[0], p[1], t[2]]);
                Sortie::Returning { resume }
            }
            Sortie::Coverage => Sortie::Coverage,
            Sortie::Returning { resume } => {
                if reached(over_pad(cruise(resume)), OVER_PAD_XY, super::REACHED_Z) {
                    self.landing_sum = [0.0; 2];
                    Sortie::Landing { resume }
                } else {
                    Sortie::Returning { resume }
                }
            }
            Sortie::Landing { resume } => match (reached(self.pad, LAND_XY, LAND_Z), resume) {
                (false, _) => Sortie::Landing { resume },
                (true, None) => Sortie::Landed,
                (true, Some(resume)) => {
                    event = Some(Transition::LandedForSwap);
                    Sortie::Swapping {
                        resume,
                        left: (self.battery.swap_s / STEP_S).round() as u64,
                    }
                }
            },
            Sortie::Swapping { resume, left: 0 } => {
                event = Some(Transition::SwapDone);
                self.swaps += 1;
                self.used_steps = 0;
                Sortie::TakingOff { resume }
            }
            Sortie::Swapping { resume, left } => Sortie::Swapping {
                resume,
                left: left - 1,
            },
            Sortie::TakingOff { resume } => {
                if reached(over_pad(resume[2]), OVER_PAD_XY, super::REACHED_Z) {
                    Sortie::Resuming { resume }
                } else {
                    Sortie::TakingOff { resume }
                }
            }
            Sortie::Resuming { resume } if self.low(p) => {
                event = Some(Transition::LowReturn);
                Sortie::Returning {
                    resume: Some(resume),
                }
            }
            Sortie::Resuming { resume } => {
                if reached(resume, super::REACHED_XY, super::REACHED_Z) {
                    Sortie::Coverage
                } else {
                    Sortie::Resuming { resume }
                }
            }
            Sortie::Landed => Sortie::Landed,
        };
        let command = match self.sortie {
            Sortie::Coverage => Command::Follow,
            Sortie::Returning { resume } => Command::FlyTo(over_pad(cruise(resume))),
            // Down only while over the take-off point: arriving at cruise speed it
            // overshoots, and holds its altitude until it is back.
            Sortie::Landing { .. } => {
                let e = [self.pad[0] - p[0], self.pad[1] - p[1]];
                let off = e[0].hypot(e[1]);
                let z = if off < LAND_XY {
                    self.pad[2]
                } else {
                    p[2].max(self.pad[2])
                };
                // An integral against the gusts' push, near the pad only (no wind-up).
                if off < LAND_HOLD_ZONE_M {
                    let bound = LAND_HOLD_MAX_M / LAND_HOLD_K;
                    for (sum, e) in self.landing_sum.iter_mut().zip(e) {
                        *sum = (*sum + e * STEP_S).clamp(-bound, bound);
                    }
                }
                Command::FlyTo([
                    self.pad[0] + LAND_HOLD_K * self.landing_sum[0],
                    self.pad[1] + LAND_HOLD_K * self.landing_sum[1],
                    z,
                ])
            }
            Sortie::Swapping { .. } | Sortie::Landed => Command::MotorsOff,
            Sortie::TakingOff { resume } => Command::FlyTo(over_pad(resume[2])),
            Sortie::Resuming { resume } => Command::FlyTo(resume),
        };
        match self.sortie {
            Sortie::Swapping { .. } => self.pad_steps += 1,
            Sortie::Landed => {}
            _ => {
                self.used_steps += 1;
                self.min_soc = self.min_soc.min(self.soc());
            }
        }
        (command, event)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAD: [f64; 3] = [0.5, 0.5, 0.455];

    #[test]
    fn time_home_is_distance_and_descent_at_the_planning_speeds_with_the_margin() {
        // 4 m away, 1.545 m up: 1.25 · (4/1.0 + 1.545/0.3) + 20 = 1.25 · 9.15 + 20.
        let t = time_home_s([4.5, 0.5, 2.0], PAD);
        assert!(
            (t - (1.25 * (4.0 + 1.545 / 0.3) + 20.0)).abs() < 1e-9,
            "{t}"
        );
        // Over the pad on it: the settling time alone.
        assert_eq!(time_home_s(PAD, PAD), LANDING_S);
    }

    #[test]
    fn every_bad_member_names_its_field() {
        assert_eq!(Battery::MAVIC_2_PRO.check(), Ok(()));
        let cases: [(Battery, &str); 6] = [
            (
                Battery {
                    flight_s: 0.0,
                    ..Battery::MAVIC_2_PRO
                },
                "endurance.flight_s",
            ),
            (
                Battery {
                    flight_s: 1e9,
                    ..Battery::MAVIC_2_PRO
                },
                "endurance.flight_s",
            ),
            (
                Battery {
                    flight_s: f64::NAN,
                    ..Battery::MAVIC_2_PRO
                },
                "endurance.flight_s",
            ),
            (
                Battery {
                    reserve_fraction: 0.95,
                    ..Battery::MAVIC_2_PRO
                },
                "endurance.reserve_fraction",
            ),
            (
                Battery {
                    reserve_fraction: -0.1,
                    ..Battery::MAVIC_2_PRO
                },
                "endurance.reserve_fraction",
            ),
            (
                Battery {
                    swap_s: -1.0,
                    ..Battery::MAVIC_2_PRO
                },
                "endurance.swap_s",
            ),
        ];
        for (b, field) in cases {
            assert_eq!(b.check().unwrap_err().0, field, "{b:?}");
        }
        let e = serde_json::from_str::<Endurance>(r#"{"flight": 60}"#).unwrap_err();
        assert!(e.to_string().contains("flight_s"), "{e}");
        let e = serde_json::from_str::<Endurance>(r#""off""#).unwrap_err();
        assert!(e.to_string().contains("none"), "{e}");
    }

    #[test]
    fn a_path_out_of_reach_of_one_battery_is_refused() {
        let far = [[20.5, 0.5, 2.0]];
        // 2 · (1.25 · (20/1.0 + 1.545/0.3) + 20) = 102.9 s out and back; with a 20 % reserve
        // a battery needs more than 102.9 / 0.8 s.
        let need = 2.0 * time_home_s(far[0], PAD);
        let ok = Battery {
            flight_s: need / 0.8 + 1.0,
            ..Battery::MAVIC_2_PRO
        };
        assert_eq!(check_path(&ok, PAD, &far), Ok(()));
        let short = Battery {
            flight_s: need / 0.8 - 1.0,
            ..ok
        };
        let e = check_path(&short, PAD, &far).unwrap_err();
        assert!(e.contains("20.0 m") && e.contains("too short"), "{e}");
        assert_eq!(check_path(&short, PAD, &[]), Ok(()));
    }

    #[test]
    fn the_cycle_returns_lands_swaps_climbs_and_resumes_where_it_broke_off() {
        let battery = Battery {
            flight_s: 100.0,
            reserve_fraction: 0.1,
            swap_s: 0.08,
        };
        let mut c = BatteryCycle::new(battery, PAD);
        let lane = [4.5, 2.5, 2.0];
        let at = [3.0, 2.5, 2.0];
        // Time home from `at` is 1.25·(3.2/1.0 + 5.15) + 20 ≈ 30.4 s; with 10 s reserve
        // it breaks off once 40.4 s are left: after about 59.6 s of flight.
        let mut steps = 0;
        loop {
            let (cmd, ev) = c.step(at, Some(lane));
            steps += 1;
            if ev.is_some() {
                assert_eq!(ev, Some(Transition::LowReturn));
                break;
            }
            assert_eq!(cmd, Command::Follow);
        }
        let t = steps as f64 * STEP_S;
        let expect = 100.0 - 10.0 - time_home_s(at, PAD);
        assert!((t - expect).abs() < 2.0 * STEP_S, "{t} vs {expect}");
        assert_eq!(c.state_name(), Some("returning"));
        // Home at the lane's altitude, then down onto the pad.
        let over = [PAD[0], PAD[1], 2.0];
        assert_eq!(c.step(at, Some(lane)).0, Command::FlyTo(over));
        assert_eq!(c.step(over, None).0, Command::FlyTo(PAD));
        let (cmd, ev) = c.step(PAD, None);
        assert_eq!(
            (cmd, ev),
            (Command::MotorsOff, Some(Transition::LandedForSwap))
        );
        assert!(c.grounded());
        let soc = c.soc();
        // 10 steps of swap: the battery does not drain on the pad.
        for _ in 0..10 {
            assert_eq!(c.step(PAD, None).0, Command::MotorsOff);
        }
        assert_eq!(c.soc(), soc);
        let (cmd, ev) = c.step(PAD, None);
        assert_eq!(ev, Some(Transition::SwapDone));
        assert_eq!(cmd, Command::FlyTo(over));
        assert_eq!((c.swaps(), c.pad_s()), (1, 11.0 * STEP_S));
        assert!(c.soc() > 0.99);
        // Up over the pad, back to where it broke off, then the path again.
        assert_eq!(c.step(over, None).0, Command::FlyTo([3.0, 2.5, 2.0]));
        assert_eq!(c.step([3.0, 2.5, 2.0], Some(lane)).0, Command::Follow);
        assert!(c.min_soc() >= 0.1 && c.min_soc() < 0.45, "{}", c.min_soc());
    }

    #[test]
    fn after_its_path_it_lands_for_good() {
        let battery = Battery {
            flight_s: 30.0,
            reserve_fraction: 0.0,
            swap_s: 0.0,
        };
        let mut c = BatteryCycle::new(battery, PAD);
        let hover = [1.0, 0.5, 1.0];
        while c.step(hover, None).1.is_none() {}
        assert_eq!(c.sortie(), Sortie::Returning { resume: None });
        c.step([PAD[0], PAD[1], 1.0], None);
        assert_eq!(c.step(PAD, None), (Command::MotorsOff, None));
        assert_eq!(c.state_name(), Some("landed"));
        assert_eq!(c.swaps(), 0);
    }
}

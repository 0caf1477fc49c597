//! Sensor noise (`noise: true`, docs/model.md §8) and its switches (`sensor_noise`).
//!
//! With `noise` on, every sensor reading carries a seeded Gaussian error, drawn in a fixed
//! order from the mission's sensor generator. Each source has a switch; a source switched
//! off still draws its numbers and discards them, so the others draw exactly what they drew
//! with it on (one source can be studied alone, the rest unchanged).
//!
//! | source | switch | σ | where the number comes from |
//! |---|---|---|---|
//! | IR | `sensor_noise.ir` | the lookup table's relative-noise column | the reference robot's Webots model (docs/model.md §5.2): the study's only noise |
//! | GPS | `sensor_noise.gps` | UAV 0.01 m per axis, UGV 0.005 m | our choice: the study's GPS is Webots' ideal default (`accuracy` 0); centimetre errors are those of an indoor positioning system, not of satellite GPS |
//! | compass | `sensor_noise.compass` | UGV 0.005 rad | our choice: Webots' compass is ideal by default; a filtered heading of a small robot |
//! | inertial unit, gyro | `sensor_noise.imu` | UAV 0.002 rad per angle, 0.005 rad/s per rate | our choice: Webots' InertialUnit and Gyro are ideal by default |

use serde::{Deserialize, Serialize};

/// Sensor noise standard deviations used when `options.noise` is on (module docs).
pub mod noise {
    /// UAV GPS σ per axis, m.
    pub const UAV_GPS: f64 = 0.01;
    /// UAV inertial unit σ per angle, rad.
    pub const UAV_IMU: f64 = 0.002;
    /// UAV gyro σ per axis, rad/s.
    pub const UAV_GYRO: f64 = 0.005;
    /// UGV GPS σ per axis, m.
    pub const UGV_GPS: f64 = 0.005;
    /// UGV compass σ, rad.
    pub const UGV_COMPASS: f64 = 0.005;
}

/// Which sensor-noise sources act when `noise` is on (module docs). A stored result without
/// this field ran with all of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorNoise {
    /// The IR sensors' table noise (a member left out of a given object: on).
    #[serde(default = "on")]
    pub ir: bool,
    /// GPS noise on every robot (left out: on).
    #[serde(default = "on")]
    pub gps: bool,
    /// The ground robots' compass noise (left out: on).
    #[serde(default = "on")]
    pub compass: bool,
    /// The UAVs' inertial unit and gyro noise (left out: on).
    #[serde(default = "on")]
    pub imu: bool,
}

fn on() -> bool {
    true
}

impl SensorNoise {
    /// All of them: the default.
    pub const ALL: Self = Self {
        ir: true,
        gps: true,
        compass: true,
        imu: true,
    };
    /// None of them (with `noise` on, the sensors still draw, and discard).
    pub const NONE: Self = Self {
        ir: false,
        gps: false,
        compass: false,
        imu: false,
    };
}

impl Default for SensorNoise {
    fn default() -> Self {
        Self::ALL
    }
}

/// `draw` when the source is `on`, else 0 — the draw is made either way (module docs).
#[inline]
pub(crate) fn kept(on: bool, draw: f64) -> f64 {
    if on { draw } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::{Mission, MissionOptions, Team};

    /// A switched-off source keeps the other sources' draws: a ground robot's readings over
    /// 50 steps with GPS noise off have the compass and IR values of those with it on.
    #[test]
    fn a_switched_off_source_still_draws() {
        let s = crate::scenario::builtin("scenario-1").unwrap();
        let readings = |sensor_noise| {
            let mut m = Mission::new(
                &s,
                &MissionOptions {
                    team: Team::SLAM_UGV,
                    seed: 4,
                    noise: true,
                    sensor_noise,
                    ..Default::default()
                },
            )
            .unwrap();
            let pose = m.world.ugv_pose_of(0);
            (0..50).map(|_| m.ugv_sensors(0, &pose)).collect::<Vec<_>>()
        };
        let on = readings(SensorNoise::ALL);
        let off = readings(SensorNoise {
            gps: false,
            ..SensorNoise::ALL
        });
        for (a, b) in on.iter().zip(&off) {
            assert_ne!(a.position, b.position);
            assert_eq!((a.heading, a.ir_raw), (b.heading, b.ir_raw));
        }
        assert!(off.windows(2).all(|w| w[0].position == w[1].position));
        assert!(off.windows(2).any(|w| w[0].heading != w[1].heading));
    }
}

//! Field variability beyond the study's sensor noise: what makes repeated runs in a real
//! arena differ even for the drone-assisted team, seeded and each with a switch.
//!
//! - **Track speed** (`field_noise.tracks`): each track's speed is its command times
//!   `1 + x`, `x` a slowly varying error per track — an Ornstein–Uhlenbeck process with
//!   stationary standard deviation [`TRACK_SIGMA`] and correlation time
//!   [`TRACK_TAU_S`] (motor tolerance, battery sag and track slip vary over seconds, not
//!   per step). Webots' motors have no such noise by default; the magnitude is our choice,
//!   of the order of the speed spread of small DC gear motors of one model at one voltage
//!   (their datasheets give ±10 % no-load speed), halved for a controlled arena.
//! - **UAV gusts** (`field_noise.gusts`): a horizontal world-frame force on each UAV, an
//!   Ornstein–Uhlenbeck process per axis with stationary standard deviation
//!   [`GUST_SIGMA_N`] and correlation time [`GUST_TAU_S`]: about 0.1 m/s² on the 0.51 kg
//!   airframe, indoor draughts rather than outdoor wind (Webots' default world has no
//!   wind). The flight controller corrects for it as for any disturbance.
//!
//! - **Camera pixel noise** (`field_noise.camera`): Gaussian noise on each RGB channel of
//!   every camera's pixels, σ = 0.007 of full scale (`camera/noise.rs`, with its source),
//!   a new image every frame; hashed per (camera, frame, pixel) rather than drawn.
//!
//! Track speed errors and gusts are drawn from a generator of their own (seeded from the mission's seed), so the
//! sensor noise of `noise: true` draws exactly what it drew without them; with both
//! switches off (or `noise: false`) nothing is drawn and nothing is applied: the study's
//! models, bit for bit. Each process starts from its stationary distribution.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::camera::PixelNoise;
use crate::world::{STEP_S, World};

/// Stationary standard deviation of a track's relative speed error.
pub const TRACK_SIGMA: f64 = 0.05;
/// Correlation time of a track's speed error, s.
pub const TRACK_TAU_S: f64 = 2.0;
/// Stationary standard deviation of each horizontal component of a UAV gust, N.
pub const GUST_SIGMA_N: f64 = 0.05;
/// Correlation time of a gust, s.
pub const GUST_TAU_S: f64 = 2.0;

/// Which field-noise sources act when `noise` is on (module docs). A stored result
/// without this field ran without them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldNoise {
    /// Slowly varying track speed errors (a member left out of a given object: on).
    #[serde(default = "on")]
    pub tracks: bool,
    /// Gusts on the UAVs (left out: on).
    #[serde(default = "on")]
    pub gusts: bool,
    /// Camera pixel noise on every camera (left out: on; `camera/noise.rs`).
    #[serde(default = "on")]
    pub camera: bool,
}

fn on() -> bool {
    true
}

impl FieldNoise {
    /// None of them: the study's models.
    pub const NONE: Self = Self {
        tracks: false,
        gusts: false,
        camera: false,
    };
    /// All of them: what the service and the CLI use by default with noise on.
    pub const ALL: Self = Self {
        tracks: true,
        gusts: true,
        camera: true,
    };

    /// The pixel-noise stream of camera `camera` (a UAV's or a ground robot's, see
    /// [`CameraStream`]) when camera noise acts (`noise` and `camera` on), else `None`.
    pub(crate) fn camera_noise(
        self,
        seed: u64,
        noise: bool,
        camera: CameraStream,
    ) -> Option<PixelNoise> {
        (noise && self.camera).then(|| {
            let id = match camera {
                CameraStream::Uav(i) => 0x100 + i as u64,
                CameraStream::Ugv(i) => 0x200 + i as u64,
            };
            PixelNoise::new(seed, id)
        })
    }
}

/// Whose camera a pixel-noise stream belongs to.
#[derive(Debug, Clone, Copy)]
pub(crate) enum CameraStream {
    /// UAV `i`'s downward camera.
    Uav(usize),
    /// Ground robot `i`'s front camera.
    Ugv(usize),
}

impl Default for FieldNoise {
    fn default() -> Self {
        Self::NONE
    }
}

/// One Ornstein–Uhlenbeck step of length [`STEP_S`], exact: `x·a + σ·√(1 − a²)·n`.
struct Ou {
    a: f64,
    b: f64,
}

impl Ou {
    fn new(sigma: f64, tau_s: f64) -> Self {
        let a = (-STEP_S / tau_s).exp();
        Self {
            a,
            b: sigma * (1.0 - a * a).sqrt(),
        }
    }
}

/// The field-noise state of one mission.
pub(crate) struct Disturbances {
    rng: ChaCha8Rng,
    tracks: Option<(Ou, Vec<[f64; 2]>)>,
    gusts: Option<(Ou, Vec<[f64; 2]>)>,
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(rand_distr::StandardNormal)
}

impl Disturbances {
    /// The sources `on` (none unless `noise`), for `ugvs` ground robots and `uavs` UAVs.
    pub(crate) fn new(seed: u64, noise: bool, on: FieldNoise, ugvs: usize, uavs: usize) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xf1e1_d000_0000_0002);
        let start = |n: usize, sigma: f64, rng: &mut ChaCha8Rng| -> Vec<[f64; 2]> {
            (0..n)
                .map(|_| [sigma * normal(rng), sigma * normal(rng)])
                .collect()
        };
        let tracks = (noise && on.tracks).then(|| {
            (
                Ou::new(TRACK_SIGMA, TRACK_TAU_S),
                start(ugvs, TRACK_SIGMA, &mut rng),
            )
        });
        let gusts = (noise && on.gusts && uavs > 0).then(|| {
            (
                Ou::new(GUST_SIGMA_N, GUST_TAU_S),
                start(uavs, GUST_SIGMA_N, &mut rng),
            )
        });
        Self { rng, tracks, gusts }
    }

    /// Hand this step's factors and forces to the world, then advance the processes.
    pub(crate) fn apply(&mut self, world: &mut World) {
        if let Some((ou, xs)) = &mut self.tracks {
            for (i, x) in xs.iter_mut().enumerate() {
                world.set_track_factors(i, [1.0 + x[0], 1.0 + x[1]]);
                for v in x.iter_mut() {
                    *v = *v * ou.a + ou.b * normal(&mut self.rng);
                }
            }
        }
        if let Some((ou, fs)) = &mut self.gusts {
            for (i, f) in fs.iter_mut().enumerate() {
                world.set_uav_gust(i, Some(nalgebra::Vector3::new(f[0], f[1], 0.0)));
                for v in f.iter_mut() {
                    *v = *v * ou.a + ou.b * normal(&mut self.rng);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_process_keeps_its_stationary_spread_and_correlation_time() {
        // Hand-computed: a = e^(−0.008/2) = 0.996008; b = 0.05·√(1 − a²) = 0.004464.
        let ou = Ou::new(TRACK_SIGMA, TRACK_TAU_S);
        assert!((ou.a - (-0.004f64).exp()).abs() < 1e-15);
        assert!((ou.b - 0.05 * (1.0 - (-0.008f64).exp()).sqrt()).abs() < 1e-15);
        // A long run from 0: the sample standard deviation near σ, the lag-τ
        // autocorrelation near e^(−1).
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let (mut x, mut xs) = (0.0, Vec::with_capacity(400_000));
        for _ in 0..400_000 {
            x = x * ou.a + ou.b * normal(&mut rng);
            xs.push(x);
        }
        let n = xs.len() as f64;
        let var = xs.iter().map(|v| v * v).sum::<f64>() / n;
        assert!(
            (var.sqrt() - TRACK_SIGMA).abs() < 0.1 * TRACK_SIGMA,
            "{}",
            var.sqrt()
        );
        let lag = (TRACK_TAU_S / STEP_S) as usize;
        let cov = xs.windows(lag + 1).map(|w| w[0] * w[lag]).sum::<f64>() / (n - lag as f64);
        assert!((cov / var - (-1.0f64).exp()).abs() < 0.1, "{}", cov / var);
    }

    #[test]
    fn nothing_is_drawn_when_off() {
        for (noise, on) in [(false, FieldNoise::ALL), (true, FieldNoise::NONE)] {
            let d = Disturbances::new(3, noise, on, 2, 1);
            assert!(d.tracks.is_none() && d.gusts.is_none());
        }
        let d = Disturbances::new(
            3,
            true,
            FieldNoise {
                tracks: true,
                ..FieldNoise::NONE
            },
            2,
            1,
        );
        assert_eq!(d.tracks.as_ref().map(|t| t.1.len()), Some(2));
        assert!(d.gusts.is_none());
        // No UAV, no gusts.
        assert!(
            Disturbances::new(3, true, FieldNoise::ALL, 1, 0)
                .gusts
                .is_none()
        );
    }
}

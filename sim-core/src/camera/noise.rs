//! Camera pixel noise (`field_noise.camera`, issue #26): Gaussian noise on each RGB channel
//! of each pixel of each frame, as Webots' `Camera.noise` field models it ("the standard
//! deviation of a gaussian noise added to each RGB channel", 1.0 = 255 levels).
//!
//! # The value and its source
//! - σ = [`PIXEL_SIGMA`] = 0.007 of full scale (1.8 levels of 255), the magnitude of the
//!   Gazebo sensor-noise tutorial's camera (`<noise><stddev>0.007</stddev>`, "sampled
//!   independently per pixel on each frame", on colours in [0, 1]; Gazebo adds one value
//!   to all three channels, Webots draws each channel, which we follow). Webots' own
//!   default is 0 (no noise) and the study does not state one, so we take the other
//!   simulator's published example: an SNR of about 43 dB at full scale.
//! - Each draw is clamped to ±[`PIXEL_CLAMP_SIGMAS`] σ (5.4 levels). That keeps every
//!   material other than a shirt from ever passing a green test: the floor, rocks,
//!   boxes, walls and pants have G ≤ R, so G − R after noise is at most 11 levels; skin
//!   has G − R ≤ −23; a tagged shirt has G = 0 — while the tests need G > R + 15 (front
//!   camera) or G > R + 30 (UAV). So the cameras' fast paths stay exact: only a shirt
//!   pixel can be green, with noise as without. A real sensor's rare hot pixels that
//!   would read as isolated green specks are what the clamp leaves out.
//!
//! # Counter-based, so every path agrees
//! A pixel's noise is a hash of (the camera's stream, the frame, the pixel), not a draw
//! from a sequential generator: the fast path, its shortcuts and the brute-force reference
//! each trace different pixels in different orders, and must all see the same image. Two
//! renders of one pixel in one frame (the SLAM detector's window and its `ranged`
//! estimate, at the reference's pixel coordinates) see the same noise, as one image would.

/// Standard deviation of each channel's noise, of full scale (module docs).
pub const PIXEL_SIGMA: f64 = 0.007;
/// Each draw is clamped to this many standard deviations (module docs).
pub const PIXEL_CLAMP_SIGMAS: f64 = 3.0;

// The exactness argument above: the clamped noise moves G − R by at most 2·bound + 1
// (rounding), which must stay under the front camera's 15-level margin.
const _: () = assert!(2.0 * PIXEL_SIGMA * 255.0 * PIXEL_CLAMP_SIGMAS + 1.0 < 15.0);

/// One camera's noise stream (seeded per mission and camera).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelNoise {
    key: u64,
}

/// The noise of one frame of one camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameNoise {
    key: u64,
}

/// SplitMix64's finaliser: a bijective mix of all 64 bits.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform in (0, 1) from the top 53 bits (never 0, so its logarithm is finite).
#[inline]
fn unit(z: u64) -> f64 {
    ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

impl PixelNoise {
    /// The stream of camera `camera` in a mission seeded `seed`.
    pub fn new(seed: u64, camera: u64) -> Self {
        Self {
            key: mix(mix(seed ^ 0xca3e_7a00_0000_0000) ^ camera),
        }
    }

    /// The noise of frame `frame`.
    #[inline]
    pub fn frame(self, frame: u64) -> FrameNoise {
        FrameNoise {
            key: mix(self.key ^ frame.wrapping_mul(0xd6e8_feb8_6659_fd93)),
        }
    }
}

impl FrameNoise {
    /// The colour of pixel `pixel` (any index unique within the image) with its noise:
    /// each channel plus σ·N clamped to ±3σ, rounded, within 0–255 (Box–Muller on
    /// hashed uniforms).
    #[inline]
    pub fn apply(self, rgb: [u8; 3], pixel: u64) -> [u8; 3] {
        let base = mix(self.key ^ pixel);
        let (a, b) = (mix(base ^ 1), mix(base ^ 2));
        let (c, d) = (mix(base ^ 3), mix(base ^ 4));
        let n = |u1: u64, u2: u64| {
            let r = (-2.0 * unit(u1).ln()).sqrt();
            let (s, c) = (std::f64::consts::TAU * unit(u2)).sin_cos();
            (r * c, r * s)
        };
        let (n0, n1) = n(a, b);
        let (n2, _) = n(c, d);
        let sigma = PIXEL_SIGMA * 255.0;
        let bound = PIXEL_CLAMP_SIGMAS * sigma;
        let add = |v: u8, z: f64| {
            (f64::from(v) + (z * sigma).clamp(-bound, bound))
                .round()
                .clamp(0.0, 255.0) as u8
        };
        [add(rgb[0], n0), add(rgb[1], n1), add(rgb[2], n2)]
    }
}

/// A pixel's colour through an optional frame noise (none: unchanged).
#[inline]
pub fn noisy(noise: Option<FrameNoise>, rgb: [u8; 3], pixel: u64) -> [u8; 3] {
    match noise {
        Some(n) => n.apply(rgb, pixel),
        None => rgb,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_a_function_of_stream_frame_and_pixel() {
        let a = PixelNoise::new(7, 1).frame(3);
        assert_eq!(a.apply([100, 150, 100], 42), a.apply([100, 150, 100], 42));
        let others = [
            PixelNoise::new(8, 1).frame(3),
            PixelNoise::new(7, 2).frame(3),
            PixelNoise::new(7, 1).frame(4),
        ];
        // Over 64 pixels each other stream differs somewhere.
        for o in others {
            assert!((0..64).any(|p| o.apply([100, 150, 100], p) != a.apply([100, 150, 100], p)));
        }
    }

    #[test]
    fn noise_has_the_stated_spread_and_bound() {
        let f = PixelNoise::new(1, 0).frame(0);
        let n = 20_000;
        let (mut sum, mut sq, mut max) = (0.0, 0.0, 0.0f64);
        for p in 0..n {
            let [r, g, b] = f.apply([128, 128, 128], p);
            for v in [r, g, b] {
                let d = f64::from(v) - 128.0;
                sum += d;
                sq += d * d;
                max = max.max(d.abs());
            }
        }
        let m = 3.0 * n as f64;
        let mean = sum / m;
        let sd = (sq / m - mean * mean).sqrt();
        // σ = 1.785 levels, rounded to integers (+1/12 variance), clamped at 5.36.
        assert!(mean.abs() < 0.05, "mean {mean}");
        assert!((sd - 1.80).abs() < 0.06, "sd {sd}");
        assert!(max <= 5.0, "max {max}");
        // Saturates at the ends of the range.
        assert!((0..100).all(|p| f.apply([0, 255, 0], p)[0] <= 5));
        assert!((0..100).all(|p| f.apply([0, 255, 0], p)[1] >= 250));
    }

    #[test]
    fn no_grey_pixel_passes_a_green_test_with_noise() {
        let f = PixelNoise::new(3, 9).frame(11);
        for level in 0..=255u8 {
            for p in 0..64 {
                let rgb = f.apply([level, level, level], p + 64 * u64::from(level));
                assert!(!super::super::slam_green(rgb) && !super::super::uav_green(rgb));
            }
        }
    }
}

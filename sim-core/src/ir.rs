//! The UGV's infrared range sensors (SPEC §5): ray layout, the distance → raw lookup
//! table with its relative-noise column, and the crude raw → distance inverse the SLAM
//! mapper uses.
//!
//! A sensor is four rays; the world (rapier, in `world.rs`) casts them and hands each
//! ray's hit distance to [`raw_from_distance`] (or [`noisy_raw`] when noise is on); a
//! sensor's raw value is the mean of its four rays' raw values.
//!
//! ```
//! use sim_core::ir;
//! assert_eq!(ir::raw_from_distance(0.1), 144.0);
//! assert_eq!(ir::raw_from_distance(0.5), 0.0);
//! assert!((ir::distance_from_raw(77.0) - 0.2).abs() < 1e-12);
//! ```

use std::f64::consts::{FRAC_PI_2, PI};

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// The lookup table rows: (distance m, raw value, relative noise σ). SPEC §5.
pub const LOOKUP_TABLE: [(f64, f64, f64); 6] = [
    (0.0, 154.0, 0.0),
    (0.1, 144.0, 0.1),
    (0.15, 96.0, 0.2),
    (0.2, 48.0, 0.25),
    (0.3, 16.0, 0.3),
    (0.4, 0.0, 0.35),
];

/// Largest distance the table covers, m; beyond it a ray reads 0.
pub const MAX_RANGE: f64 = 0.4;

/// Raw value at zero distance; also the scale of [`distance_from_raw`].
pub const MAX_RAW: f64 = 154.0;

/// Sensor headings relative to the robot's heading: front, left, back, right.
pub const SENSOR_HEADINGS: [f64; 4] = [0.0, FRAC_PI_2, PI, -FRAC_PI_2];

/// Number of sensors ([`SENSOR_HEADINGS`]).
pub const SENSORS: usize = 4;

/// Rays per sensor.
pub const RAYS_PER_SENSOR: usize = 4;

/// Total angular spread of a sensor's rays, rad: the spec's (and the robot model's)
/// 0.5236, kept as written rather than as π/6.
#[allow(clippy::approx_constant)]
pub const APERTURE: f64 = 0.5236;

/// Height of the sensors' rays above the floor, m.
pub const SENSOR_HEIGHT: f64 = 0.059;

/// Index of the front sensor in [`SENSOR_HEADINGS`] (the one the reactive check uses).
pub const FRONT: usize = 0;

/// The ray directions of `sensor` (0 = front, 1 = left, 2 = back, 3 = right), relative to
/// the robot's heading, rad.
///
/// "Spread evenly over the aperture" is read the way Webots lays out a multi-ray distance
/// sensor: the outermost rays lie on the aperture's edges, so the offsets are
/// −a/2, −a/6, +a/6, +a/2 with a = [`APERTURE`].
///
/// # Panics
/// If `sensor >= 4`.
pub fn ray_angles(sensor: usize) -> [f64; RAYS_PER_SENSOR] {
    let h = SENSOR_HEADINGS[sensor];
    let step = APERTURE / (RAYS_PER_SENSOR as f64 - 1.0);
    std::array::from_fn(|k| h - APERTURE / 2.0 + step * k as f64)
}

/// Interpolate one column (1 = raw, 2 = noise) of the table at distance `d`.
fn table(d: f64, column: usize) -> f64 {
    let col = |row: &(f64, f64, f64)| if column == 1 { row.1 } else { row.2 };
    if d.is_nan() || d > MAX_RANGE {
        return 0.0;
    }
    if d <= 0.0 {
        return col(&LOOKUP_TABLE[0]);
    }
    for w in LOOKUP_TABLE.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if d <= b.0 {
            let t = (d - a.0) / (b.0 - a.0);
            return col(a) + t * (col(b) - col(a));
        }
    }
    0.0
}

/// A ray's noise-free raw value for a hit at distance `d` m: linear in the table,
/// 154 at or below 0, 0 beyond 0.4 m (and for NaN or +∞, i.e. nothing hit).
pub fn raw_from_distance(d: f64) -> f64 {
    table(d, 1)
}

/// The relative noise σ of the table's third column at distance `d`, linearly
/// interpolated like the raw value (0 beyond the table).
pub fn relative_noise(d: f64) -> f64 {
    table(d, 2)
}

/// A ray's raw value with the table's noise applied: raw · (1 + σ_rel(d) · n), n a
/// standard normal draw from `rng` (Webots' lookup-table noise model), clamped at 0 so a
/// reading is never negative. Exactly one normal is drawn per call, so the random stream
/// does not depend on the distances seen.
pub fn noisy_raw(d: f64, rng: &mut impl Rng) -> f64 {
    let n: f64 = StandardNormal.sample(rng);
    let raw = raw_from_distance(d);
    (raw * (1.0 + relative_noise(d) * n)).max(0.0)
}

/// The mapper's distance from a raw value: d = clip(0.4 · (1 − raw / 154), 0, 0.4).
///
/// Note this is not the inverse of the lookup table (the reference uses this linear
/// approximation; e.g. a true 0.2 m reads raw 48 and maps back to ≈ 0.275 m). Kept as is
/// for fidelity. NaN maps to 0.4 (nothing seen).
pub fn distance_from_raw(raw: f64) -> f64 {
    if raw.is_nan() {
        return MAX_RANGE;
    }
    (MAX_RANGE * (1.0 - raw / MAX_RAW)).clamp(0.0, MAX_RANGE)
}

/// The mean of a sensor's ray values: the sensor's raw reading.
pub fn sensor_raw(rays: &[f64; RAYS_PER_SENSOR]) -> f64 {
    rays.iter().sum::<f64>() / RAYS_PER_SENSOR as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn table_points_are_exact() {
        for (d, raw, _) in LOOKUP_TABLE {
            assert_eq!(raw_from_distance(d), raw, "d = {d}");
        }
    }

    #[test]
    fn table_interpolates_linearly() {
        // halfway between (0.1, 144) and (0.15, 96): 120
        assert!((raw_from_distance(0.125) - 120.0).abs() < 1e-9);
        // 0.25: halfway between 48 and 16 → 32
        assert!((raw_from_distance(0.25) - 32.0).abs() < 1e-9);
        // 0.05: halfway between 154 and 144 → 149
        assert!((raw_from_distance(0.05) - 149.0).abs() < 1e-9);
        // noise column: 0.35 m → 0.325
        assert!((relative_noise(0.35) - 0.325).abs() < 1e-9);
    }

    #[test]
    fn beyond_range_and_nothing_hit_read_zero() {
        assert_eq!(raw_from_distance(0.41), 0.0);
        assert_eq!(raw_from_distance(f64::INFINITY), 0.0);
        assert_eq!(raw_from_distance(f64::NAN), 0.0);
        assert_eq!(raw_from_distance(-0.1), 154.0);
    }

    #[test]
    fn raw_to_distance_formula() {
        assert_eq!(distance_from_raw(0.0), 0.4);
        assert_eq!(distance_from_raw(154.0), 0.0);
        assert_eq!(distance_from_raw(200.0), 0.0);
        assert_eq!(distance_from_raw(-5.0), 0.4);
        // raw 48 (a true 0.2 m) → 0.4 · (1 − 48/154) = 0.275324…
        assert!((distance_from_raw(48.0) - 0.4 * (106.0 / 154.0)).abs() < 1e-12);
    }

    #[test]
    fn ray_layout() {
        let a = ray_angles(0);
        assert!((a[0] + 0.2618).abs() < 1e-12 && (a[3] - 0.2618).abs() < 1e-12);
        assert!((a[1] + APERTURE / 6.0).abs() < 1e-12);
        let l = ray_angles(1);
        assert!((l[0] - (FRAC_PI_2 - 0.2618)).abs() < 1e-12);
        let r = ray_angles(3);
        assert!((r[3] - (-FRAC_PI_2 + 0.2618)).abs() < 1e-12);
        assert_eq!(sensor_raw(&[10.0, 20.0, 30.0, 40.0]), 25.0);
    }

    #[test]
    fn noise_is_zero_at_contact_and_seeded() {
        let mut a = ChaCha8Rng::seed_from_u64(7);
        let mut b = ChaCha8Rng::seed_from_u64(7);
        // σ_rel = 0 at d = 0: exact value whatever the draw
        assert_eq!(noisy_raw(0.0, &mut a), 154.0);
        assert_eq!(noisy_raw(0.0, &mut b), 154.0);
        let xs: Vec<f64> = (0..100).map(|_| noisy_raw(0.2, &mut a)).collect();
        let ys: Vec<f64> = (0..100).map(|_| noisy_raw(0.2, &mut b)).collect();
        assert_eq!(xs, ys);
        assert!(xs.iter().all(|&x| x >= 0.0));
        let mean = xs.iter().sum::<f64>() / 100.0;
        // σ = 0.25 · 48 = 12, mean of 100 ≈ 48 ± 1.2 (5σ bound: ±6)
        assert!((mean - 48.0).abs() < 6.0, "mean {mean}");
        assert!(xs.iter().any(|&x| x != 48.0));
    }
}

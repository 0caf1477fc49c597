//! The quadrotor (docs/model.md §3): the reference's cascaded flight controller, the X-quad mixer,
//! propeller thrusts and drag torques, and the waypoint follower.
//!
//! # Frames and signs
//! Body frame x forward, y left, z up; roll φ, pitch θ, yaw ψ are the Z-Y-X Euler angles
//! of the body (`R = Rz(ψ)·Ry(θ)·Rx(φ)`), so a positive roll lowers the right side and a
//! positive pitch lowers the nose — exactly the reference's conventions, so the gains are
//! used unchanged. The position error is rotated into the yaw-aligned frame before the
//! disturbance laws (the reference flies with ψ ≈ 0, where this is the identity; it keeps
//! the laws right if yaw drifts, since yaw is not controlled: `yaw_d = 0`).
//!
//! Propeller spin (for drag torque): front-left and rear-right turn counter-clockwise seen
//! from above (reaction torque −z on the body), front-right and rear-left clockwise (+z), so
//! that a positive `yaw_input` turns the body counter-clockwise as in the reference.

use nalgebra::Vector3;

pub mod endurance;

/// Hover base speed of the mixer, rad/s.
pub const K_VERTICAL_THRUST: f64 = 68.5;
/// Offset added to the altitude error.
pub const K_VERTICAL_OFFSET: f64 = 0.6;
/// Vertical gain.
pub const K_VERTICAL_P: f64 = 3.0;
/// Roll gain.
pub const K_ROLL_P: f64 = 50.0;
/// Pitch gain.
pub const K_PITCH_P: f64 = 30.0;
/// Thrust coefficient, N/(rad/s)².
pub const THRUST_K: f64 = 2.6e-4;
/// Drag-torque coefficient, N·m/(rad/s)².
pub const DRAG_K: f64 = 5.2e-6;
/// Motor speed limit, rad/s.
pub const MAX_OMEGA: f64 = 576.0;
/// Horizontal tolerance of the waypoint-reached test, m.
pub const REACHED_XY: f64 = 0.20;
/// Altitude tolerance of the waypoint-reached test, m.
pub const REACHED_Z: f64 = 0.10;

/// Velocity gain of the horizontal error when stopping at a point ([`FlightController::fly_to`]),
/// s: critical damping of the linearised loop, whose acceleration per metre of error is
/// g · 2 / 30 = 0.654 s⁻² against rapier's damping 0.5 s⁻¹: (2·√0.654 − 0.5) / 0.654.
pub const K_DAMP_XY: f64 = 1.71;
/// Velocity gain of the altitude error when stopping at a point, s: the same for the
/// vertical loop (about 0.92 s⁻² per metre at hover): (2·√0.92 − 0.5) / 0.92.
pub const K_DAMP_Z: f64 = 1.54;

/// Thrust centres in the reference's body coordinates (FL, FR, RL, RR), m.
pub const THRUST_CENTRES: [[f64; 3]; 4] = [
    [0.0549, 0.1513, -0.0028],
    [0.0549, -0.1513, -0.0028],
    [-0.1772, 0.1275, -0.0320],
    [-0.1772, -0.1275, -0.0320],
];

/// Spin sign of each propeller's reaction torque about body z (FL, FR, RL, RR).
pub const SPIN: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];

/// Centre of mass: the centroid of the thrust centres (docs/model.md §3.1), reference body coords.
pub fn centre_of_mass() -> Vector3<f64> {
    THRUST_CENTRES
        .iter()
        .map(|p| Vector3::from(*p))
        .sum::<Vector3<f64>>()
        / 4.0
}

/// Propeller positions relative to the centre of mass (FL, FR, RL, RR).
pub fn prop_arms() -> [Vector3<f64>; 4] {
    let c = centre_of_mass();
    THRUST_CENTRES.map(|p| Vector3::from(p) - c)
}

/// What the flight controller reads each step (possibly noisy sensor values).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlightSensors {
    /// GPS position (x, y, altitude), m.
    pub position: [f64; 3],
    /// Inertial unit: roll, pitch, yaw, rad.
    pub rpy: [f64; 3],
    /// Gyro: body angular rates about x (roll rate) and y (pitch rate), rad/s.
    pub rates: [f64; 2],
}

impl FlightSensors {
    /// The exact readings of the airframe's state `st` (no noise): GPS at its centre of
    /// mass, the Z-Y-X Euler angles, the body rates about x and y.
    pub fn exact(st: &crate::world::UavState) -> Self {
        let (roll, pitch, yaw) = st.rotation.euler_angles();
        Self {
            position: st.position.into(),
            rpy: [roll, pitch, yaw],
            rates: [st.body_rates.x, st.body_rates.y],
        }
    }
}

/// The intermediate quantities of the cascaded controller (kept for tests and frames).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInputs {
    /// `clamp(−2·E_x, −2, 2)` with E in the yaw frame.
    pub pitch_disturbance: f64,
    /// `clamp(2·E_y, −2, 2)`.
    pub roll_disturbance: f64,
    /// `3·clamp(E_z + 0.6, −1, 1)³`.
    pub vertical_input: f64,
    /// `50·clamp(roll, −1, 1) + roll_rate + roll_d`.
    pub roll_input: f64,
    /// `30·clamp(pitch, −1, 1) + pitch_rate + pitch_d`.
    pub pitch_input: f64,
    /// Always 0 (the reference sets `yaw_d = 0`).
    pub yaw_input: f64,
}

/// The reference's cascaded controller, docs/model.md §3.2, for target `t` and sensors `s`.
pub fn control_inputs(t: [f64; 3], s: &FlightSensors) -> ControlInputs {
    let (ex_w, ey_w, ez) = (
        t[0] - s.position[0],
        t[1] - s.position[1],
        t[2] - s.position[2],
    );
    let (sy, cy) = s.rpy[2].sin_cos();
    // Rotate the horizontal error into the yaw-aligned frame.
    let ex = cy * ex_w + sy * ey_w;
    let ey = -sy * ex_w + cy * ey_w;
    let pitch_disturbance = (-2.0 * ex).clamp(-2.0, 2.0);
    let roll_disturbance = (2.0 * ey).clamp(-2.0, 2.0);
    let a = (ez + K_VERTICAL_OFFSET).clamp(-1.0, 1.0);
    let vertical_input = K_VERTICAL_P * a * a * a;
    let roll_input = K_ROLL_P * s.rpy[0].clamp(-1.0, 1.0) + s.rates[0] + roll_disturbance;
    let pitch_input = K_PITCH_P * s.rpy[1].clamp(-1.0, 1.0) + s.rates[1] + pitch_disturbance;
    ControlInputs {
        pitch_disturbance,
        roll_disturbance,
        vertical_input,
        roll_input,
        pitch_input,
        yaw_input: 0.0,
    }
}

/// X-quad mixer: motor speeds (FL, FR, RL, RR), each clamped to ±[`MAX_OMEGA`].
pub fn mix(c: &ControlInputs) -> [f64; 4] {
    let base = K_VERTICAL_THRUST + c.vertical_input;
    [
        base - c.roll_input + c.pitch_input - c.yaw_input,
        base + c.roll_input + c.pitch_input + c.yaw_input,
        base - c.roll_input - c.pitch_input + c.yaw_input,
        base + c.roll_input - c.pitch_input - c.yaw_input,
    ]
    .map(|w| w.clamp(-MAX_OMEGA, MAX_OMEGA))
}

/// Total body-frame force and torque about the centre of mass from four motor speeds:
/// thrust `2.6e-4·ω²` along body z at each prop, drag torque `5.2e-6·ω²` about body z.
pub fn wrench(omega: &[f64; 4], arms: &[Vector3<f64>; 4]) -> (Vector3<f64>, Vector3<f64>) {
    let mut force = Vector3::zeros();
    let mut torque = Vector3::zeros();
    for i in 0..4 {
        let w2 = omega[i] * omega[i];
        let f = Vector3::new(0.0, 0.0, THRUST_K * w2);
        force += f;
        torque += arms[i].cross(&f);
        torque.z += SPIN[i] * DRAG_K * w2;
    }
    (force, torque)
}

/// How a UAV follows its coverage path: the mission option `uav_flight`
/// (docs/model.md §3.3).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum UavFlight {
    /// The study's: the position law seeks the waypoint itself, so the UAV flies straight
    /// at it from wherever it is and, underdamped, passes it. At a lane's end it swings
    /// wide of the next lane and then flies a straight line from there to that lane's far
    /// end: on the study's 3 m lanes a few centimetres, on a 64 m site's lanes metres off
    /// the lane, leaving strips of floor its camera never sees.
    #[default]
    Reference,
    /// An improvement: the target is a point [`LANE_LOOKAHEAD_M`] ahead on the segment
    /// from the last waypoint to the next (the waypoint itself within that distance of
    /// it), and the error is damped by the airframe's velocity as on the flights home
    /// ([`K_DAMP_XY`], [`K_DAMP_Z`]): the UAV converges onto the lane, cruises along it at
    /// the same saturated tilt and stops at each waypoint instead of passing it.
    Lane,
}

snake_enum!(UavFlight { Reference => "reference", Lane => "lane" });

/// How far ahead on its lane a [`UavFlight::Lane`] UAV aims, m: far enough that the
/// damped along-track error still saturates the tilt at the study's cruise speed
/// (`2 · (3 − 1.71 s · 0.8 m/s) > 2`), so it cruises as fast as the reference law.
pub const LANE_LOOKAHEAD_M: f64 = 3.0;

/// The waypoint follower's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightPhase {
    /// Flying to waypoint `n`.
    Flying(usize),
    /// Holding the last waypoint.
    Hovering,
}

/// Follows a list of waypoints with the docs/model.md §3.3 reached test; hovers after the last.
#[derive(Debug, Clone)]
pub struct WaypointFollower {
    waypoints: Vec<[f64; 3]>,
    phase: FlightPhase,
    /// Where the current leg starts: the last waypoint reached (the start position before
    /// the first).
    from: [f64; 3],
}

impl WaypointFollower {
    /// Start at the first waypoint (an empty list hovers at `hover`).
    pub fn new(waypoints: Vec<[f64; 3]>, hover: [f64; 3]) -> Self {
        let (waypoints, phase) = if waypoints.is_empty() {
            (vec![hover], FlightPhase::Hovering)
        } else {
            (waypoints, FlightPhase::Flying(0))
        };
        Self {
            waypoints,
            phase,
            from: hover,
        }
    }

    /// The point [`LANE_LOOKAHEAD_M`] ahead of `p`'s projection on the current leg (from
    /// the last waypoint to the target, horizontally; the altitude interpolated along it),
    /// the target itself when that is nearer; the target when hovering.
    pub fn lane_target(&self, p: [f64; 3]) -> [f64; 3] {
        let (a, b) = (self.from, self.target());
        if self.phase == FlightPhase::Hovering {
            return b;
        }
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        if len < 1e-9 {
            return b;
        }
        let along = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len;
        let u = (along.max(0.0) + LANE_LOOKAHEAD_M) / len;
        if u >= 1.0 {
            return b;
        }
        [a[0] + u * d[0], a[1] + u * d[1], a[2] + u * (b[2] - a[2])]
    }

    /// Current target.
    pub fn target(&self) -> [f64; 3] {
        match self.phase {
            FlightPhase::Flying(i) => self.waypoints[i],
            FlightPhase::Hovering => *self.waypoints.last().expect("non-empty"),
        }
    }

    /// Index of the current target waypoint.
    pub fn index(&self) -> usize {
        match self.phase {
            FlightPhase::Flying(i) => i,
            FlightPhase::Hovering => self.waypoints.len() - 1,
        }
    }

    /// Current phase.
    pub fn phase(&self) -> FlightPhase {
        self.phase
    }

    /// State name for frames and events.
    pub fn state_name(&self) -> &'static str {
        match self.phase {
            FlightPhase::Flying(_) => "flying",
            FlightPhase::Hovering => "hovering",
        }
    }

    /// Apply the reached test at GPS position `p`; returns `true` when the last waypoint
    /// has just been reached (coverage finished).
    pub fn update(&mut self, p: [f64; 3]) -> bool {
        match self.phase {
            FlightPhase::Hovering => false,
            FlightPhase::Flying(i) => {
                let t = self.waypoints[i];
                let dxy = ((t[0] - p[0]).powi(2) + (t[1] - p[1]).powi(2)).sqrt();
                if dxy < REACHED_XY && (t[2] - p[2]).abs() < REACHED_Z {
                    self.from = t;
                    if i + 1 < self.waypoints.len() {
                        self.phase = FlightPhase::Flying(i + 1);
                        false
                    } else {
                        self.phase = FlightPhase::Hovering;
                        true
                    }
                } else {
                    false
                }
            }
        }
    }
}

/// The whole on-board stack: waypoint follower → cascaded controller → mixer → wrench.
#[derive(Debug, Clone)]
pub struct FlightController {
    /// Waypoint list and progress.
    pub follower: WaypointFollower,
    arms: [Vector3<f64>; 4],
    /// Last motor speeds (FL, FR, RL, RR), rad/s.
    pub omega: [f64; 4],
}

impl FlightController {
    /// A controller for a coverage path; hovers at `start` if the path is empty.
    pub fn new(waypoints: Vec<[f64; 3]>, start: [f64; 3]) -> Self {
        Self {
            follower: WaypointFollower::new(waypoints, start),
            arms: prop_arms(),
            omega: [0.0; 4],
        }
    }

    /// One control step: update the reached test, then compute the body-frame force and
    /// torque to apply. The returned flag is `true` on the step the last waypoint is reached.
    pub fn step(&mut self, s: &FlightSensors) -> (Vector3<f64>, Vector3<f64>, bool) {
        let finished = self.follower.update(s.position);
        let c = control_inputs(self.follower.target(), s);
        self.omega = mix(&c);
        let (f, t) = wrench(&self.omega, &self.arms);
        (f, t, finished)
    }

    /// One control step along the path in the `flight` mode: [`Self::step`] for the
    /// study's law (which reads no velocity), else the lane law of [`UavFlight::Lane`],
    /// damped by the velocity `v` (m/s, world frame, as [`Self::fly_to`]).
    pub fn follow(
        &mut self,
        flight: UavFlight,
        s: &FlightSensors,
        v: [f64; 3],
    ) -> (Vector3<f64>, Vector3<f64>, bool) {
        match flight {
            UavFlight::Reference => self.step(s),
            UavFlight::Lane => {
                let finished = self.follower.update(s.position);
                let target = self.follower.lane_target(s.position);
                let (f, t) = self.fly_to(target, s, v);
                (f, t, finished)
            }
        }
    }

    /// One control step towards `target` with the waypoint follower paused (the flights
    /// home and back of [`endurance`]), damped by the velocity `v` (m/s, world frame):
    /// the body-frame force and torque. The reference's law is proportional in the
    /// position error alone, and so underdamped (it passes its waypoints, and overshoots
    /// a point it must stop at by about a third of its approach); to stop over a pad the
    /// error is taken as `E − K·v` ([`K_DAMP_XY`], [`K_DAMP_Z`]: critical damping of the
    /// linearised loops), a PD position loop. The velocity is the airframe's own (ground
    /// truth: a real flight controller's fused GPS and inertial estimate; the study's
    /// waypoint legs do not read it).
    pub fn fly_to(
        &mut self,
        target: [f64; 3],
        s: &FlightSensors,
        v: [f64; 3],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let damped = [
            target[0] - K_DAMP_XY * v[0],
            target[1] - K_DAMP_XY * v[1],
            target[2] - K_DAMP_Z * v[2],
        ];
        let c = control_inputs(damped, s);
        self.omega = mix(&c);
        wrench(&self.omega, &self.arms)
    }

    /// Motors off (on the pad): no force, no torque.
    pub fn motors_off(&mut self) -> (Vector3<f64>, Vector3<f64>) {
        self.omega = [0.0; 4];
        (Vector3::zeros(), Vector3::zeros())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn level_at(p: [f64; 3]) -> FlightSensors {
        FlightSensors {
            position: p,
            rpy: [0.0; 3],
            rates: [0.0; 2],
        }
    }

    #[test]
    fn disturbances_follow_the_error_and_saturate() {
        // E = (0.5, −0.25, 0): pitch_d = −1, roll_d = −0.5.
        let c = control_inputs([1.5, 0.75, 2.0], &level_at([1.0, 1.0, 2.0]));
        assert!((c.pitch_disturbance + 1.0).abs() < 1e-12);
        assert!((c.roll_disturbance + 0.5).abs() < 1e-12);
        // Large errors saturate at ±2.
        let c = control_inputs([-5.0, 9.0, 2.0], &level_at([0.0, 0.0, 2.0]));
        assert_eq!(c.pitch_disturbance, 2.0);
        assert_eq!(c.roll_disturbance, 2.0);
    }

    #[test]
    fn vertical_law_is_three_times_the_clamped_cube() {
        // E_z = 0: a = 0.6, 3·0.216 = 0.648.
        let c = control_inputs([0.0, 0.0, 1.0], &level_at([0.0, 0.0, 1.0]));
        assert!((c.vertical_input - 0.648).abs() < 1e-12);
        // E_z = −0.8: a = −0.2 → −0.024.
        let c = control_inputs([0.0, 0.0, 1.0], &level_at([0.0, 0.0, 1.8]));
        assert!((c.vertical_input + 0.024).abs() < 1e-12);
        // E_z = 1.5: clamp to 1 → 3.
        let c = control_inputs([0.0, 0.0, 2.0], &level_at([0.0, 0.0, 0.5]));
        assert!((c.vertical_input - 3.0).abs() < 1e-12);
    }

    #[test]
    fn attitude_inputs_combine_angle_rate_and_disturbance() {
        let s = FlightSensors {
            position: [0.0, 0.0, 1.0],
            rpy: [0.02, -0.01, 0.0],
            rates: [0.3, -0.2],
        };
        // target straight ahead by 0.1 m and 0.1 m to the left.
        let c = control_inputs([0.1, 0.1, 1.0], &s);
        // roll: 50·0.02 + 0.3 + 0.2 = 1.5 ; pitch: 30·(−0.01) − 0.2 − 0.2 = −0.7
        assert!((c.roll_input - 1.5).abs() < 1e-12);
        assert!((c.pitch_input + 0.7).abs() < 1e-12);
        // angles beyond ±1 rad are clamped.
        let s = FlightSensors {
            rpy: [2.0, -3.0, 0.0],
            ..level_at([0.0, 0.0, 1.0])
        };
        let c = control_inputs([0.0, 0.0, 1.0], &s);
        assert!((c.roll_input - 50.0).abs() < 1e-12);
        assert!((c.pitch_input + 30.0).abs() < 1e-12);
    }

    #[test]
    fn error_is_taken_in_the_yaw_frame() {
        // Yawed +90°: a target at +y world is straight ahead → pitch_d = −2·E_x(body).
        let s = FlightSensors {
            rpy: [0.0, 0.0, std::f64::consts::FRAC_PI_2],
            ..level_at([0.0, 0.0, 1.0])
        };
        let c = control_inputs([0.0, 0.4, 1.0], &s);
        assert!((c.pitch_disturbance + 0.8).abs() < 1e-12);
        assert!(c.roll_disturbance.abs() < 1e-12);
    }

    #[test]
    fn mixer_signs_match_the_reference() {
        let c = ControlInputs {
            pitch_disturbance: 0.0,
            roll_disturbance: 0.0,
            vertical_input: 1.0,
            roll_input: 2.0,
            pitch_input: 3.0,
            yaw_input: 0.5,
        };
        // base 69.5; FL −r +p −y; FR +r +p +y; RL −r −p +y; RR +r −p −y.
        assert_eq!(mix(&c), [70.0, 75.0, 65.0, 68.0]);
        let big = ControlInputs {
            vertical_input: 1000.0,
            ..c
        };
        assert!(mix(&big).iter().all(|w| *w == MAX_OMEGA));
    }

    #[test]
    fn centre_of_mass_is_the_thrust_centroid() {
        let c = centre_of_mass();
        assert!((c.x + 0.061_15).abs() < 1e-9);
        assert!(c.y.abs() < 1e-12);
        let arms = prop_arms();
        assert!((arms[0].x - 0.116_05).abs() < 1e-9 && (arms[2].x + 0.116_05).abs() < 1e-9);
    }

    #[test]
    fn equal_speeds_give_pure_thrust_and_no_torque() {
        let (f, t) = wrench(&[100.0; 4], &prop_arms());
        // 4 · 2.6e-4 · 1e4 = 10.4 N.
        assert!((f.z - 10.4).abs() < 1e-12);
        assert!(t.x.abs() < 1e-12);
        // pitch: front and rear arms are symmetric in x about the CoM.
        assert!(t.y.abs() < 1e-12);
        assert!(t.z.abs() < 1e-12);
    }

    #[test]
    fn positive_roll_input_raises_the_right_side() {
        // FR and RR faster: torque about +x must be negative (right side up = negative roll).
        let c = ControlInputs {
            pitch_disturbance: 0.0,
            roll_disturbance: 0.0,
            vertical_input: 0.0,
            roll_input: 5.0,
            pitch_input: 0.0,
            yaw_input: 0.0,
        };
        let (_, t) = wrench(&mix(&c), &prop_arms());
        assert!(t.x < 0.0);
        // positive pitch input (front faster) pushes the nose up: torque about +y < 0.
        let c = ControlInputs {
            roll_input: 0.0,
            pitch_input: 5.0,
            ..c
        };
        let (_, t) = wrench(&mix(&c), &prop_arms());
        assert!(t.y < 0.0);
        // positive yaw input turns counter-clockwise.
        let c = ControlInputs {
            pitch_input: 0.0,
            yaw_input: 5.0,
            ..c
        };
        let (_, t) = wrench(&mix(&c), &prop_arms());
        assert!(t.z > 0.0);
        // drag torque value for one motor: 5.2e-6 · 100² = 0.052.
        let (_, t) = wrench(&[100.0, 0.0, 0.0, 0.0], &prop_arms());
        assert!((t.z + 0.052).abs() < 1e-12);
    }

    #[test]
    fn follower_reaches_with_both_tolerances_then_hovers() {
        let mut f = WaypointFollower::new(vec![[0.0, 0.0, 1.0], [1.0, 0.0, 2.0]], [0.0; 3]);
        assert!(!f.update([0.15, 0.1, 1.05])); // 0.18 m, 0.05 m: reached
        assert_eq!(f.index(), 1);
        assert!(!f.update([1.0, 0.0, 1.85])); // altitude off by 0.15
        assert!(!f.update([1.0, 0.21, 2.0])); // horizontal 0.21
        assert!(f.update([1.1, 0.1, 1.95]));
        assert_eq!(f.phase(), FlightPhase::Hovering);
        assert_eq!(f.target(), [1.0, 0.0, 2.0]);
        assert!(!f.update([1.0, 0.0, 2.0]));
    }
}

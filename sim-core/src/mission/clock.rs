//! The laps of a profiled step ([`StepClock`], [`StepPart`]) and the clock that ignores them.

/// Which part of a step just ended, for [`Mission::step_profiled`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepPart {
    /// Our sensors, cameras, detection, radio and controllers.
    Ours,
    /// rapier's own `PhysicsPipeline::step`.
    Physics,
}

/// Receives a lap mark after each part of a profiled step.
pub trait StepClock {
    /// The part that just ended.
    fn lap(&mut self, part: StepPart);
}

/// A clock that ignores laps ([`Mission::step`]).
pub(super) struct NoClock;

impl StepClock for NoClock {
    #[inline]
    fn lap(&mut self, _part: StepPart) {}
}

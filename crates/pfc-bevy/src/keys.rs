//! What the keyboard flies: the `bevy_fly` example's keys as plain data ([`Keys`]), and what they
//! do to an aircraft's [`FlightControls`](crate::FlightControls) ([`PilotInput::apply`]).
//!
//! The example reads Bevy's `ButtonInput<KeyCode>` into a [`Keys`] every frame (a gamepad adds
//! to the [`PilotInput`]); the headless circuit test (`tests/circuit.rs`) presses the same
//! [`Keys`] frame by frame, so that it flies exactly what a person at the keyboard flies:
//!
//! | key held | `bevy_fly` | what it does |
//! |---|---|---|
//! | [`Keys::nose_up`] / [`Keys::nose_down`] | ↓ / ↑ | pitch input +1 / −1 (full deflection while held, 0 when released) |
//! | [`Keys::roll_left`] / [`Keys::roll_right`] | ← / → | roll input −1 / +1 |
//! | [`Keys::yaw_left`] / [`Keys::yaw_right`] | A / D | yaw input −1 / +1 (rudder, and the nose wheel on the ground) |
//! | [`Keys::throttle_up`] / [`Keys::throttle_down`] | W / S | throttle up / down at [`THROTTLE_RATE_PER_S`] while held |
//! | [`Keys::flaps_down`] / [`Keys::flaps_up`] | F / R | pressed this frame: the flap lever one [`FLAP_STEP`] down / up |
//! | [`Keys::brakes`] | B | both toe brakes full while held |
//!
//! Stick keys act at once and in full, as a keyboard does: finer control is a matter of tapping.
//! The throttle and the flap lever keep their position between frames.

use pfc_core::controls::ControlInputs;
use pfc_core::math::Real;

/// How fast a held throttle key moves the throttle, per second: full range in 2 s, slow enough
/// to set a power by holding the key for a moment.
pub const THROTTLE_RATE_PER_S: Real = 0.5;
/// One press of a flap key moves the lever this much: four steps from up to full.
pub const FLAP_STEP: Real = 0.25;

/// The keys held in one frame (see the [module](self) docs); the flap keys count when pressed in
/// this frame only.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Keys {
    /// Stick back (↓): nose up.
    pub nose_up: bool,
    /// Stick forward (↑): nose down.
    pub nose_down: bool,
    /// Roll left (←).
    pub roll_left: bool,
    /// Roll right (→).
    pub roll_right: bool,
    /// Left pedal (A).
    pub yaw_left: bool,
    /// Right pedal (D).
    pub yaw_right: bool,
    /// Throttle up (W).
    pub throttle_up: bool,
    /// Throttle down (S).
    pub throttle_down: bool,
    /// Flap lever one step down (F), pressed this frame.
    pub flaps_down: bool,
    /// Flap lever one step up (R), pressed this frame.
    pub flaps_up: bool,
    /// Both toe brakes (B).
    pub brakes: bool,
}

/// +1 for `pos` alone, −1 for `neg` alone, 0 for both or neither.
fn axis(neg: bool, pos: bool) -> Real {
    Real::from(i8::from(pos) - i8::from(neg))
}

impl Keys {
    /// What these keys command this frame.
    pub fn input(&self) -> PilotInput {
        PilotInput {
            pitch: axis(self.nose_down, self.nose_up),
            roll: axis(self.roll_left, self.roll_right),
            yaw: axis(self.yaw_left, self.yaw_right),
            throttle_rate: axis(self.throttle_down, self.throttle_up),
            flap_steps: i32::from(self.flaps_down) - i32::from(self.flaps_up),
            brake: Real::from(u8::from(self.brakes)),
        }
    }
}

/// One frame's command from the keyboard or a gamepad, before it reaches the controls.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PilotInput {
    /// Pitch input, −1 (nose down) to 1 (nose up).
    pub pitch: Real,
    /// Roll input, −1 (left) to 1 (right).
    pub roll: Real,
    /// Yaw input, −1 (left) to 1 (right).
    pub yaw: Real,
    /// Throttle movement, −1 to 1 of [`THROTTLE_RATE_PER_S`].
    pub throttle_rate: Real,
    /// Flap lever steps of [`FLAP_STEP`] this frame, positive down (more flap).
    pub flap_steps: i32,
    /// Both toe brakes, 0 to 1.
    pub brake: Real,
}

impl PilotInput {
    /// Set `controls` for a frame of `dt_s` seconds: pitch, roll, yaw and the brakes as
    /// commanded, the throttle moved by `throttle_rate · THROTTLE_RATE_PER_S · dt_s` and the flap
    /// lever by `flap_steps · FLAP_STEP`, each kept within [0, 1].
    pub fn apply(&self, dt_s: Real, controls: &mut ControlInputs) {
        controls.pitch = self.pitch.clamp(-1.0, 1.0);
        controls.roll = self.roll.clamp(-1.0, 1.0);
        controls.yaw = self.yaw.clamp(-1.0, 1.0);
        controls.throttle =
            (controls.throttle + self.throttle_rate * THROTTLE_RATE_PER_S * dt_s).clamp(0.0, 1.0);
        controls.flaps = (controls.flaps + self.flap_steps as Real * FLAP_STEP).clamp(0.0, 1.0);
        let brake = self.brake.clamp(0.0, 1.0);
        controls.brake_left = brake;
        controls.brake_right = brake;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// W held for 1 s at 120 Hz from idle: 0.5 (the rate × 1 s); then F pressed twice: 0.5 of flap;
    /// ↓ and → held: pitch +1, roll +1; both pitch keys: 0.
    #[test]
    fn keys_move_the_controls_as_the_table_says() {
        let mut c = ControlInputs::default();
        let w = Keys {
            throttle_up: true,
            ..Default::default()
        };
        for _ in 0..120 {
            w.input().apply(1.0 / 120.0, &mut c);
        }
        assert!((c.throttle - 0.5).abs() < 1e-5, "{}", c.throttle);
        let f = Keys {
            flaps_down: true,
            ..Default::default()
        };
        f.input().apply(1.0 / 120.0, &mut c);
        f.input().apply(1.0 / 120.0, &mut c);
        assert_eq!(c.flaps, 0.5);
        let stick = Keys {
            nose_up: true,
            roll_right: true,
            brakes: true,
            ..Default::default()
        };
        stick.input().apply(1.0 / 120.0, &mut c);
        assert_eq!((c.pitch, c.roll, c.yaw), (1.0, 1.0, 0.0));
        assert_eq!((c.brake_left, c.brake_right), (1.0, 1.0));
        let both = Keys {
            nose_up: true,
            nose_down: true,
            ..Default::default()
        };
        both.input().apply(1.0 / 120.0, &mut c);
        assert_eq!((c.pitch, c.brake_left), (0.0, 0.0));
    }
}

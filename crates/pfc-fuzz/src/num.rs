//! [`Num`]: a float the fuzzer can steer, and the float comparisons the properties use.
//!
//! A fuzzer that draws a float as 32 raw bits almost never lands on the values where the code
//! branches: 600 m/s, exactly zero, 10⁶, the largest finite `f32`. [`Num`] lets it pick one of
//! three shapes: any bit pattern (NaN payloads, subnormals, infinities), one of [`SPECIAL`] (the
//! guards' and validators' limits and the numbers that overflow a square), or a small decimal in
//! hundredths (the values a definition or a flight usually holds). Every input of the structured
//! targets is built from it.

use arbitrary::Arbitrary;
use pfc_core::guards::{MAX_AIRSPEED, MAX_ANGULAR_SPEED, MAX_BODY_SPEED, RESET_SPEED};
use pfc_core::math::{Quat, Real, Vec3};
use pfc_core::signals::SAFE_NUM_LIMIT;

/// The values where pfc's guards, clamps and validators sit, and the ones that break arithmetic:
/// signed zeros, the limits of `f32`, the speeds of [`pfc_core::guards`], SafeNum's limit, the
/// square roots of the overflow threshold and the non-finite values.
pub const SPECIAL: [Real; 24] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    Real::MIN_POSITIVE,
    1.0e-30,
    1.0e-7,
    Real::EPSILON,
    MAX_AIRSPEED,
    MAX_BODY_SPEED,
    MAX_ANGULAR_SPEED,
    RESET_SPEED,
    SAFE_NUM_LIMIT,
    1.0e19,
    -1.0e19,
    1.0e30,
    -1.0e30,
    Real::MAX,
    Real::MIN,
    Real::INFINITY,
    Real::NEG_INFINITY,
    Real::NAN,
    -Real::NAN,
];

/// A float drawn in one of three shapes (see the [module](self) docs).
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Num {
    /// Any bit pattern.
    Bits(u32),
    /// One of [`SPECIAL`] (the index wraps).
    Special(u8),
    /// A small decimal: the integer in hundredths (±327.67).
    Hundredths(i16),
}

impl Num {
    /// The float.
    pub fn value(self) -> Real {
        match self {
            Num::Bits(b) => Real::from_bits(b),
            Num::Special(i) => SPECIAL[usize::from(i) % SPECIAL.len()],
            Num::Hundredths(h) => Real::from(h) / 100.0,
        }
    }
}

/// A vector of three [`Num`]s.
pub fn vec3(v: [Num; 3]) -> Vec3 {
    Vec3::new(v[0].value(), v[1].value(), v[2].value())
}

/// A quaternion of four [`Num`]s (w, i, j, k), taken as it is: not normalized, possibly zero or
/// non-finite, the way a broken physics engine could hand it over.
pub fn raw_quat(q: [Num; 4]) -> Quat {
    Quat::new_unchecked(nalgebra::Quaternion::new(
        q[0].value(),
        q[1].value(),
        q[2].value(),
        q[3].value(),
    ))
}

/// True when every component is finite.
pub fn finite(v: &Vec3) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// `|v| ≤ max`, up to the rounding of the scaling that clamped it: [`pfc_core::guards::clamp_length`]
/// multiplies by `max / |v|`, which lands within a few ulps of `max`.
pub fn within_length(v: &Vec3, max: Real) -> bool {
    const CLAMP_ROUNDING: Real = 1.0e-5;
    v.norm() <= max * (1.0 + CLAMP_ROUNDING)
}

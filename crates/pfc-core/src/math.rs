//! The scalar type, the vector types and the math shim.
//!
//! Every transcendental function the model calls goes through this file, so the same source builds
//! with the platform's `libm` (feature `std`) or with the pure-Rust [`libm`](https://docs.rs/libm)
//! crate (feature `libm`, for `no_std` targets). The pattern is glam's `src/f32/math.rs`: the core
//! writes `math::sin(x)`, never `x.sin()`.
//!
//! When both features are on, `std` wins.

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("pfc-core needs one of the features `std` or `libm` for its float math");

/// The scalar used everywhere in pfc: `f32`, the precision of rapier's default build.
pub type Real = f32;
/// A 3-vector of [`Real`] (nalgebra).
pub type Vec3 = nalgebra::Vector3<Real>;
/// A unit quaternion of [`Real`]: an orientation or a rotation (nalgebra).
pub type Quat = nalgebra::UnitQuaternion<Real>;

/// π.
pub const PI: Real = core::f32::consts::PI;
/// Radians per degree.
pub const DEG_TO_RAD: Real = PI / 180.0;
/// Degrees per radian.
pub const RAD_TO_DEG: Real = 180.0 / PI;

/// Degrees to radians.
#[inline]
pub fn rad(deg: Real) -> Real {
    deg * DEG_TO_RAD
}

/// Radians to degrees.
#[inline]
pub fn deg(rad: Real) -> Real {
    rad * RAD_TO_DEG
}

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident => $std:ident, $libm:ident;)*) => {$(
        $(#[$doc])*
        #[inline]
        pub fn $name(x: Real) -> Real {
            #[cfg(feature = "std")]
            {
                x.$std()
            }
            #[cfg(not(feature = "std"))]
            {
                libm::$libm(x)
            }
        }
    )*};
}

unary! {
    /// Sine of an angle in radians.
    sin => sin, sinf;
    /// Cosine of an angle in radians.
    cos => cos, cosf;
    /// Arc sine, in radians; NaN outside [−1, 1] (clamp first).
    asin => asin, asinf;
    /// Arc cosine, in radians; NaN outside [−1, 1] (clamp first).
    acos => acos, acosf;
    /// Square root.
    sqrt => sqrt, sqrtf;
    /// e^x.
    exp => exp, expf;
}

/// Four-quadrant arc tangent of `y / x`, in radians in (−π, π].
#[inline]
pub fn atan2(y: Real, x: Real) -> Real {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2f(y, x)
    }
}

/// `x` raised to the power `y`.
#[inline]
pub fn powf(x: Real, y: Real) -> Real {
    #[cfg(feature = "std")]
    {
        x.powf(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::powf(x, y)
    }
}

/// Absolute value (no libm needed).
#[inline]
pub fn abs(x: Real) -> Real {
    if x < 0.0 { -x } else { x }
}

/// `x` limited to `[lo, hi]`. NaN passes through unchanged; callers guard NaN separately.
#[inline]
pub fn clamp(x: Real, lo: Real, hi: Real) -> Real {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// Linear interpolation: `a` at `t = 0`, `b` at `t = 1`.
#[inline]
pub fn lerp(a: Real, b: Real, t: Real) -> Real {
    a + (b - a) * t
}

/// Sign of `x` as ±1 (`+1` for zero).
#[inline]
pub fn signum(x: Real) -> Real {
    if x < 0.0 { -1.0 } else { 1.0 }
}

/// An angle in degrees wrapped to `[0, 360)`.
#[inline]
pub fn wrap_360(deg: Real) -> Real {
    // Fast path, same result: `%` (a software fmod) returns x itself for |x| < 360.
    if deg > -360.0 && deg < 360.0 {
        return if deg < 0.0 {
            let d = deg + 360.0;
            if d >= 360.0 { 0.0 } else { d }
        } else {
            deg
        };
    }
    let mut d = deg % 360.0;
    if d < 0.0 {
        d += 360.0;
    }
    if d >= 360.0 { 0.0 } else { d }
}

/// An angle in degrees wrapped to `(−180, 180]`.
#[inline]
pub fn wrap_180(deg: Real) -> Real {
    let d = wrap_360(deg);
    if d > 180.0 { d - 360.0 } else { d }
}

/// True when all three components are finite.
#[inline]
pub fn is_finite_vec(v: &Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

//! Speed-scaled angular damping and fuselage drag.
//!
//! # Angular damping (docs/model.md §5)
//!
//! Real aerodynamic rate damping grows with airspeed. A constant damper would kill control authority
//! when slow and be too weak when fast, so the core's stability aid scales with speed:
//!
//! ```text
//! speed_factor = clamp(airspeed / 80 m/s, 0.1, 1.5)
//! ω ← ω · (1 − min(angular_damping · speed_factor · dt, 1))
//! ```
//!
//! Keep `angular_damping` modest: it must not fight the controls. With per-surface airflow
//! ([`crate::aircraft::AirflowMode::PerSurface`]) the surfaces add physical rate damping of their own.
//!
//! # Fuselage drag
//!
//! The fuselage is a drag area CdA at the centre of mass: F = −½·ρ·|v|·CdA·v, N, with v the
//! airspeed vector (m/s) and CdA in m².

use crate::math::{self, Real, Vec3};

/// Airspeed at which the damping factor is 1, m/s.
pub const DAMPING_REFERENCE_SPEED: Real = 80.0;
/// Smallest speed factor: some damping even at rest.
pub const DAMPING_MIN_FACTOR: Real = 0.1;
/// Largest speed factor.
pub const DAMPING_MAX_FACTOR: Real = 1.5;

/// The airspeed-dependent factor, clamp(airspeed/80, 0.1, 1.5).
#[inline]
pub fn speed_factor(airspeed: Real) -> Real {
    let s = if airspeed.is_nan() { 0.0 } else { airspeed };
    math::clamp(
        s / DAMPING_REFERENCE_SPEED,
        DAMPING_MIN_FACTOR,
        DAMPING_MAX_FACTOR,
    )
}

/// The multiplier applied to the angular velocity in one tick: 1 − min(k·speed_factor·dt, 1).
///
/// `angular_damping` is in 1/s, `airspeed` in m/s, `dt` in s.
///
/// ```
/// use pfc_core::damping::angular_damping_multiplier;
/// // 2 /s at 80 m/s over 1/60 s: 1 − 2·1·(1/60).
/// assert!((angular_damping_multiplier(2.0, 80.0, 1.0 / 60.0) - (1.0 - 2.0 / 60.0)).abs() < 1e-7);
/// ```
#[inline]
pub fn angular_damping_multiplier(angular_damping: Real, airspeed: Real, dt: Real) -> Real {
    let k = angular_damping * speed_factor(airspeed) * dt;
    1.0 - if k < 1.0 { k } else { 1.0 }
}

/// Fuselage drag force, N: −½·ρ·|v|·CdA·v.
///
/// `airflow` is the velocity relative to the air, m/s; `drag_area` CdA, m²; `density` ρ, kg/m³.
#[inline]
pub fn fuselage_drag(airflow: Vec3, drag_area: Real, density: Real) -> Vec3 {
    airflow * (-0.5 * density * airflow.norm() * drag_area)
}

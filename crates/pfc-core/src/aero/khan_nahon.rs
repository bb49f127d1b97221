//! Khan & Nahon's closed forms (docs/model.md §2.2): the finite-wing slope, the flap effectiveness
//! and viscous factor, the deep-stall drag, the finite plate's normal force and the quarter-chord
//! moment. Pure functions of their arguments, importing nothing of the parent `aero`, which
//! assembles them into the lift model and re-exports the public ones.

use crate::math::{self, PI, Real};

/// Khan & Nahon: deflection limit of the flap model, rad (±50°).
pub const KN_MAX_DEFLECTION: Real = 50.0 * math::DEG_TO_RAD;
/// Khan & Nahon: largest flap chord fraction the thin-airfoil flap model accepts.
pub const KN_MAX_FLAP_FRACTION: Real = 0.4;
/// Khan & Nahon: the stall transition width at zero deflection, rad (10°).
pub const KN_TRANSITION: Real = 10.0 * math::DEG_TO_RAD;
/// Khan & Nahon: how much the transition narrows or widens at the full ±50° deflection, rad (5°).
pub const KN_TRANSITION_SPREAD: Real = 5.0 * math::DEG_TO_RAD;

/// Khan & Nahon's finite-wing lift slope: a = a2D·AR / (AR + 2·(AR + 4)/(AR + 2)).
pub fn kn_corrected_slope(lift_slope_2d: Real, aspect_ratio: Real) -> Real {
    let ar = aspect_ratio;
    lift_slope_2d * ar / (ar + 2.0 * (ar + 4.0) / (ar + 2.0))
}

/// Thin-airfoil flap effectiveness τ = 1 − (θ − sin θ)/π with θ = acos(2E − 1), E clamped to
/// [0, 0.4].
pub fn kn_flap_effectiveness(flap_fraction: Real) -> Real {
    let e = math::clamp(flap_fraction, 0.0, KN_MAX_FLAP_FRACTION);
    let x = math::clamp(2.0 * e - 1.0, -1.0, 1.0);
    // θ ∈ [0, π], so sin θ = √(1 − x²) and θ = atan2(sin θ, x).
    let sin_theta = math::sqrt(1.0 - x * x);
    let theta = math::atan2_poly(sin_theta, x);
    1.0 - (theta - sin_theta) / PI
}

/// Viscous flap factor η: 0.8 up to 10° of deflection, falling linearly to 0.4 at 60°.
pub fn kn_viscous_factor(delta: Real) -> Real {
    const LO: Real = 10.0 * math::DEG_TO_RAD;
    const HI: Real = 60.0 * math::DEG_TO_RAD;
    const INV_WIDTH: Real = 1.0 / (HI - LO);
    let d = math::abs(delta);
    if d <= LO {
        0.8
    } else if d >= HI {
        0.4
    } else {
        math::lerp(0.8, 0.4, (d - LO) * INV_WIDTH)
    }
}

/// The deep-stall drag coefficient at 90°: Cd90 = 1.98 − 0.0426·δ² + 0.21·δ (δ in rad).
#[inline]
pub fn kn_cd90(delta: Real) -> Real {
    1.98 - 0.0426 * delta * delta + 0.21 * delta
}

/// The finite-plate term 0.41·(1 − e^(−17/AR)) of [`kn_stall_normal`].
pub(crate) fn kn_finite_plate(aspect_ratio: Real) -> Real {
    0.41 * (1.0 - math::exp(-17.0 / aspect_ratio))
}

/// Khan & Nahon's normal-force coefficient of a finite plate at effective angle `alpha_e`:
/// Cn = Cd90·sin αe·(1/(0.56 + 0.44·|sin αe|) − 0.41·(1 − e^(−17/AR))).
pub fn kn_stall_normal(cd90: Real, alpha_e: Real, aspect_ratio: Real) -> Real {
    kn_normal(
        cd90,
        math::sin_cos_poly(alpha_e).0,
        kn_finite_plate(aspect_ratio),
    )
}

/// [`kn_stall_normal`] from sin αe and the finite-plate term.
#[inline]
pub(crate) fn kn_normal(cd90: Real, sin_ae: Real, finite: Real) -> Real {
    cd90 * sin_ae * (1.0 / (0.56 + 0.44 * math::abs(sin_ae)) - finite)
}

/// Quarter-chord moment from the normal force: Cm = −Cn·(0.25 − 0.175·(1 − 2|αe|/π)).
///
/// |αe| is limited to 90°: in reverse flow the centre of pressure is held at mid-chord.
#[inline]
pub(crate) fn kn_moment(cn: Real, alpha_e: Real) -> Real {
    const TWO_OVER_PI: Real = 2.0 / PI;
    let ae = math::clamp(math::abs(alpha_e), 0.0, PI / 2.0);
    -cn * (0.25 - 0.175 * (1.0 - ae * TWO_OVER_PI))
}

//! The polynomial kernels of `math` against `f64` references over dense sweeps: the accuracy the
//! module docs state.

use pfc_core::math::{self, POLY_TRIG_MAX_ARG, Real, atan2_poly, sin_cos_poly, sin_cos_reduced};
use std::f64::consts::{FRAC_PI_4, PI};

/// One `f32` ulp at the magnitude of `x`.
fn ulp(x: f64) -> f64 {
    let f = (x as Real).abs();
    if f == 0.0 {
        return Real::from_bits(1) as f64;
    }
    Real::from_bits(f.to_bits() + 1) as f64 - f as f64
}

#[test]
fn atan2_poly_is_within_two_ulp_over_the_whole_circle() {
    let n = 1 << 20;
    let (mut max_abs, mut max_ulp, mut max_std) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..n {
        let th = -PI + 2.0 * PI * (k as f64 + 0.5) / n as f64;
        // The ratio is what matters, at any magnitude.
        for scale in [1.0, 1.0e-20, 3.0e17, 7.0e-3] {
            let (y, x) = ((th.sin() * scale) as Real, (th.cos() * scale) as Real);
            let exact = (y as f64).atan2(x as f64);
            let got = atan2_poly(y, x) as f64;
            let e = (got - exact).abs();
            max_abs = max_abs.max(e);
            max_ulp = max_ulp.max(e / ulp(exact));
            max_std = max_std.max((got - y.atan2(x) as f64).abs());
        }
    }
    assert!(max_abs <= 3.2e-7, "max error {max_abs:e} rad");
    assert!(max_ulp <= 2.0, "max error {max_ulp} ulp");
    assert!(max_std <= 5.0e-7, "max difference from std {max_std:e} rad");
}

#[test]
fn atan2_poly_keeps_its_relative_accuracy_at_tiny_angles() {
    let mut y: Real = 1.0e-38;
    while y < 1.0 {
        for x in [1.0, -1.0, 0.3, 250.0] {
            for (yy, xx) in [(y, x), (x, y)] {
                let exact = (yy as f64).atan2(xx as f64);
                let e = (atan2_poly(yy, xx) as f64 - exact).abs();
                assert!(
                    e <= 2.0 * ulp(exact),
                    "atan2_poly({yy:e}, {xx}): off by {e:e}"
                );
            }
        }
        y *= 1.001;
    }
}

#[test]
fn atan2_poly_signs_zeros_and_nan_follow_ieee() {
    let pi = math::PI;
    assert_eq!(atan2_poly(0.0, 0.0).to_bits(), 0.0f32.to_bits());
    assert_eq!(atan2_poly(-0.0, 0.0).to_bits(), (-0.0f32).to_bits());
    assert_eq!(atan2_poly(0.0, -0.0), pi);
    assert_eq!(atan2_poly(-0.0, -0.0), -pi);
    assert_eq!(atan2_poly(0.0, -2.0), pi);
    assert_eq!(atan2_poly(-0.0, -2.0), -pi);
    assert_eq!(atan2_poly(3.0, 0.0), core::f32::consts::FRAC_PI_2);
    assert_eq!(atan2_poly(-3.0, 0.0), -core::f32::consts::FRAC_PI_2);
    assert_eq!(atan2_poly(1.0, Real::INFINITY), 0.0);
    assert!(atan2_poly(Real::NAN, 1.0).is_nan());
    assert!(atan2_poly(1.0, Real::NAN).is_nan());
    // Odd in y, bit for bit.
    for k in 0..1000 {
        let (y, x) = (k as Real * 0.013 - 6.0, 3.0 - k as Real * 0.0071);
        assert_eq!(atan2_poly(-y, x), -atan2_poly(y, x));
    }
}

#[test]
fn sin_cos_reduced_is_within_one_ulp_on_a_quarter_turn() {
    let n = 1 << 21;
    for k in 0..=n {
        let x = (-FRAC_PI_4 + 2.0 * FRAC_PI_4 * k as f64 / n as f64) as Real;
        let (s, c) = sin_cos_reduced(x);
        let (es, ec) = ((x as f64).sin(), (x as f64).cos());
        let (ds, dc) = ((s as f64 - es).abs(), (c as f64 - ec).abs());
        assert!(ds <= 6.0e-8 && ds <= ulp(es), "sin({x}): off by {ds:e}");
        assert!(dc <= 6.0e-8 && dc <= ulp(ec), "cos({x}): off by {dc:e}");
        let (sn, cn) = sin_cos_reduced(-x);
        assert_eq!((sn, cn), (-s, c), "odd sine, even cosine at {x}");
    }
}

#[test]
fn sin_cos_poly_is_within_8e_8_up_to_its_reduction_limit() {
    for limit in [4.0, 100.0, POLY_TRIG_MAX_ARG as f64] {
        let n = 1 << 20;
        for k in 0..=n {
            let x = (-limit + 2.0 * limit * k as f64 / n as f64) as Real;
            let (s, c) = sin_cos_poly(x);
            let (ds, dc) = (
                (s as f64 - (x as f64).sin()).abs(),
                (c as f64 - (x as f64).cos()).abs(),
            );
            assert!(ds <= 8.0e-8, "sin({x}): off by {ds:e}");
            assert!(dc <= 8.0e-8, "cos({x}): off by {dc:e}");
        }
    }
    // Multiples of π/2, where the reduction cancels most.
    for j in -5000..5000 {
        let x = (j as f64 * std::f64::consts::FRAC_PI_2) as Real;
        let (s, c) = sin_cos_poly(x);
        assert!((s as f64 - (x as f64).sin()).abs() <= 8.0e-8, "sin({x})");
        assert!((c as f64 - (x as f64).cos()).abs() <= 8.0e-8, "cos({x})");
    }
}

#[test]
fn sin_cos_poly_hands_huge_and_non_finite_arguments_to_the_shim() {
    for x in [POLY_TRIG_MAX_ARG * 1.5, -1.0e6, 3.0e30] {
        assert_eq!(sin_cos_poly(x), (math::sin(x), math::cos(x)));
    }
    for x in [Real::NAN, Real::INFINITY, Real::NEG_INFINITY] {
        let (s, c) = sin_cos_poly(x);
        assert!(s.is_nan() && c.is_nan());
    }
    assert_eq!(sin_cos_poly(0.0), (0.0, 1.0));
}

//! The Khan & Nahon 2015 lift model (docs/model.md §2.2): slope correction, flap effectiveness, deep
//! stall, continuity (including α exactly at the stall angle) and the pitching moment's sign.

mod common;

use common::{assert_close, flow_at};
use pfc_core::aero::{
    AeroParams, Coefficients, KN_TRANSITION, KN_TRANSITION_SPREAD, LiftModel, SurfaceFrame,
    coefficients, kn_corrected_slope, kn_flap_effectiveness, kn_viscous_factor, surface_force,
};
use pfc_core::math::{Real, rad};

fn kn(aspect_ratio: Real) -> AeroParams {
    AeroParams {
        aspect_ratio,
        ..AeroParams::reference(LiftModel::KhanNahon)
    }
}

#[test]
fn corrected_slope_matches_the_closed_form() {
    // a = a2D·AR / (AR + 2·(AR + 4)/(AR + 2)) with a2D = 5.5:
    // AR 2: 5.5·2/(2 + 3) = 2.2; AR 5: 5.5·5/(5 + 18/7); AR 10: 5.5·10/(10 + 28/12).
    assert_close(kn_corrected_slope(5.5, 2.0), 2.2, 1e-6, "AR 2");
    assert_close(kn_corrected_slope(5.5, 5.0), 3.632_075, 1e-5, "AR 5");
    assert_close(kn_corrected_slope(5.5, 10.0), 4.459_459, 1e-5, "AR 10");
    // The published-implementation defect divided by a2D: the slope must scale with a2D.
    assert_close(kn_corrected_slope(11.0, 2.0), 4.4, 1e-5, "a2D doubled");
}

#[test]
fn flap_effectiveness_from_thin_airfoil_theory() {
    // θ = acos(2E − 1), τ = 1 − (θ − sin θ)/π.
    assert_close(kn_flap_effectiveness(0.0), 0.0, 1e-6, "τ(0)");
    assert_close(kn_flap_effectiveness(0.1), 0.395_819, 1e-5, "τ(0.1)");
    assert_close(kn_flap_effectiveness(0.25), 0.608_998, 1e-5, "τ(0.25)");
    assert_close(kn_flap_effectiveness(0.4), 0.747_785, 1e-5, "τ(0.4)");
    // E is clamped to 0.4.
    assert_eq!(kn_flap_effectiveness(0.7), kn_flap_effectiveness(0.4));
    assert_eq!(kn_flap_effectiveness(1.0), kn_flap_effectiveness(0.4));
    assert_eq!(kn_flap_effectiveness(-0.2), 0.0);
}

#[test]
fn viscous_factor_falls_from_0_8_to_0_4() {
    assert_close(kn_viscous_factor(rad(5.0)), 0.8, 1e-6, "η(5°)");
    assert_close(kn_viscous_factor(rad(-10.0)), 0.8, 1e-6, "η(−10°)");
    assert_close(kn_viscous_factor(rad(35.0)), 0.6, 1e-5, "η(35°)");
    assert_close(kn_viscous_factor(rad(60.0)), 0.4, 1e-6, "η(60°)");
    assert_close(kn_viscous_factor(rad(80.0)), 0.4, 1e-6, "η(80°)");
}

#[test]
fn drag_at_90_degrees_matches_the_finite_plate_closed_form() {
    // At α = 90°, δ = 0 the induced angle has faded to 0, so αe = 90° and
    // Cd = Cn = Cd90·(1 − 0.41·(1 − e^(−17/AR))) with Cd90 = 1.98.
    for (ar, hand) in [(2.0, 1.168_365), (5.0, 1.195_292), (10.0, 1.316_502)] {
        let closed = 1.98 * (1.0 - 0.41 * (1.0 - (-17.0 / ar as Real).exp()));
        assert_close(closed, hand, 1e-5, "closed form");
        let c = coefficients(&kn(ar), rad(90.0), 0.0);
        assert_close(c.cd, hand, 1e-4, &format!("Cd(90°) at AR {ar}"));
        assert_close(c.cl, 0.0, 1e-4, &format!("Cl(90°) at AR {ar}"));
    }
}

#[test]
fn deep_stall_normal_force_within_15_percent_of_flat_plates() {
    // docs/model.md §9: a finite flat plate at 90° has Cn ≈ 1.17 (AR ≤ 2), 1.2 (AR 5), 1.3 (AR 10),
    // 1.5 (AR 20).
    for (ar, plate) in [(2.0, 1.17), (5.0, 1.2), (10.0, 1.3), (20.0, 1.5)] {
        let a = rad(90.0);
        let c = coefficients(&kn(ar), a, 0.0);
        let cn = c.cl * a.cos() + c.cd * a.sin();
        assert!(
            (cn - plate).abs() <= 0.15 * plate,
            "AR {ar}: Cn(90°) = {cn}, flat plate {plate}"
        );
    }
}

#[test]
fn low_angle_values_by_hand() {
    // AR 5, α = 5°: a = 3.632075, Cl = a·α = 0.316958; αi = Cl/(5π); αe = α − αi;
    // Ct = 0.02·cos αe; Cn = (Cl + Ct·sin αe)/cos αe; Cd = Cn·sin αe + Ct·cos αe = 0.041296;
    // Cm = −Cn·(0.25 − 0.175·(1 − 2αe/π)) = −0.026310.
    let c = coefficients(&kn(5.0), rad(5.0), 0.0);
    assert_close(c.cl, 0.316_958, 1e-5, "Cl(5°)");
    assert_close(c.cd, 0.041_296, 1e-5, "Cd(5°)");
    assert_close(c.cm, -0.026_310, 1e-5, "Cm(5°)");
}

#[test]
fn flap_lift_increment_by_hand() {
    // E = 0.25, δ = 10°, AR 5: ΔCl = a·τ·η·δ with τ(0.25) = 0.608998 and η = 0.8. At α = 0,
    // Cl = a·(0 − α0') = ΔCl.
    let p = AeroParams {
        flap_fraction: 0.25,
        ..kn(5.0)
    };
    let a = kn_corrected_slope(5.5, 5.0);
    let d_cl = a * 0.608_998 * 0.8 * rad(10.0);
    assert_close(
        coefficients(&p, 0.0, rad(10.0)).cl,
        d_cl,
        1e-5,
        "ΔCl at α = 0",
    );
    assert_close(d_cl, 0.308_834, 1e-5, "ΔCl by hand");
}

/// The stall angles and transition widths of a surface at deflection `delta`, from docs/model.md §2.2.
fn stall_geometry(p: &AeroParams, delta: Real) -> [(Real, Real); 2] {
    let a = kn_corrected_slope(p.lift_slope, p.aspect_ratio);
    let e = p.flap_fraction.clamp(0.0, 0.4);
    let d_cl = a * kn_flap_effectiveness(e) * kn_viscous_factor(delta) * delta;
    let alpha0 = p.zero_lift_aoa - d_cl / a;
    let f = (1.0 - 0.5 * (e - 0.1) / 0.3).clamp(0.0, 1.0);
    let high = alpha0 + (a * (p.stall_high - p.zero_lift_aoa) + f * d_cl) / a;
    let low = alpha0 + (a * (p.stall_low - p.zero_lift_aoa) + f * d_cl) / a;
    let spread = KN_TRANSITION_SPREAD * delta / rad(50.0);
    [
        (high, KN_TRANSITION - spread),
        (low, -(KN_TRANSITION + spread)),
    ]
}

fn max_jump(a: Coefficients, b: Coefficients) -> Real {
    (a.cl - b.cl)
        .abs()
        .max((a.cd - b.cd).abs())
        .max((a.cm - b.cm).abs())
}

#[test]
fn continuous_at_the_stall_angles_and_the_ends_of_the_transitions() {
    // Slopes stay below about 20 per rad, so over 1e-4 rad a coefficient moves by 2e-3 at most. A
    // regime switch without blending, or a sign flip, jumps by 0.1 to 3.
    let h = 1e-4;
    for (ar, e, delta_deg) in [
        (5.0, 0.0, 0.0),
        (2.0, 0.0, 0.0),
        (10.0, 0.0, 0.0),
        (5.0, 0.25, 20.0),
        (5.0, 0.4, -35.0),
        (8.0, 0.1, 45.0),
    ] {
        let p = AeroParams {
            flap_fraction: e,
            ..kn(ar)
        };
        let delta = rad(delta_deg);
        for (stall, width) in stall_geometry(&p, delta) {
            for x in [stall, stall + width] {
                let (lo, mid, hi) = (
                    coefficients(&p, x - h, delta),
                    coefficients(&p, x, delta),
                    coefficients(&p, x + h, delta),
                );
                let what = format!("AR {ar}, E {e}, δ {delta_deg}°, at {}°", x.to_degrees());
                assert!(
                    max_jump(lo, mid) < 2e-3,
                    "{what}: jump below {lo:?} → {mid:?}"
                );
                assert!(
                    max_jump(mid, hi) < 2e-3,
                    "{what}: jump above {mid:?} → {hi:?}"
                );
            }
        }
    }
}

#[test]
fn public_implementation_defect_no_sign_flip_exactly_at_the_stall_angle() {
    // Strict bounds on both regimes left α == αs to a fallback branch with the wrong sign. With
    // δ = 0 the stall angles are the definition's, so evaluate exactly there.
    for ar in [2.0, 5.0, 10.0] {
        let p = kn(ar);
        let a = kn_corrected_slope(5.5, ar);
        let at_high = coefficients(&p, p.stall_high, 0.0);
        let at_low = coefficients(&p, p.stall_low, 0.0);
        assert_close(at_high.cl, a * p.stall_high, 1e-4, "Cl exactly at αs+");
        assert_close(at_low.cl, a * p.stall_low, 1e-4, "Cl exactly at αs−");
        assert!(
            at_high.cm < 0.0 && at_low.cm > 0.0,
            "Cm sign at the stall angles"
        );
    }
}

#[test]
fn negative_pitching_moment_at_positive_alpha() {
    let p = kn(5.0);
    for deg in [2.0, 5.0, 14.0, 20.0, 30.0, 60.0, 90.0] {
        let c = coefficients(&p, rad(deg), 0.0);
        assert!(c.cm < 0.0, "Cm({deg}°) = {} must be nose-down", c.cm);
        let n = coefficients(&p, rad(-deg), 0.0);
        assert!(n.cm > 0.0, "Cm(−{deg}°) = {} must be nose-up", n.cm);
    }
    // As a couple: torque = Cm·q·S·c about the span axis (+X), so negative: leading edge down.
    let speed = 40.0;
    let s = surface_force(
        &p,
        &SurfaceFrame::identity(),
        flow_at(rad(5.0), speed),
        0.0,
        1.225,
    );
    let q_s_c = 0.5 * 1.225 * speed * speed * 36.0 * 4.5;
    assert_close(
        s.torque.x,
        -0.026_310 * q_s_c,
        1e-3 * q_s_c,
        "torque about the span",
    );
    assert_close(s.torque.y, 0.0, 1e-3, "torque y");
    assert_close(s.torque.z, 0.0, 1e-3, "torque z");
}

#[test]
fn drag_never_negative_and_odd_lift_over_the_full_circle() {
    let p = kn(6.0);
    for i in -180i32..=180 {
        let a = rad(i as Real);
        let c = coefficients(&p, a, 0.0);
        assert!(c.cd >= 0.0, "Cd({i}°) = {} < 0", c.cd);
        assert!(c.cl.is_finite() && c.cm.is_finite(), "finite at {i}°");
        let m = coefficients(&p, -a, 0.0);
        if i.abs() < 180 {
            assert!(
                (c.cl + m.cl).abs() < 1e-4,
                "Cl odd at {i}°: {} vs {}",
                c.cl,
                m.cl
            );
            assert!((c.cd - m.cd).abs() < 1e-4, "Cd even at {i}°");
        }
    }
    // Beyond ±50° the flap model saturates: 60° of deflection is 45° (the per-surface clamp).
    let flapped = AeroParams {
        flap_fraction: 0.3,
        ..p
    };
    assert_eq!(
        coefficients(&flapped, rad(3.0), rad(60.0)),
        coefficients(&flapped, rad(3.0), rad(45.0))
    );
}

#[test]
fn stalled_flag_uses_the_flap_shifted_stall_angle() {
    // E = 0.3, δ = +10°: τ = 1 − (θ − sin θ)/π with θ = acos(−0.4) = 1.98231, sin θ = 0.91652,
    // so τ = 0.66075; η = 0.8 (δ ≤ 10°); f = 1 − 0.5·(0.3 − 0.1)/0.3 = 2/3. The stall angles move by
    // −(1 − f)·τ·η·δ = −(1/3)·0.66075·0.8·10° = −1.762°: αs+' = 15° − 1.762° = 13.238°.
    let shift_deg = (1.0 / 3.0) * 0.660_75 * 0.8 * 10.0;
    assert_close(shift_deg, 1.762, 1e-3, "stall shift, deg");
    let p = AeroParams {
        flap_fraction: 0.3,
        ..kn(8.0 / 4.5)
    };
    let at = |deg: Real, delta_deg: Real| {
        let flow = flow_at(rad(deg), 50.0);
        surface_force(&p, &SurfaceFrame::identity(), flow, rad(delta_deg), 1.225).stalled
    };
    // 14° lies between the flapped stall angle (13.24°) and the unflapped one (15°).
    assert!(!at(14.0, 0.0), "no flap: 14° < 15°, attached");
    assert!(at(14.0, 10.0), "flap 10°: 14° > 13.24°, stalled");
    assert!(!at(13.0, 10.0), "flap 10°: 13° < 13.24°, attached");
    assert!(at(16.0, 0.0), "no flap: 16° > 15°, stalled");

    // The same in the tick's lanes: an elevator of E = 0.3, deflected +10° by pitch input −10/25.
    let tail = pfc_core::aircraft::SurfaceDef {
        chord: 1.5,
        span: 5.0,
        lift_model: LiftModel::KhanNahon,
        control_axis: pfc_core::controls::ControlAxis::Elevator,
        mirror: false,
        flap_fraction: 0.3,
        stall_angle_high_deg: 15.0,
        stall_angle_low_deg: -15.0,
        ..Default::default()
    };
    assert!(
        !common::stalled_in_tick(tail.clone(), 14.0, 0.0),
        "tick, no flap"
    );
    assert!(common::stalled_in_tick(tail, 14.0, -0.4), "tick, flap 10°");
}

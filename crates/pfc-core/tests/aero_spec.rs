//! The spec lift model (docs/model.md §2.1): reference values, continuity, symmetry and the force
//! directions of `surface_force`, with the original add-on's defects as regression tests.

mod common;

use common::{assert_close, flow_at};
use pfc_core::aero::{
    AeroParams, LiftModel, MIN_SURFACE_AIRSPEED, SurfaceFrame, coefficients, surface_force,
};
use pfc_core::math::{Quat, Real, Vec3, rad};

const RHO: Real = 1.225;

fn spec() -> AeroParams {
    AeroParams::reference(LiftModel::Spec)
}

/// q·S of the reference panel (36 m²) at `speed` m/s in sea-level air, N.
fn qs(speed: Real) -> Real {
    0.5 * RHO * speed * speed * 36.0
}

#[test]
fn reference_values_of_the_default_panel() {
    let p = spec();
    let at = |deg: Real| coefficients(&p, rad(deg), 0.0);
    // Cl(15°) = 5.5·15° in rad; Cd(15°) = 0.02 + Cl²/(π·(8/4.5)·0.85) + 0.5·sin²15°.
    assert_close(at(15.0).cl, 1.4399, 1e-4, "Cl(15°)");
    assert_close(at(15.0).cd, 0.4902, 1e-4, "Cd(15°)");
    // 15° past the stall: the pure flat plate, 2·sin α·cos α.
    assert_close(
        at(30.0).cl,
        (60.0 as Real).to_radians().sin(),
        1e-5,
        "Cl(30°) = sin 60°",
    );
    assert_close(at(45.0).cl, 1.0, 1e-5, "Cl(45°)");
    assert_close(at(90.0).cd, 0.52, 1e-5, "Cd(90°) = Cf + k");
    assert_close(at(90.0).cl, 0.0, 1e-5, "Cl(90°)");
    assert_close(at(0.0).cd, 0.02, 1e-7, "Cd(0°) = Cf");
    assert_close(at(0.0).cl, 0.0, 1e-7, "Cl(0°)");
    assert_eq!(at(10.0).cm, 0.0, "the spec model has no pitching moment");
}

#[test]
fn linear_lift_below_the_stall_and_blend_halfway() {
    let p = spec();
    // Cl = a·α inside the stall angles.
    assert_close(
        coefficients(&p, rad(8.0), 0.0).cl,
        5.5 * rad(8.0),
        1e-6,
        "Cl(8°)",
    );
    assert_close(
        coefficients(&p, rad(-12.0), 0.0).cl,
        -5.5 * rad(12.0),
        1e-6,
        "Cl(−12°)",
    );
    // Halfway through the blend (22.5°): b = ½ + ½·cos(π/2) = ½, Cl = ½·Cl_s + ½·sin 45°.
    let half = 0.5 * 5.5 * rad(15.0) + 0.5 * (45.0 as Real).to_radians().sin();
    assert_close(coefficients(&p, rad(22.5), 0.0).cl, half, 1e-5, "Cl(22.5°)");
}

#[test]
fn deflection_adds_delta_times_flap_fraction_to_alpha() {
    let p = AeroParams {
        flap_fraction: 0.4,
        ..spec()
    };
    // α_eff = 2° + 10°·0.4 = 6°.
    let c = coefficients(&p, rad(2.0), rad(10.0));
    assert_close(c.cl, 5.5 * rad(6.0), 1e-6, "Cl(α = 2°, δ = 10°, E = 0.4)");
}

/// |f(x + h) − f(x − h)| for Cl and Cd, h = 1e-4 rad.
fn jump(p: &AeroParams, x: Real) -> (Real, Real) {
    let h = 1e-4;
    let (a, b) = (coefficients(p, x - h, 0.0), coefficients(p, x + h, 0.0));
    ((b.cl - a.cl).abs(), (b.cd - a.cd).abs())
}

#[test]
fn continuous_at_the_stall_angles_and_at_the_end_of_the_blend() {
    // The steepest slope anywhere is about 6 per rad, so 2e-4 rad moves a coefficient by about
    // 1.2e-3 at most; a jump (e.g. a missing blend: 1.44 → 0.5) is hundreds of times larger.
    let p = spec();
    for deg in [15.0, -15.0, 30.0, -30.0, 0.0] {
        let (dcl, dcd) = jump(&p, rad(deg));
        assert!(dcl < 2e-3, "Cl jumps by {dcl} at {deg}°");
        assert!(dcd < 2e-3, "Cd jumps by {dcd} at {deg}°");
    }
    // Exactly at the stall angle the linear law holds (inclusive bounds).
    assert_close(
        coefficients(&p, p.stall_high, 0.0).cl,
        5.5 * p.stall_high,
        1e-6,
        "Cl(αs+)",
    );
    assert_close(
        coefficients(&p, p.stall_low, 0.0).cl,
        5.5 * p.stall_low,
        1e-6,
        "Cl(αs−)",
    );
}

#[test]
fn lift_is_odd_and_drag_even_for_zero_alpha0() {
    let p = spec();
    for i in 0..=180 {
        let a = rad(i as Real);
        let (pos, neg) = (coefficients(&p, a, 0.0), coefficients(&p, -a, 0.0));
        assert!(
            (pos.cl + neg.cl).abs() < 1e-5,
            "Cl not odd at {i}°: {} vs {}",
            pos.cl,
            neg.cl
        );
        assert!(
            (pos.cd - neg.cd).abs() < 1e-5,
            "Cd not even at {i}°: {} vs {}",
            pos.cd,
            neg.cd
        );
        assert!(pos.cd >= 0.02 - 1e-6, "Cd below Cf at {i}°");
    }
}

#[test]
fn pfc_defect_flow_along_the_normal_keeps_its_drag() {
    // The original add-on found no lift direction at α = ±90° and dropped the whole force.
    let p = spec();
    let frame = SurfaceFrame::identity();
    for (v, alpha) in [
        (Vec3::new(0.0, -30.0, 0.0), 90.0),
        (Vec3::new(0.0, 30.0, 0.0), -90.0),
    ] {
        let f = surface_force(&p, &frame, v, 0.0, RHO);
        assert_close(f.alpha, rad(alpha), 1e-6, "α");
        // Drag 0.52·q·S along −v̂, nothing else.
        let expected = -v.normalize() * (0.52 * qs(30.0));
        for i in 0..3 {
            assert_close(f.force[i], expected[i], 0.5, "force along the normal");
        }
        assert!(
            f.force.norm() > 10_000.0,
            "the plate must not go limp at {alpha}°"
        );
    }
}

#[test]
fn pfc_defect_reverse_flow_is_not_forward_flow() {
    // Air from behind at 10° to the chord (α = 170°). The add-on's asin(−n·v̂) read this as α = 10°
    // and produced a forward-flow lift of Cl = 0.96; the flat plate gives Cl = sin 340° = −0.342.
    let p = spec();
    let frame = SurfaceFrame::identity();
    let speed = 40.0;
    let back = flow_at(rad(170.0), speed);
    let fwd = flow_at(rad(10.0), speed);
    let r = surface_force(&p, &frame, back, 0.0, RHO);
    let f = surface_force(&p, &frame, fwd, 0.0, RHO);
    assert_close(r.alpha, rad(170.0), 1e-5, "reverse-flow α");
    assert_close(
        r.coefficients.cl,
        (340.0 as Real).to_radians().sin(),
        1e-4,
        "Cl(170°)",
    );
    assert_close(f.coefficients.cl, 5.5 * rad(10.0), 1e-5, "Cl(10°)");
    assert!(
        (r.force.norm() - f.force.norm()).abs() > 0.3 * qs(speed),
        "reverse flow must not make the forward-flow force: {:?} vs {:?}",
        r.force,
        f.force
    );
    // Drag still opposes the motion, and the plate is pushed away from the side the air hits
    // (the lower side, so toward +n).
    assert!(
        r.force.dot(&back) < 0.0,
        "drag must oppose the motion in reverse flow"
    );
    assert!(
        r.force.y > 0.0,
        "air on the lower side pushes the plate up, got {:?}",
        r.force
    );
    // The full circle: drag opposes the motion at every angle.
    for i in -179..=180 {
        let v = flow_at(rad(i as Real), speed);
        let s = surface_force(&p, &frame, v, 0.0, RHO);
        assert!(
            s.force.dot(&v) < 0.0,
            "force·v = {} ≥ 0 at α = {i}°",
            s.force.dot(&v)
        );
    }
}

#[test]
fn lift_perpendicular_to_airflow_and_drag_antiparallel() {
    let p = spec();
    // A rotated panel (incidence, dihedral, sweep) and an airflow with sideslip.
    let q = Quat::from_euler_angles(rad(7.0), rad(-20.0), rad(12.0));
    let frame = SurfaceFrame::from_forward_normal(q * -Vec3::z(), q * Vec3::y());
    for v in [
        Vec3::new(3.0, -4.0, -50.0),
        Vec3::new(-10.0, 8.0, -30.0),
        Vec3::new(5.0, -20.0, 12.0),
    ] {
        let s = surface_force(&p, &frame, v, 0.0, RHO);
        let v_hat = v.normalize();
        let q_s = 0.5 * RHO * v.norm_squared() * 36.0;
        let drag = -s.force.dot(&v_hat);
        let lift = s.force + v_hat * drag;
        assert_close(
            drag,
            s.coefficients.cd * q_s,
            1e-3 * q_s,
            "drag = Cd·q·S along −v̂",
        );
        assert_close(
            lift.norm(),
            s.coefficients.cl.abs() * q_s,
            1e-3 * q_s,
            "|lift| = |Cl|·q·S",
        );
        assert!(lift.dot(&v_hat).abs() < 1e-3 * q_s, "lift ⟂ airflow");
        // Lift lies in the plane of v̂ and n.
        let off_plane = v_hat.cross(&frame.normal).normalize();
        assert!(
            lift.dot(&off_plane).abs() < 1e-3 * q_s,
            "lift in the plane of v̂ and n"
        );
        assert_close(s.dynamic_pressure, 0.5 * RHO * v.norm_squared(), 1e-2, "q");
        assert_eq!(s.torque, Vec3::zeros(), "spec model: no couple");
    }
}

#[test]
fn positive_alpha_lifts_toward_the_normal_with_hand_magnitude() {
    let p = spec();
    let a = rad(5.0);
    let s = surface_force(&p, &SurfaceFrame::identity(), flow_at(a, 50.0), 0.0, RHO);
    let (cl, q_s) = (5.5 * a, qs(50.0));
    let cd = 0.02 + cl * cl / (core::f32::consts::PI * (8.0 / 4.5) * 0.85) + 0.5 * a.sin().powi(2);
    // Lift (perpendicular to the flow, tilted forward by α) plus drag (along the flow).
    let expected_y = cl * q_s * a.cos() + cd * q_s * a.sin();
    let expected_z = -cl * q_s * a.sin() + cd * q_s * a.cos();
    assert_close(s.force.y, expected_y, 1e-4 * expected_y, "lift side force");
    assert_close(s.force.z, expected_z, 1e-3 * expected_y, "chordwise force");
    assert_close(s.force.x, 0.0, 1e-3, "spanwise force");
}

#[test]
fn no_force_below_the_minimum_airspeed() {
    let p = spec();
    let slow = Vec3::new(0.0, 0.0, -0.99 * MIN_SURFACE_AIRSPEED);
    let s = surface_force(&p, &SurfaceFrame::identity(), slow, 0.0, RHO);
    assert_eq!(s.force, Vec3::zeros());
    let nan = Vec3::new(Real::NAN, 0.0, -50.0);
    let s = surface_force(&p, &SurfaceFrame::identity(), nan, 0.0, RHO);
    assert_eq!(s.force, Vec3::zeros(), "a NaN airflow makes no force");
}

#[test]
fn stalled_flag_is_alpha_eff_outside_the_stall_angles() {
    // Stall at ±15°: 16° is past it, 14° is not, in the scalar path and in the tick's lanes.
    let p = spec();
    let at = |deg: Real, delta: Real| {
        surface_force(
            &p,
            &SurfaceFrame::identity(),
            flow_at(rad(deg), 50.0),
            delta,
            RHO,
        )
        .stalled
    };
    assert!(at(16.0, 0.0), "16° > 15°: stalled");
    assert!(!at(14.0, 0.0), "14° < 15°: attached");
    assert!(at(-16.0, 0.0), "-16° < -15°: stalled");
    // A flap moves α_eff = α + δ·E.
    let flapped = AeroParams {
        flap_fraction: 0.5,
        ..spec()
    };
    let f = |deg: Real, delta_deg: Real| {
        let flow = flow_at(rad(deg), 50.0);
        surface_force(
            &flapped,
            &SurfaceFrame::identity(),
            flow,
            rad(delta_deg),
            RHO,
        )
        .stalled
    };
    assert!(!f(12.0, 4.0), "α_eff = 12° + 0.5·4° = 14°: attached");
    assert!(f(12.0, 8.0), "α_eff = 12° + 0.5·8° = 16°: stalled");

    let wing = pfc_core::aircraft::SurfaceDef {
        chord: 1.5,
        span: 5.0,
        stall_angle_high_deg: 15.0,
        stall_angle_low_deg: -15.0,
        mirror: false,
        ..Default::default()
    };
    assert!(
        common::stalled_in_tick(wing.clone(), 16.0, 0.0),
        "tick at 16°"
    );
    assert!(!common::stalled_in_tick(wing, 14.0, 0.0), "tick at 14°");
}

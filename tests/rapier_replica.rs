//! Authority and replica: only the authority computes; the replica shows the same gauges.

use pfc::core::signals::{ENGINE_RPM, SIGNALS};
use pfc::math::Vec3;
use pfc::prelude::*;
use pfc::rapier::{AircraftPose, Role, World, WorldConfig, presets};

#[test]
fn a_replica_decodes_the_authoritys_signals_within_their_resolution() {
    let mut authority = World::default();
    authority.set_weather(Box::new(ConstantWind::from_direction(7.0, 200.0)));
    let (a, _) = authority
        .spawn_trimmed(
            presets::load("twin").unwrap(),
            Vec3::new(0.0, 700.0, 0.0),
            45.0,
            55.0,
        )
        .unwrap();
    let mut replica = World::new(WorldConfig {
        role: Role::Replica,
        ..Default::default()
    });
    let r = replica.add_aircraft(
        presets::load("twin").unwrap(),
        AircraftPose::at(Vec3::new(0.0, 700.0, 0.0)),
        Vec3::zeros(),
    );
    let mut wire = Vec::new();
    let mut inputs = authority.inputs(a).unwrap();
    inputs.controls.roll = 0.3;
    inputs.controls.flaps = 0.5;
    inputs.failed_engines = 0b10;
    authority.set_inputs(a, inputs).unwrap();
    for k in 0..600 {
        authority.step();
        authority.encode_signals(a, &mut wire).unwrap();
        let b = authority.body_state(a).unwrap();
        replica
            .set_replicated_pose(
                r,
                AircraftPose::new(b.position, b.orientation),
                b.linear_velocity,
            )
            .unwrap();
        replica.receive_signals(r, &wire).unwrap();
        replica.step();
        let (sa, sr) = (authority.signals(a).unwrap(), replica.signals(r).unwrap());
        for ((spec, x), y) in SIGNALS.iter().zip(sa.values()).zip(sr.values()) {
            let d = match spec.compression() {
                pfc::core::signals::Compression::RotDeg => pfc::core::math::wrap_180(x - y).abs(),
                _ => (x - y).abs(),
            };
            assert!(
                d <= spec.resolution() + 1e-6,
                "step {k}: {} {x} vs {y}",
                spec.name()
            );
        }
        for (x, y) in sa.engine_rpm.iter().zip(sr.engine_rpm.iter()) {
            assert!((x - y).abs() <= ENGINE_RPM.resolution() + 1e-6);
        }
        // The replica applies no aerodynamics: its body follows the authority's pose.
        assert_eq!(
            replica
                .flight(r)
                .unwrap()
                .output()
                .impulses
                .iter()
                .map(|i| i.impulse.norm())
                .sum::<f32>(),
            0.0
        );
    }
    // Propeller angles advance locally on the replica.
    let props = &replica.signals(r).unwrap().propeller_angle_deg;
    assert!(
        props[0] > 0.0,
        "the running engine's propeller turns: {props:?}"
    );
    let p = replica.body_state(r).unwrap().position;
    assert!((p - authority.body_state(a).unwrap().position).norm() < 2.0);
}

#[test]
fn debug_lines_show_forces_extents_axes_wind_and_flight_path() {
    let mut w = World::default();
    w.set_weather(Box::new(ConstantWind::from_direction(8.0, 90.0)));
    let trainer = presets::trainer();
    let panels = trainer.panels().len();
    let (id, _) = w
        .spawn_trimmed(trainer, Vec3::new(0.0, 500.0, 0.0), 0.0, 50.0)
        .unwrap();
    w.step();
    let mut lines = Vec::new();
    w.debug_lines(id, &mut lines).unwrap();
    let count = |c: [f32; 4]| lines.iter().filter(|l| l.color == c).count();
    use pfc::rapier::debug::*;
    assert_eq!(count(MAGENTA), 4 * panels);
    assert!(count(GREEN) > 4, "force arrows and the right axis");
    assert_eq!(count(RED), 1);
    assert_eq!(count(BLUE), 1);
    assert_eq!(count(CYAN), 1);
    assert_eq!(count(YELLOW), 1);
    // The forward axis is 3 m long and points along −Z; the wing's arrow points up at 0.0005 m/N.
    let fwd = lines.iter().find(|l| l.color == RED).unwrap();
    assert!((fwd.b[2] - fwd.a[2] + 3.0).abs() < 0.2);
    let out = w.flight(id).unwrap().output();
    let s0 = &out.surfaces[0];
    let arrow = lines
        .iter()
        .find(|l| l.color == GREEN && l.a == [s0.point.x, s0.point.y, s0.point.z])
        .unwrap();
    assert!(((arrow.b[1] - arrow.a[1]) - s0.force.y * FORCE_SCALE_M_PER_N).abs() < 1e-4);
    // Wind from the east blows toward −X: the cyan line points −X, 1 m per m/s.
    let wind = lines.iter().find(|l| l.color == CYAN).unwrap();
    assert!(wind.b[0] - wind.a[0] < -3.0);
}

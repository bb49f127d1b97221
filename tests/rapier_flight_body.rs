//! `FlightBody` on a body of the user's own rapier scene, without `World`.

use pfc::math::{Real, Vec3};
use pfc::prelude::*;
use pfc::rapier::rapier3d::prelude::{
    CCDSolver, ColliderSet, DefaultBroadPhase, ImpulseJointSet, IntegrationParameters,
    IslandManager, MassProperties, MultibodyJointSet, NarrowPhase, PhysicsPipeline,
    RigidBodyBuilder, RigidBodySet, SoftBodySet, Vector,
};
use pfc::rapier::{FlightBody, convert, presets};

#[test]
fn a_flight_body_flies_a_collider_less_body_from_the_first_tick() {
    let trainer = presets::trainer();
    let d = trainer.def().clone();
    let mut bodies = RigidBodySet::new();
    let colliders = ColliderSet::new();
    let mass = MassProperties::new(
        Vector::ZERO,
        d.mass,
        Vector::new(d.inertia[0], d.inertia[1], d.inertia[2]),
    );
    let h = bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 800.0, 0.0))
            .linvel(Vector::new(0.0, 0.0, -50.0))
            .additional_mass_properties(mass)
            .can_sleep(false),
    );
    // rapier's trap: without this, the mass is 0 until the first step and impulses are lost.
    bodies[h].recompute_mass_properties_from_colliders(&colliders);
    assert_eq!(bodies[h].mass(), d.mass);

    let mut flight = FlightBody::new(h, trainer);
    flight.inputs.controls.throttle = 0.5;
    let mut calm = ConstantWind::calm();
    let dt = 1.0 / 100.0;
    let v0 = convert::to_core_vec(bodies[h].linvel());
    let out = {
        let mut env = Environment {
            weather: &mut calm,
            agl: 800.0,
        };
        flight.apply(&mut bodies, &mut env, dt).unwrap().clone()
    };
    let v1 = convert::to_core_vec(bodies[h].linvel());
    let total: Vec3 = out.impulses.iter().map(|i| i.impulse).sum();
    assert!(total.y > 50.0, "the wings lift: {total:?}");
    assert!(
        ((v1 - v0) - total / d.mass).norm() < 1e-4,
        "Δv = impulse / m"
    );

    // Then the user's own loop.
    let (mut colliders, mut islands) = (colliders, IslandManager::new());
    let (mut bp, mut np, mut ccd) = (
        DefaultBroadPhase::new(),
        NarrowPhase::new(),
        CCDSolver::new(),
    );
    let (mut ij, mut mj, mut soft) = (
        ImpulseJointSet::new(),
        MultibodyJointSet::new(),
        SoftBodySet::new(),
    );
    let mut pipeline = PhysicsPipeline::new();
    let params = IntegrationParameters {
        dt,
        normalized_max_linear_velocity: Real::MAX,
        ..Default::default()
    };
    for _ in 0..500 {
        let mut env = Environment {
            weather: &mut calm,
            agl: bodies[h].translation().y,
        };
        flight.apply(&mut bodies, &mut env, dt).unwrap();
        pipeline.step(
            Vector::new(0.0, -9.81, 0.0),
            &params,
            &mut islands,
            &mut bp,
            &mut np,
            &mut bodies,
            &mut colliders,
            &mut ij,
            &mut mj,
            &mut soft,
            &mut ccd,
            &(),
            &(),
        );
    }
    let s = flight.signals();
    assert!(s.airspeed_kmh > 120.0 && s.altitude_m > 700.0, "{s:?}");
    assert!(s.rpm > 0.5);
}

#[test]
fn a_flight_body_whose_body_is_gone_does_nothing() {
    let mut bodies = RigidBodySet::new();
    let h = bodies.insert(RigidBodyBuilder::dynamic());
    let mut flight = FlightBody::new(h, presets::trainer());
    bodies.remove(
        h,
        &mut IslandManager::new(),
        &mut ColliderSet::new(),
        &mut ImpulseJointSet::new(),
        &mut MultibodyJointSet::new(),
        &mut SoftBodySet::new(),
        true,
    );
    let mut calm = ConstantWind::calm();
    let mut env = Environment {
        weather: &mut calm,
        agl: 0.0,
    };
    assert!(flight.apply(&mut bodies, &mut env, 0.01).is_none());
}

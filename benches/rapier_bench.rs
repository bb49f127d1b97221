//! pfc-rapier step cost: aircraft in flight against bare rapier bodies that get the same number of
//! `apply_impulse_at_point` calls but no aerodynamics.
//!
//! `cargo bench --bench rapier_bench -- --warm-up-time 1 --measurement-time 3`
//!
//! - `flight/N`: a [`World`] with N trainers in trimmed flight, far apart; one `World::step`.
//! - `flight_lean/N`: the same with [`FarColliders::Disable`], as `pfc.Sim` and `pfc.Fleet` run:
//!   the aircraft's colliders are off while they are far from the ground, and (far from it)
//!   the steps fly free of rapier's pipeline (`WorldConfig::free_flight`, the default).
//! - `flight_lean_rapier/N`: `flight_lean` with `free_flight` off: rapier steps every time (the
//!   same bits).
//! - `bare/N`: the same world and the same bodies (colliders, mass, groups), no flight model:
//!   each body gets as many impulses at points as a trainer's tick applies, then a rapier step
//!   with what an aircraft in flight gets (one solver substep, no CCD pass: nothing is near).

use std::hint::black_box;
use std::sync::Arc;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pfc::math::{Real, Vec3};
use pfc::rapier::rapier3d::prelude::{
    ColliderBuilder, MassProperties, RigidBodyBuilder, RigidBodyHandle, Vector,
};
use pfc::rapier::world::AIRCRAFT_GROUPS;
use pfc::rapier::{FarColliders, World, WorldConfig, presets};

const SPACING_M: Real = 400.0;
const ALTITUDE_M: Real = 1500.0;
const CRUISE_MS: Real = 50.0;

fn grid(i: usize, n: usize) -> Vec3 {
    let side = (n as f64).sqrt().ceil() as usize;
    let (x, z) = (i % side, i / side);
    Vec3::new(x as Real * SPACING_M, ALTITUDE_M, z as Real * SPACING_M)
}

fn flight_world(n: usize, far_colliders: FarColliders, free_flight: bool) -> World {
    let mut w = World::new(WorldConfig {
        far_colliders,
        free_flight,
        ..Default::default()
    });
    let trainer = Arc::new(presets::trainer());
    for i in 0..n {
        w.spawn_trimmed(trainer.clone(), grid(i, n), 0.0, CRUISE_MS)
            .unwrap();
    }
    // Settle the first-tick work (wind read, signal smoothing) out of the measurement.
    w.step();
    w
}

fn bare_world(n: usize) -> (World, Vec<RigidBodyHandle>, usize) {
    let mut w = World::default();
    // What a world of aircraft plans for aircraft in flight.
    w.integration_parameters.num_solver_iterations = 1;
    let trainer = presets::trainer();
    let def = trainer.def();
    let impulses = trainer.panels().len() + 1 + trainer.engine_count();
    let groups = AIRCRAFT_GROUPS;
    let mut handles = Vec::with_capacity(n);
    for i in 0..n {
        let p = grid(i, n);
        let mass = MassProperties::new(
            Vector::new(0.0, 0.0, 0.0),
            def.mass,
            Vector::new(def.inertia[0], def.inertia[1], def.inertia[2]),
        );
        let body = RigidBodyBuilder::dynamic()
            .translation(Vector::new(p.x, p.y, p.z))
            .linvel(Vector::new(0.0, 0.0, -CRUISE_MS))
            .additional_mass_properties(mass)
            .can_sleep(false)
            .ccd_enabled(false)
            .build();
        let h = w.bodies.insert(body);
        for c in &def.colliders {
            let shape = match c.kind {
                pfc::core::aircraft::ColliderKind::Ball => ColliderBuilder::ball(c.radius),
                pfc::core::aircraft::ColliderKind::Cuboid => {
                    ColliderBuilder::cuboid(c.half_extents[0], c.half_extents[1], c.half_extents[2])
                }
                pfc::core::aircraft::ColliderKind::Capsule => {
                    ColliderBuilder::capsule_z(c.half_height, c.radius)
                }
            };
            let co = shape
                .translation(Vector::new(c.position[0], c.position[1], c.position[2]))
                .density(0.0)
                .collision_groups(groups)
                .solver_groups(groups)
                .build();
            w.colliders.insert_with_parent(co, h, &mut w.bodies);
        }
        w.bodies[h].recompute_mass_properties_from_colliders(&w.colliders);
        handles.push(h);
    }
    (w, handles, impulses)
}

fn bare_step(w: &mut World, handles: &[RigidBodyHandle], impulses: usize, dt: Real) {
    let weight = 1043.0 * 9.81 * dt / impulses as Real;
    for h in handles {
        let b = &mut w.bodies[*h];
        let pose = *b.position();
        for k in 0..impulses {
            let point = pose.transform_point(Vector::new(k as Real * 0.5 - 2.0, 0.0, 0.0));
            b.apply_impulse_at_point(Vector::new(0.0, weight, 0.0), point, true);
        }
    }
    w.step();
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for n in [1usize, 64, 1024] {
        g.throughput(Throughput::Elements(n as u64));
        for (name, far, free) in [
            ("flight", FarColliders::Keep, true),
            ("flight_lean", FarColliders::Disable, true),
            ("flight_lean_rapier", FarColliders::Disable, false),
        ] {
            let mut w = flight_world(n, far, free);
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    w.step();
                    black_box(w.steps());
                })
            });
        }
        let (mut bw, handles, impulses) = bare_world(n);
        let dt = bw.dt();
        g.bench_with_input(BenchmarkId::new("bare", n), &n, |b, _| {
            b.iter(|| {
                bare_step(&mut bw, &handles, impulses, dt);
                black_box(bw.steps());
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);

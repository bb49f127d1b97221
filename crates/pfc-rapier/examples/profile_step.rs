//! Step a world of N trainers in trimmed flight, or N bare bodies with the same colliders that get
//! the same number of impulses, for profiling:
//! `cargo run --release -p pfc-rapier --example profile_step -- flight|bare N STEPS`.
//! Under `valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*run_steps*'` the
//! instruction counts compare the two without timing noise.
//!
//! The bare bodies get what the world plans for aircraft in flight: one solver substep, no CCD
//! pass.
//!
//! Environment knobs for experiments: `PFC_CCD=0` (`WorldConfig::ccd` off), `PFC_FAR_OFF=1`
//! (`FarColliders::Disable`, as `pfc.Sim` and `pfc.Fleet` run), `PFC_NO_COLLIDERS=1` (every
//! aircraft collider disabled), `PFC_BVH_NONE=1` (no incremental BVH optimisation), `PFC_ITERS`,
//! `PFC_STAB` and `PFC_CCD_SUBSTEPS` (rapier's `num_solver_iterations`,
//! `num_internal_stabilization_iterations` and `max_ccd_substeps`), `PFC_SUMMED=0`
//! (`WorldConfig::impulse_mode` `PerPoint` instead of the default `Summed`; a bare body then gets
//! one impulse at a point per panel, engine and drag a step instead of one `apply_impulse` and
//! one `apply_torque_impulse`), `PFC_FREE=0` (`WorldConfig::free_flight` off: rapier steps every
//! time).
use std::sync::Arc;

use pfc_core::math::Vec3;
use pfc_rapier::body::ImpulseMode;
use pfc_rapier::rapier3d::prelude::{
    ColliderBuilder, MassProperties, RigidBodyBuilder, RigidBodyHandle, Vector,
};
use pfc_rapier::world::AIRCRAFT_GROUPS;
use pfc_rapier::{World, presets};

fn grid(i: usize, n: usize) -> Vec3 {
    let side = (n as f64).sqrt().ceil() as usize;
    Vec3::new((i % side) as f32 * 400.0, 1500.0, (i / side) as f32 * 400.0)
}

#[inline(never)]
fn run_steps(w: &mut World, bare: &[RigidBodyHandle], impulses: usize, steps: usize, summed: bool) {
    let imp = 1043.0 * 9.81 * w.dt() / impulses as f32;
    for _ in 0..steps {
        for h in bare {
            let b = &mut w.bodies[*h];
            if summed {
                b.apply_impulse(Vector::new(0.0, imp * impulses as f32, 0.0), true);
                b.apply_torque_impulse(Vector::new(0.0, 0.0, imp), true);
                continue;
            }
            let pose = *b.position();
            for k in 0..impulses {
                let p = pose.transform_point(Vector::new(k as f32 * 0.5 - 2.0, 0.0, 0.0));
                b.apply_impulse_at_point(Vector::new(0.0, imp, 0.0), p, true);
            }
        }
        w.step();
    }
}

/// `text` as a count; a typo stops the run instead of profiling something else.
fn count(what: &str, text: &str) -> usize {
    text.parse()
        .unwrap_or_else(|e| panic!("{what}: `{text}` is not a count: {e}"))
}

/// An environment knob: absent is `None`, anything but a count stops the run.
fn env(key: &str) -> Option<usize> {
    match std::env::var(key) {
        Ok(v) => Some(count(key, &v)),
        Err(std::env::VarError::NotPresent) => None,
        Err(e) => panic!("{key}: {e}"),
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_else(|| "flight".into());
    assert!(
        mode == "flight" || mode == "bare",
        "mode `{mode}`: expected `flight` or `bare`"
    );
    let n = args.next().map_or(64, |a| count("N", &a));
    let steps = args.next().map_or(2000, |a| count("STEPS", &a));
    let mut w = World::new(pfc_rapier::WorldConfig {
        ccd: env("PFC_CCD").is_none_or(|v| v != 0),
        far_colliders: if env("PFC_FAR_OFF").is_some_and(|v| v != 0) {
            pfc_rapier::FarColliders::Disable
        } else {
            pfc_rapier::FarColliders::Keep
        },
        impulse_mode: if env("PFC_SUMMED").is_some_and(|v| v == 0) {
            ImpulseMode::PerPoint
        } else {
            ImpulseMode::Summed
        },
        free_flight: env("PFC_FREE").is_none_or(|v| v != 0),
        ..Default::default()
    });
    if let Some(v) = env("PFC_ITERS") {
        w.integration_parameters.num_solver_iterations = v;
    }
    if let Some(v) = env("PFC_STAB") {
        w.integration_parameters
            .num_internal_stabilization_iterations = v;
    }
    if let Some(v) = env("PFC_CCD_SUBSTEPS") {
        w.integration_parameters.max_ccd_substeps = v;
    }
    let trainer = Arc::new(presets::trainer());
    let impulses = trainer.panels().len() + 1 + trainer.engine_count();
    let mut bare = Vec::new();
    let groups = AIRCRAFT_GROUPS;
    if mode == "bare" && env("PFC_ITERS").is_none() {
        // What a world of aircraft plans for aircraft in flight.
        w.integration_parameters.num_solver_iterations = 1;
    }
    for i in 0..n {
        let p = grid(i, n);
        if mode == "bare" {
            let d = trainer.def();
            let mass = MassProperties::new(
                Vector::ZERO,
                d.mass,
                Vector::new(d.inertia[0], d.inertia[1], d.inertia[2]),
            );
            let h = w.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(p.x, p.y, p.z))
                    .linvel(Vector::new(0.0, 0.0, -50.0))
                    .additional_mass_properties(mass)
                    .can_sleep(false)
                    .ccd_enabled(false),
            );
            for c in &d.colliders {
                let s = match c.kind {
                    pfc_core::aircraft::ColliderKind::Ball => ColliderBuilder::ball(c.radius),
                    _ => ColliderBuilder::cuboid(
                        c.half_extents[0],
                        c.half_extents[1],
                        c.half_extents[2],
                    ),
                };
                let co = s
                    .translation(Vector::new(c.position[0], c.position[1], c.position[2]))
                    .density(0.0)
                    .collision_groups(groups)
                    .solver_groups(groups);
                w.colliders.insert_with_parent(co, h, &mut w.bodies);
            }
            w.bodies[h].recompute_mass_properties_from_colliders(&w.colliders);
            bare.push(h);
        } else {
            w.spawn_trimmed(trainer.clone(), p, 0.0, 50.0).unwrap();
        }
    }
    if env("PFC_NO_COLLIDERS").is_some() {
        let ids: Vec<_> = w.aircraft_ids().collect();
        for id in ids {
            for h in w.aircraft_colliders(id).unwrap().to_vec() {
                w.colliders.get_mut(h).unwrap().set_enabled(false);
            }
        }
    }
    let summed = w.config().impulse_mode == ImpulseMode::Summed;
    if env("PFC_BVH_NONE").is_some() {
        w.broad_phase = pfc_rapier::rapier3d::prelude::BroadPhaseBvh::with_optimization_strategy(
            pfc_rapier::rapier3d::geometry::BvhOptimizationStrategy::None,
        );
    }
    w.step();
    let t = std::time::Instant::now();
    run_steps(&mut w, &bare, impulses, steps, summed);
    let e = t.elapsed().as_secs_f64();
    println!(
        "{mode} {n}: {:.2} µs per step, {:.3} µs per aircraft",
        e * 1e6 / steps as f64,
        e * 1e6 / (steps * n) as f64
    );
    println!("digest {:#018x}", w.digest());
}

//! The plugin's systems around bevy_rapier's step, in the schedule bevy_rapier runs in:
//!
//! 1. [`configure_contexts`] (once per new rapier context): rapier's 400 m/s speed cap lifted and
//!    one solver substep (`pfc_rapier::scene::integration_parameters` says why).
//! 2. [`apply_flight_models`], after bevy_rapier's `SyncBackend` (so new bodies exist in its
//!    rigid-body set) and before its `StepSimulation`: for each aircraft, the AGL ray, the flight
//!    model (`FlightBody::apply`), the landing gear (its strut rays skipped, as
//!    `pfc_rapier::World` skips them, when no scene collider's box comes near them); a new
//!    aircraft first gets its flight model and its mass computed.
//! 3. bevy_rapier steps the simulation.
//! 4. [`observe_contacts`], after `StepSimulation`: touchdown and crash from rapier's narrow
//!    phase, [`Touchdown`]/[`Crash`] messages, and the [`FlightSignals`] of the step.
//!
//! Each rapier context is flown on its own (its bodies, its scene for the rays, its integration
//! parameters): an aircraft belongs to the context its `RapierContextEntityLink` names, or to the
//! default one without a link.
//!
//! The flight model needs the step bevy_rapier is about to take, one per schedule run: it reads
//! bevy_rapier's [`TimestepMode`]. `Fixed { dt, substeps: 1 }` steps `dt` every run (with the
//! plugins in `PostUpdate`, one step per frame, whatever the frame took; in `FixedUpdate`, one
//! per fixed tick). `Variable { max_dt, time_scale, substeps: 1 }` steps the frame's (or the
//! fixed tick's) `Time` delta, capped. `Interpolated` may step several times per run, with no
//! hook between its steps: the plugin refuses it (it logs an error once and applies nothing).
//! More than one substep is applied as one flight-model tick of the whole `dt` before them
//! (the velocity change is the same, the positions differ slightly): prefer `substeps: 1`.

use bevy::prelude::*;
use bevy_rapier3d::parry::bounding_volume::BoundingVolume;
use bevy_rapier3d::plugin::context::{
    DefaultRapierContext, RapierContextColliders, RapierContextSimulation, RapierRigidBodySet,
};
use bevy_rapier3d::prelude::*;
use bevy_rapier3d::rapier::prelude::{
    Aabb, ColliderHandle, ColliderSet, NarrowPhase, Ray, RigidBodyHandle, RigidBodySet, Vector,
};
use pfc_core::math::{Real, Vec3 as CoreVec3, is_finite_vec};
use pfc_core::model::Environment;
use pfc_core::signals::Signals;
use pfc_rapier::agl::{agl_filter, height_above_ground};
use pfc_rapier::scene::{CONTACT_SOLVER_ITERATIONS, FLIGHT_SOLVER_ITERATIONS};
use pfc_rapier::world::{AGL_BRUTE_FORCE_MAX_COLLIDERS, MAX_AGL_M};
use pfc_rapier::{FlightBody, ImpulseMode, convert};

use crate::components::{Aircraft, FlightControls, FlightSignals, GustSeeds, Weather};
use crate::events::{Crash, Touchdown};

/// Height above the scene within which an aircraft gets rapier's contact substeps back
/// ([`CONTACT_SOLVER_ITERATIONS`]), m: the largest preset's half span (8 m) plus a step's travel
/// at the guards' 600 m/s clamp at 60 Hz (10 m), rounded up. Higher up nothing can touch within
/// the step, and one substep keeps level flight level.
pub const NEAR_SCENE_AGL_M: Real = 20.0;

/// Extra room around the sphere of an aircraft's strut rays before they are skipped, m: as
/// pfc_rapier::World's, far more than the rounding of the centre of mass and the rays' ends.
const GEAR_MARGIN_M: Real = 0.1;

/// The plugin's clock and step bookkeeping.
#[derive(Resource, Debug, Default)]
pub struct FlightClock {
    /// Simulation time at the start of the next physics step, s.
    pub time_s: f64,
    /// Physics steps the plugin flew.
    pub steps: u64,
    /// The step of the current schedule run, s (`None` when bevy_rapier does not step).
    pub(crate) current_dt: Option<Real>,
    pub(crate) warned: bool,
    /// Each context's own `max_ccd_substeps`, while the plugin has set it to 0.
    pub(crate) ccd_substeps: std::collections::HashMap<Entity, usize>,
}

/// Lift rapier's speed cap and plan one solver substep on every new rapier context.
pub fn configure_contexts(
    mut contexts: Query<&mut RapierContextSimulation, Added<RapierContextSimulation>>,
) {
    for mut sim in &mut contexts {
        let p = &mut sim.integration_parameters;
        p.normalized_max_linear_velocity = Real::MAX;
        p.num_solver_iterations = FLIGHT_SOLVER_ITERATIONS;
    }
}

/// The step bevy_rapier takes in this schedule run, s, or `None` (no step, or `Interpolated`).
fn step_dt(mode: &TimestepMode, time: &Time) -> Result<Option<Real>, &'static str> {
    let dt = match *mode {
        TimestepMode::Fixed { dt, .. } => dt,
        TimestepMode::Variable {
            max_dt, time_scale, ..
        } => (time.delta_secs() * time_scale).min(max_dt),
        TimestepMode::Interpolated { .. } => {
            return Err(
                "pfc-bevy: TimestepMode::Interpolated may run several rapier steps per schedule \
                 run with no hook between them; use TimestepMode::Fixed or Variable (aircraft \
                 fly no flight model until then)",
            );
        }
    };
    Ok((dt.is_finite() && dt > 0.0).then_some(dt))
}

/// A rapier context as [`apply_flight_models`] flies it: its entity, simulation, bodies,
/// colliders, configuration, and whether it is the default one.
type ContextToFly = (
    Entity,
    &'static mut RapierContextSimulation,
    &'static mut RapierRigidBodySet,
    &'static RapierContextColliders,
    &'static RapierConfiguration,
    Has<DefaultRapierContext>,
);

/// An aircraft as [`apply_flight_models`] flies it: its entity, the component, its controls, its
/// body's handle and its context link (once bevy_rapier inserted them).
type AircraftToFly = (
    Entity,
    &'static mut Aircraft,
    &'static FlightControls,
    Option<&'static RapierRigidBodyHandle>,
    Option<&'static RapierContextEntityLink>,
);

/// The flight model of every aircraft for the step bevy_rapier takes next (see the
/// [module](self) docs).
#[allow(clippy::too_many_arguments)]
pub fn apply_flight_models(
    mut contexts: Query<ContextToFly>,
    mut aircraft: Query<AircraftToFly>,
    new_colliders: Query<(), Added<RapierColliderHandle>>,
    mut weather: ResMut<Weather>,
    mut clock: ResMut<FlightClock>,
    mut seeds: ResMut<GustSeeds>,
    mode: Res<TimestepMode>,
    time: Res<Time>,
    mut scene_list: Local<Vec<ColliderHandle>>,
    mut scene_boxes: Local<Vec<Aabb>>,
) {
    clock.current_dt = None;
    let dt = match step_dt(&mode, &time) {
        Ok(Some(dt)) => dt,
        Ok(None) => return,
        Err(message) => {
            if !clock.warned {
                log::error!("{message}");
                clock.warned = true;
            }
            return;
        }
    };
    for (context, mut sim, mut set, colliders, config, is_default) in &mut contexts {
        if !config.physics_pipeline_active {
            continue;
        }
        clock.current_dt = Some(dt);
        let set = &mut *set;
        let sim = &mut *sim;
        let scene = &colliders.colliders;
        // What the AGL and wheel rays test, as pfc_rapier::World chooses: a short list of the
        // scene's colliders (everything but aircraft) one by one; for a bigger scene, bevy_rapier's
        // query pipeline, once its broad phase knows every collider (it learns of new ones during
        // a step).
        let filter = agl_filter(None);
        scene_list.clear();
        scene_list.extend(
            scene
                .iter_enabled()
                .filter(|(h, c)| filter.test(&set.bodies, *h, c))
                .map(|(h, _)| h)
                .take(AGL_BRUTE_FORCE_MAX_COLLIDERS + 1),
        );
        scene_boxes.clear();
        let rays = if scene_list.len() <= AGL_BRUTE_FORCE_MAX_COLLIDERS {
            scene_boxes.extend(scene_list.iter().map(|h| scene[*h].compute_aabb()));
            Rays::List(&scene_list)
        } else if clock.steps > 0 && new_colliders.is_empty() {
            Rays::QueryPipeline
        } else {
            Rays::EveryCollider
        };
        let mut flown = 0;
        let mut any_near = false;
        for (entity, mut a, controls, body_handle, link) in &mut aircraft {
            // An aircraft flies in the context its link names, or without one in the default.
            if !link.map_or(is_default, |l| l.0 == context) {
                continue;
            }
            // The entity's own handle component (no hashing); bevy_rapier's map in the frame that
            // created the body, before its commands inserted the component.
            let Some(handle) = body_handle
                .map(|h| h.0)
                .or_else(|| set.entity2body().get(&entity).copied())
            else {
                continue;
            };
            let a = &mut *a;
            if a.flight.as_ref().map(FlightBody::handle) != Some(handle) {
                start_flight(a, handle, set, colliders, &mut seeds);
            }
            let Some(flight) = a.flight.as_mut() else {
                continue;
            };
            flight.inputs = controls.0;
            let bodies = &mut set.bodies;
            let Some(body) = bodies.get(handle) else {
                continue;
            };
            let here = convert::to_core_vec(body.translation());
            let agl = match rays {
                Rays::List(list) => cast_down_among(scene, list, here),
                Rays::QueryPipeline => cast_down(
                    &sim.broad_phase,
                    &sim.narrow_phase,
                    bodies,
                    scene,
                    handle,
                    here,
                ),
                Rays::EveryCollider => height_above_ground(bodies, scene, Some(handle), here),
            };
            let mut env = Environment {
                weather: &mut *weather.0,
                agl,
            };
            flight.apply(bodies, &mut env, dt);
            // A strut ray can only hit a scene collider whose box meets the sphere that holds every
            // strut ray (pfc_rapier::World skips them the same way): in a small scene with none,
            // the wheels are in the air without a ray.
            let gear_clear = matches!(rays, Rays::List(_)) && {
                let r = a.gear_reach + GEAR_MARGIN_M;
                let c = bodies[handle].center_of_mass();
                let sphere = Aabb::new(c - Vector::splat(r), c + Vector::splat(r));
                !scene_boxes.iter().any(|b| b.intersects(&sphere))
            };
            match rays {
                _ if gear_clear => flight.gear_in_the_air(),
                Rays::List(list) => flight.apply_gear_with(bodies, scene, dt, |_, ray, max| {
                    list.iter()
                        .filter_map(|h| {
                            let c = &scene[*h];
                            c.shape()
                                .cast_ray_and_get_normal(c.position(), ray, max, true)
                                .map(|hit| (*h, hit))
                        })
                        .min_by(|a, b| a.1.time_of_impact.total_cmp(&b.1.time_of_impact))
                }),
                Rays::QueryPipeline => {
                    let (bp, np) = (&sim.broad_phase, &sim.narrow_phase);
                    flight.apply_gear_with(bodies, scene, dt, |bodies, ray, max| {
                        bp.as_query_pipeline(
                            np.query_dispatcher(),
                            bodies,
                            scene,
                            agl_filter(Some(handle)),
                        )
                        .cast_ray_and_get_normal(ray, max, true)
                    });
                }
                Rays::EveryCollider => flight.apply_gear(bodies, scene, dt),
            }
            flown += 1;
            a.near = agl < NEAR_SCENE_AGL_M;
            any_near |= a.near;
            if let Some(body) = bodies.get_mut(handle) {
                let extra = if a.near {
                    CONTACT_SOLVER_ITERATIONS - FLIGHT_SOLVER_ITERATIONS
                } else {
                    0
                };
                if body.additional_solver_iterations() != extra {
                    body.set_additional_solver_iterations(extra);
                }
            }
        }
        // rapier's CCD pass only clamps a body that would hit something within the step: in a scene
        // of nothing but aircraft, none near the ground, it is skipped (as pfc_rapier::World does);
        // the context's own setting comes back as soon as one is near or another body exists.
        let p = &mut sim.integration_parameters;
        if !any_near && flown > 0 && set.bodies.len() == flown {
            clock.ccd_substeps.entry(context).or_insert_with(|| {
                let own = p.max_ccd_substeps;
                p.max_ccd_substeps = 0;
                own
            });
        } else if let Some(n) = clock.ccd_substeps.remove(&context) {
            p.max_ccd_substeps = n;
        }
    }
}

/// Build the flight model of a new aircraft (or of one whose body bevy_rapier re-created), as
/// `pfc_rapier::World::spawn` does, and compute the body's mass now: rapier would only at the
/// step, and the first tick's impulses would be lost.
fn start_flight(
    a: &mut Aircraft,
    handle: RigidBodyHandle,
    set: &mut RapierRigidBodySet,
    colliders: &RapierContextColliders,
    seeds: &mut GustSeeds,
) {
    let spawn = *a.spawn();
    let seed = *a
        .gust_seed
        .get_or_insert_with(|| spawn.gust_seed.unwrap_or_else(|| seeds.take()));
    let mut flight = FlightBody::with_gust_seed(handle, a.definition().clone(), seed);
    // Summed impulses, as pfc-rapier's World flies by default: one linear and one angular
    // impulse a tick instead of one per panel, engine and drag (the same physics to float
    // rounding, fewer calls into rapier). `Aircraft::flight_mut` can switch an aircraft back to
    // `ImpulseMode::PerPoint` once it flies.
    flight.set_impulse_mode(ImpulseMode::Summed);
    flight.inputs = spawn.inputs;
    if let Some(rpm) = spawn.engine_rpm {
        flight.state_mut().set_engine_rpm(rpm);
    }
    if let Some(body) = set.bodies.get_mut(handle) {
        body.recompute_mass_properties_from_colliders(&colliders.colliders);
    }
    a.collider_handles = a
        .collider_entities
        .iter()
        .filter_map(|e| colliders.entity2collider().get(e).copied())
        .collect();
    let def = a.definition().def();
    let [cx, cy, cz] = def.center_of_mass;
    let com = CoreVec3::new(cx, cy, cz);
    a.gear_reach = a
        .definition()
        .wheels()
        .iter()
        .map(|w| (w.strut_top() - com).norm() + w.ray_length())
        .fold(0.0, Real::max);
    a.flight = Some(flight);
}

/// How the rays of a step find the scene.
#[derive(Clone, Copy)]
enum Rays<'a> {
    /// These colliders, one by one (a scene of at most [`AGL_BRUTE_FORCE_MAX_COLLIDERS`]).
    List(&'a [ColliderHandle]),
    /// bevy_rapier's query pipeline (its broad phase is current).
    QueryPipeline,
    /// Every collider one by one, aircraft filtered out (a big scene before its broad phase knows
    /// every collider).
    EveryCollider,
}

/// The AGL ray from `from` against each of `list`, m, up to [`MAX_AGL_M`].
fn cast_down_among(colliders: &ColliderSet, list: &[ColliderHandle], from: CoreVec3) -> Real {
    if !is_finite_vec(&from) {
        return MAX_AGL_M;
    }
    let ray = Ray::new(convert::to_rapier_vec(from), Vector::new(0.0, -1.0, 0.0));
    list.iter()
        .filter_map(|h| colliders.get(*h))
        .filter_map(|c| c.shape().cast_ray(c.position(), &ray, MAX_AGL_M, true))
        .fold(MAX_AGL_M, Real::min)
}

/// The AGL ray through bevy_rapier's query pipeline, m, up to [`MAX_AGL_M`].
fn cast_down(
    broad_phase: &bevy_rapier3d::rapier::prelude::BroadPhaseBvh,
    narrow_phase: &NarrowPhase,
    bodies: &RigidBodySet,
    colliders: &ColliderSet,
    exclude: RigidBodyHandle,
    from: CoreVec3,
) -> Real {
    if !is_finite_vec(&from) {
        return MAX_AGL_M;
    }
    let qp = broad_phase.as_query_pipeline(
        narrow_phase.query_dispatcher(),
        bodies,
        colliders,
        agl_filter(Some(exclude)),
    );
    let ray = Ray::new(convert::to_rapier_vec(from), Vector::new(0.0, -1.0, 0.0));
    match qp.cast_ray(&ray, MAX_AGL_M, true) {
        Some((_, toi)) => toi,
        None => MAX_AGL_M,
    }
}

/// `*to = from.clone()` without allocating: `Signals`' derived `clone_from` would allocate its
/// two per-engine vectors anew at every step of every aircraft; this reuses `to`'s.
fn copy_signals(to: &mut Signals, from: &Signals) {
    let mut rpm = std::mem::take(&mut to.engine_rpm);
    let mut angle = std::mem::take(&mut to.propeller_angle_deg);
    rpm.clone_from(&from.engine_rpm);
    angle.clone_from(&from.propeller_angle_deg);
    *to = Signals {
        engine_rpm: rpm,
        propeller_angle_deg: angle,
        ..*from
    };
}

/// After bevy_rapier's step: contacts, touchdown and crash messages, signals (see the
/// [module](self) docs).
pub fn observe_contacts(
    contexts: Query<(
        Entity,
        &RapierContextSimulation,
        &RapierContextColliders,
        &RapierConfiguration,
        Has<DefaultRapierContext>,
    )>,
    mut aircraft: Query<(
        Entity,
        &mut Aircraft,
        &mut FlightSignals,
        Option<&RapierContextEntityLink>,
    )>,
    mut clock: ResMut<FlightClock>,
    mut touchdowns: MessageWriter<Touchdown>,
    mut crashes: MessageWriter<Crash>,
) {
    let Some(dt) = clock.current_dt.take() else {
        return;
    };
    let time = clock.time_s;
    for (context, sim, colliders, config, is_default) in &contexts {
        if !config.physics_pipeline_active {
            continue;
        }
        for (entity, mut a, mut signals, link) in &mut aircraft {
            if !link.map_or(is_default, |l| l.0 == context) {
                continue;
            }
            let a = &mut *a;
            let Some(flight) = a.flight.as_mut() else {
                continue;
            };
            // Airborne, far from the ground, no wheel on it: nothing could have touched in this
            // step (pfc_rapier::World skips these too). The signals are still the step's.
            if !a.near && flight.contacts().airborne() && !flight.gear().iter().any(|w| w.contact) {
                copy_signals(&mut signals.0, flight.signals());
                continue;
            }
            let before = (flight.contacts().touchdown, flight.contacts().crash);
            flight.observe_contacts(
                &colliders.colliders,
                &sim.narrow_phase,
                &a.collider_handles,
                time,
                dt,
            );
            let report = flight.contacts();
            if let (None, Some(touchdown)) = (before.0, report.touchdown) {
                touchdowns.write(Touchdown { entity, touchdown });
            }
            if let (None, Some(crash)) = (before.1, report.crash) {
                crashes.write(Crash { entity, crash });
            }
            copy_signals(&mut signals.0, flight.signals());
        }
    }
    clock.time_s += f64::from(dt);
    clock.steps += 1;
}

//! The fixed step and its planner: every aircraft's flight model and landing gear, then one rapier
//! step, with CCD, solver substeps, far colliders and free flight (no rapier step at all, see
//! `free_flight.rs`) decided per step, then what touched the ground ([`World::step`]).

use pfc_core::math::Real;
use pfc_core::model::Environment;
use rapier3d::prelude::*;

use super::agl::{AGL_BRUTE_FORCE_MAX_COLLIDERS, SceneRays, scene_colliders};
use super::agl_cache::{cast_and_certify, scene_key};
use super::aircraft::AircraftWeather;
use super::config::{FarColliders, MAX_AGL_M, Role};
use super::free_flight::integrate_free;
use super::state::World;
use crate::agl::agl_filter;
use crate::convert;

/// Longest frame [`World::advance`] takes in one call, s. A longer `frame_dt` counts as this much
/// and the rest is dropped, as game loops clamp a frame after a stall (rather than run hours of
/// steps to catch up). It also keeps the f32 accumulator precise: near 1.4·10⁵ s one step of
/// 1/120 s is below half its resolution, and subtracting it would no longer change it.
pub const MAX_FRAME_DT: Real = 1000.0;

impl World {
    /// Run fixed steps for `frame_dt` seconds of real time (the rest carries over). Returns the
    /// number of steps run. A frame that is not finite and positive runs nothing, and so does a
    /// world whose fixed step is not; a frame longer than [`MAX_FRAME_DT`] counts as
    /// [`MAX_FRAME_DT`].
    pub fn advance(&mut self, frame_dt: Real) -> usize {
        let dt = self.config.dt;
        if !(frame_dt.is_finite() && frame_dt > 0.0 && dt.is_finite() && dt > 0.0) {
            return 0;
        }
        self.accumulator += frame_dt.min(MAX_FRAME_DT);
        let mut n = 0;
        while self.accumulator >= self.config.dt {
            self.accumulator -= self.config.dt;
            self.step();
            n += 1;
        }
        n
    }

    /// One fixed step: [`WorldConfig::substeps`](crate::world::WorldConfig::substeps) times the
    /// flight models, then rapier (or, while no aircraft can reach the scene, the same motion
    /// without rapier's pipeline: [`WorldConfig::free_flight`](crate::world::WorldConfig::free_flight)),
    /// then (on an authority) each aircraft's contacts ([`World::contacts`]).
    pub fn step(&mut self) {
        let h = self.integration_parameters.dt;
        for _ in 0..self.config.substeps {
            let plan = match self.config.role {
                Role::Authority => self.apply_flight_models(h),
                Role::Replica => {
                    for s in self.slots.iter_mut().flatten() {
                        if let Some(r) = s.replica.as_mut() {
                            r.advance(h);
                        }
                    }
                    Plan::default()
                }
            };
            let mut params = self.integration_parameters;
            // rapier's CCD only clamps a body that would hit something within the step; when no
            // aircraft can reach a scene collider, skipping the pass gives the same result.
            if !plan.ccd {
                params.max_ccd_substeps = 0;
            }
            // One solver substep, plus the others for the aircraft near the scene (see
            // `apply_flight_models`).
            if plan.one_substep {
                params.num_solver_iterations = 1;
            }
            let gravity = Vector::new(0.0, -self.config.gravity, 0.0);
            // No aircraft can reach the scene: rapier's step would only move free bodies, which
            // the world does itself with the same arithmetic (`free_flight.rs`).
            let free = plan.free
                && integrate_free(
                    &mut self.bodies,
                    &mut self.colliders,
                    self.slots.iter().flatten().map(|s| s.flight.handle()),
                    &mut self.free_moves,
                    gravity,
                    h,
                    params.max_linear_velocity(),
                );
            if free {
                self.free_substeps += 1;
            } else {
                self.rapier_step(gravity, &params);
            }
            if self.config.role == Role::Authority {
                self.observe_contacts(h);
            }
            self.time += f64::from(h);
        }
        self.steps += 1;
    }

    /// One step of rapier's pipeline with `params`.
    fn rapier_step(&mut self, gravity: Vector, params: &IntegrationParameters) {
        self.pipeline.step(
            gravity,
            params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd_solver,
            &(),
            &(),
        );
        self.synced_colliders = self.colliders.len();
    }

    /// After a rapier substep of `h` seconds that started at `self.time`: what touched the scene,
    /// for every aircraft ([`FlightBody::observe_contacts`](crate::FlightBody::observe_contacts)).
    /// An aircraft already airborne that could not reach the scene in this substep (not near it,
    /// no wheel ray on the ground) is skipped: the observation would change nothing.
    fn observe_contacts(&mut self, h: Real) {
        for s in self.slots.iter_mut().flatten() {
            let f = &s.flight;
            if !s.near && f.contacts().airborne() && !f.gear().iter().any(|w| w.contact) {
                continue;
            }
            s.flight.observe_contacts(
                &self.colliders,
                &self.narrow_phase,
                &s.colliders,
                self.time,
                h,
            );
        }
    }

    /// Run every aircraft's flight model for a substep of `h` seconds, and plan the rapier step
    /// that follows.
    ///
    /// rapier solves every body in `num_solver_iterations` substeps (4 by default), for stiff
    /// contacts. A body without contacts gains nothing from them: its velocity ends the step the
    /// same, and in one substep its position takes gravity over the whole step, as it takes the
    /// flight model's impulses (in four, a trimmed aircraft climbed about 3 cm/s). When the world
    /// holds nothing but aircraft bodies, the rapier step is planned with one substep, and each
    /// aircraft that can reach the scene gets the others back as rapier's
    /// `additional_solver_iterations`: an aircraft on the ground is solved exactly as before.
    fn apply_flight_models(&mut self, h: Real) -> Plan {
        let mut scene = std::mem::take(&mut self.scene_buffer);
        let moving_scene = scene_colliders(&self.bodies, &self.colliders, &mut scene);
        let use_bvh = self.use_bvh(scene.len());
        // Bullet CCD (sweeps against dynamic and kinematic bodies) only matters when the scene has
        // some; against fixed colliders rapier sweeps every fast body anyway.
        let bullets = self.config.ccd && moving_scene;
        let lean = self.config.far_colliders == FarColliders::Disable;
        let substeps = self.integration_parameters.num_solver_iterations.max(1);
        let one_substep = substeps > 1 && self.bodies.len() == self.slots.iter().flatten().count();
        let mut aabbs = std::mem::take(&mut self.scene_aabbs);
        aabbs.clear();
        let proximity = if !(self.config.ccd || lean || one_substep) {
            Proximity::Off
        } else if moving_scene {
            Proximity::Always
        } else if !use_bvh && scene.len() <= AGL_BRUTE_FORCE_MAX_COLLIDERS {
            let skin = self.integration_parameters.prediction_distance();
            aabbs.extend(
                scene
                    .iter()
                    .filter_map(|h| self.colliders.get(*h))
                    .map(|c| c.compute_aabb().loosened(skin)),
            );
            Proximity::List
        } else if use_bvh {
            Proximity::BroadPhase
        } else {
            Proximity::Always
        };
        let reaches = |reach: &Aabb, bodies: &RigidBodySet, colliders: &ColliderSet| match proximity
        {
            Proximity::Off => false,
            Proximity::Always => true,
            Proximity::List => aabbs.iter().any(|a| a.intersects(reach)),
            Proximity::BroadPhase => self
                .broad_phase
                .as_query_pipeline(
                    self.narrow_phase.query_dispatcher(),
                    bodies,
                    colliders,
                    agl_filter(None),
                )
                .intersect_aabb_conservative(*reach)
                .next()
                .is_some(),
        };
        let mut ccd = self.config.ccd && proximity == Proximity::Always;
        // Free flight (`free_flight.rs`): far aircraft without colliders in a small fixed scene,
        // in a world that rapier would solve in one substep and that holds nothing else; then
        // every aircraft must be far and in the air (checked below).
        let iterations = self.integration_parameters.num_solver_iterations;
        let mut free = self.config.free_flight
            && self.config.role == Role::Authority
            && lean
            && proximity == Proximity::List
            && iterations >= 1
            && (one_substep || iterations == 1)
            && self.bodies.len() == self.slots.iter().flatten().count()
            && self.impulse_joints.is_empty()
            && self.multibody_joints.multibodies().next().is_none()
            && self.soft_bodies.is_empty()
            && self.synced_colliders == self.colliders.len()
            && self.integration_parameters.dt > 0.0;
        // AGL from the last ray's certificate where it holds (`agl_cache`): a small fixed scene.
        let cacheable = !moving_scene && !use_bvh && scene.len() <= AGL_BRUTE_FORCE_MAX_COLLIDERS;
        let key = if cacheable {
            scene_key(&self.colliders, &scene)
        } else {
            0
        };
        let g = self.config.gravity.abs();
        for s in self.slots.iter_mut().flatten() {
            let handle = s.flight.handle();
            let Some(b) = self.bodies.get(handle) else {
                s.agl = MAX_AGL_M;
                continue;
            };
            let from = convert::to_core_vec(b.translation());
            // `World::scene_rays`, from the fields: the loop holds the aircraft slots mutably.
            let rays = SceneRays {
                broad_phase: &self.broad_phase,
                narrow_phase: &self.narrow_phase,
                colliders: &self.colliders,
                scene: &scene,
                use_bvh,
            };
            let cached = match &s.agl_cache {
                Some(c) if cacheable => c.agl(key, from),
                _ => None,
            };
            let agl = match cached {
                Some(agl) => agl,
                None if cacheable => {
                    let (agl, cache) =
                        cast_and_certify(&self.colliders, &scene, Some(handle), from, key);
                    s.agl_cache = cache;
                    agl
                }
                None => {
                    s.agl_cache = None;
                    rays.agl(&self.bodies, Some(handle), from)
                }
            };
            s.agl = agl;
            // The world's weather plus the aircraft's own wind (`World::set_aircraft_wind`).
            let mut weather = AircraftWeather::new(&mut *self.weather, s.wind);
            let mut env = Environment {
                weather: &mut weather,
                agl,
            };
            s.flight.apply(&mut self.bodies, &mut env, h);
            // The body is looked up once for reading; the rare writes (the strut rays near the
            // scene, CCD, solver substeps) look it up again (a look-up is about 20 instructions).
            let mut b = &self.bodies[handle];
            // A strut ray can only hit a scene collider whose box meets the sphere that holds
            // every strut ray; where none does (a small fixed scene), the rays would miss.
            let gear_clear = proximity == Proximity::List && {
                let r = s.gear_reach + GEAR_MARGIN_M;
                let c = b.center_of_mass();
                let sphere = Aabb::new(c - Vector::splat(r), c + Vector::splat(r));
                !aabbs.iter().any(|a| a.intersects(&sphere))
            };
            if gear_clear {
                s.flight.gear_in_the_air();
            } else {
                s.flight.apply_gear_with(
                    &mut self.bodies,
                    &self.colliders,
                    h,
                    |bodies, ray, max| rays.cast(bodies, Some(handle), ray, max),
                );
                b = &self.bodies[handle];
            }
            if b.is_ccd_enabled() != bullets {
                self.bodies[handle].enable_ccd(bullets);
                b = &self.bodies[handle];
            }
            if proximity != Proximity::Off {
                // Near from a little before the aircraft can reach the scene, far again only well
                // clear of it, so that its colliders do not flicker at the boundary.
                let margin = if s.near { FAR_MARGIN_M } else { NEAR_MARGIN_M };
                s.near = reaches(
                    &reach_aabb(b, s.radius, g, h, margin),
                    &self.bodies,
                    &self.colliders,
                );
            }
            let on = s.near || !lean;
            if on != s.colliders_on {
                s.colliders_on = on;
                for c in &s.colliders {
                    if let Some(c) = self.colliders.get_mut(*c) {
                        c.set_enabled(on);
                    }
                }
            }
            let extra = if one_substep && s.near {
                substeps - 1
            } else {
                0
            };
            if b.additional_solver_iterations() != extra {
                self.bodies[handle].set_additional_solver_iterations(extra);
                b = &self.bodies[handle];
            }
            let f = &s.flight;
            free = free
                && !s.near
                && b.additional_solver_iterations() == 0
                && b.additional_pgs_iterations() == 0
                && f.contacts().airborne()
                && !f.gear().iter().any(|w| w.contact);
            // An aircraft that is not near is too far from the scene for CCD to matter.
            if self.config.ccd && !ccd && s.near {
                ccd = reaches(
                    &reach_aabb(b, s.radius, g, h, CCD_MARGIN_M),
                    &self.bodies,
                    &self.colliders,
                );
            }
        }
        self.scene_buffer = scene;
        self.scene_aabbs = aabbs;
        Plan {
            ccd,
            one_substep,
            free,
        }
    }
}

/// What a rapier step needs, decided by [`World::apply_flight_models`].
#[derive(Clone, Copy)]
struct Plan {
    /// Run rapier's CCD.
    ccd: bool,
    /// One solver substep (aircraft near the scene get the others back).
    one_substep: bool,
    /// No rapier step: every aircraft flies free (`free_flight.rs`).
    free: bool,
}

impl Default for Plan {
    fn default() -> Self {
        Self {
            ccd: true,
            one_substep: false,
            free: false,
        }
    }
}

/// How [`World::step`] tells whether an aircraft can reach the scene (for CCD and
/// [`FarColliders::Disable`]).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Proximity {
    /// Nobody asks.
    Off,
    /// Every step (a moving scene, or a big scene the broad phase does not know yet).
    Always,
    /// When an aircraft's reach meets one of a few scene colliders' boxes.
    List,
    /// When an aircraft's reach meets a scene collider in the broad phase.
    BroadPhase,
}

/// Extra room around the sphere of an aircraft's strut rays before they are skipped, m: far more
/// than the rounding of the centre of mass and of the rays' ends (the scene's boxes are already
/// loosened by rapier's prediction distance).
const GEAR_MARGIN_M: Real = 0.1;
/// Extra room around an aircraft's reach in the CCD proximity test, m.
const CCD_MARGIN_M: Real = 1.0;
/// Extra room around an aircraft's reach that makes it near the scene (colliders on with
/// [`FarColliders::Disable`], all solver substeps), m: more than [`CCD_MARGIN_M`], so that CCD
/// always has the colliders.
const NEAR_MARGIN_M: Real = 2.0;
/// Extra room around an aircraft's reach that must be clear of the scene for a near aircraft to be
/// far again, m.
const FAR_MARGIN_M: Real = 10.0;

/// A box holding every point of a body's colliders during the next rapier step of `h` seconds,
/// with room to spare: the sphere of `radius` about the centre of mass, moved by the velocity (and
/// gravity `g`) and swept by the rotation, twice over, then grown by `margin`.
fn reach_aabb(body: &RigidBody, radius: Real, g: Real, h: Real, margin: Real) -> Aabb {
    let motion = (body.linvel().length() + g * h) * h + body.angvel().length() * radius * h;
    let r = radius + 2.0 * motion + margin;
    let c = body.center_of_mass();
    Aabb::new(c - Vector::splat(r), c + Vector::splat(r))
}

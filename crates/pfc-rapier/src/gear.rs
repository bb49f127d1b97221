//! The landing gear on a rapier body: one ray per wheel down its strut, the core's wheel forces
//! ([`pfc_core::gear`]), their impulses at the contact points.
//!
//! Call [`FlightBody::apply_gear`] right after [`FlightBody::apply`], before every rapier step,
//! with the same `dt`. For each wheel of the aircraft it:
//!
//! 1. casts a ray from the strut's top down the strut (body −Y) for `travel + radius`, solid (a
//!    strut top below the surface reads as full compression), into every enabled collider that is
//!    not an aircraft's ([`crate::agl::agl_filter`]: the aircraft's own body and every other
//!    aircraft are excluded, the runway, terrain and your own bodies count);
//! 2. hands the hit (distance, normal, and the velocity of the body it belongs to at the hit
//!    point) to [`pfc_core::gear::gear_forces`], which returns each wheel's force;
//! 3. applies `force·dt` at the contact point with `apply_impulse_at_point`, and the opposite
//!    impulse to the ground's body when that is dynamic.
//!
//! The wheels need no collider: the trainer keeps only its fuselage box, which touches the runway
//! only if a strut goes through its bump stop. [`FlightBody::gear`] holds what each wheel did
//! (compression, load, steering angle, force).
//!
//! [`FlightBody::apply_gear`] tests the colliders one by one, right before the first step as after
//! it, like [`crate::agl::height_above_ground`]; [`FlightBody::apply_gear_with`] takes the ray cast
//! as a closure, for a scene with a query pipeline (the [`crate::World`] uses its own).

use pfc_core::gear::{GearBody, GroundHit, StrutRay, WheelState, gear_forces};
use pfc_core::math::{Real, Vec3, is_finite_vec};
use rapier3d::prelude::*;

use crate::agl::agl_filter;
use crate::body::FlightBody;
use crate::convert;

impl FlightBody {
    /// Apply the landing gear's forces for a step of `dt` seconds, the rays tested against the
    /// colliders one by one (see the [module](self) docs). Does nothing for an aircraft without
    /// `[[gear]]`, a body that is not in `bodies`, or a step whose guards reset the body.
    pub fn apply_gear(&mut self, bodies: &mut RigidBodySet, colliders: &ColliderSet, dt: Real) {
        let filter = agl_filter(Some(self.handle()));
        self.apply_gear_with(bodies, colliders, dt, |bodies, ray, max| {
            colliders
                .iter_enabled()
                .filter(|(h, c)| filter.test(bodies, *h, c))
                .filter_map(|(h, c)| {
                    c.shape()
                        .cast_ray_and_get_normal(c.position(), ray, max, true)
                        .map(|hit| (h, hit))
                })
                .min_by(|a, b| a.1.time_of_impact.total_cmp(&b.1.time_of_impact))
        });
    }

    /// What [`FlightBody::apply_gear_with`] does when no strut ray can hit anything: every wheel
    /// out of contact ([`WheelState::default`]), no force. The world (and pfc-bevy's plugin)
    /// calls it for an aircraft whose strut rays are clear of every scene collider's box,
    /// instead of casting them.
    pub fn gear_in_the_air(&mut self) {
        let n = self.aircraft.wheels().len();
        self.gear.clear();
        self.gear.resize(n, WheelState::default());
        self.gear_grounds.clear();
        self.gear_grounds.resize(n, None);
    }

    /// [`FlightBody::apply_gear`] with the ray cast of your choice: `cast(bodies, ray, max_toi)`
    /// returns the nearest hit within `max_toi` (solid) among the colliders a wheel may touch, as
    /// rapier's `QueryPipeline::cast_ray_and_get_normal` does with [`agl_filter`] of this body.
    pub fn apply_gear_with(
        &mut self,
        bodies: &mut RigidBodySet,
        colliders: &ColliderSet,
        dt: Real,
        mut cast: impl FnMut(&RigidBodySet, &Ray, Real) -> Option<(ColliderHandle, RayIntersection)>,
    ) {
        if self.aircraft.wheels().is_empty() {
            return;
        }
        let reset = self.output().guard.reset.is_some();
        let Some(body) = bodies.get(self.handle()) else {
            return;
        };
        let carrier = GearBody {
            position: convert::to_core_vec(body.translation()),
            orientation: convert::to_core_rot(*body.rotation()),
            center_of_mass: convert::to_core_vec(body.center_of_mass()),
            linear_velocity: convert::to_core_vec(body.linvel()),
            angular_velocity: convert::to_core_vec(body.angvel()),
        };
        let finite = is_finite_vec(&carrier.position)
            && is_finite_vec(&carrier.linear_velocity)
            && is_finite_vec(&carrier.angular_velocity);
        let mut grounds = std::mem::take(&mut self.gear_grounds);
        grounds.clear();
        let controls = self.inputs.controls;
        let bodies_ref: &RigidBodySet = bodies;
        let mut ray_cast = |r: &StrutRay| -> Option<GroundHit> {
            let ray = Ray::new(
                convert::to_rapier_vec(r.origin),
                convert::to_rapier_vec(r.direction),
            );
            let found = if reset || !finite {
                None
            } else {
                cast(bodies_ref, &ray, r.length)
            };
            let Some((h, hit)) = found else {
                grounds.push(None);
                return None;
            };
            let parent = colliders.get(h).and_then(|c| c.parent());
            let point = ray.point_at(hit.time_of_impact);
            let velocity = parent
                .and_then(|p| bodies_ref.get(p))
                .map_or(Vec3::zeros(), |b| {
                    convert::to_core_vec(b.velocity_at_point(point))
                });
            grounds.push(parent);
            Some(GroundHit {
                distance: hit.time_of_impact,
                normal: convert::to_core_vec(hit.normal),
                velocity,
            })
        };
        gear_forces(
            self.aircraft.wheels(),
            &carrier,
            &controls,
            dt,
            &mut ray_cast,
            &mut self.gear,
        );
        for (w, ground) in self.gear.iter().zip(&grounds) {
            if !w.contact || w.force == Vec3::zeros() {
                continue;
            }
            let impulse = convert::to_rapier_vec(w.force * dt);
            let point = convert::to_rapier_vec(w.point);
            if let Some(b) = bodies.get_mut(self.handle()) {
                b.apply_impulse_at_point(impulse, point, true);
            }
            if let Some(g) = ground.and_then(|g| bodies.get_mut(g))
                && g.is_dynamic()
            {
                g.apply_impulse_at_point(-impulse, point, true);
            }
        }
        self.gear_grounds = grounds;
    }
}

#[cfg(test)]
mod tests {
    use crate::{Spawn, World, presets};

    /// The trainer standing on the runway (every wheel in contact), then lifted 50 m: the wheel
    /// states [`FlightBody::gear_in_the_air`] writes are those the strut rays give when they find
    /// nothing, field for field.
    #[test]
    fn gear_in_the_air_is_what_rays_that_miss_give() {
        let mut w = World::default();
        let g = crate::world::gear_height(&presets::trainer());
        let id = w.spawn(presets::trainer(), &Spawn::on_runway(g));
        w.step();
        assert!(w.flight(id).unwrap().gear().iter().all(|x| x.contact));
        let mut lifted = w.body_state(id).unwrap();
        lifted.position.y += 50.0;
        w.set_body_state(id, &lifted).unwrap();
        let mut cast = w.flight(id).unwrap().clone();
        let mut skipped = cast.clone();
        let colliders = w.colliders.clone();
        cast.apply_gear(&mut w.bodies, &colliders, 1.0 / 120.0);
        skipped.gear_in_the_air();
        assert!(cast.gear().iter().all(|x| !x.contact), "{:?}", cast.gear());
        assert_eq!(cast.gear(), skipped.gear());
        assert_eq!(cast.gear_grounds, skipped.gear_grounds);
        assert_eq!(cast.gear().len(), 3);
    }
}

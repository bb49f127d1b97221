//! Adding, removing and re-placing aircraft: [`World::spawn`] and its variants,
//! [`World::respawn`], [`World::retrim`], [`World::teleport`] and [`World::refresh_signals`];
//! and each aircraft's own steady wind on top of the world's weather
//! ([`World::set_aircraft_wind`]).

use std::sync::Arc;

use pfc_core::aircraft::{Aircraft, ColliderKind};
use pfc_core::math::{Real, Vec3};
use pfc_core::model::{self, BodyState};
use pfc_core::wind::WeatherSource;
use rapier3d::prelude::*;

use super::config::Role;
use super::spawn::{AircraftPose, Spawn, default_gust_seed, heading_deg};
use super::state::{Slot, World};
use crate::body::FlightBody;
use crate::convert;
use crate::error::Error;
use crate::id::AircraftId;
use crate::replica::Replica;
use crate::scene;
use crate::trim::{self, Trim};

impl World {
    /// Add an aircraft at `pose` moving at `velocity` (m/s, world frame), engines at rest, default
    /// gust seed.
    pub fn add_aircraft(
        &mut self,
        aircraft: impl Into<Arc<Aircraft>>,
        pose: AircraftPose,
        velocity: Vec3,
    ) -> AircraftId {
        self.spawn(aircraft, &Spawn::new(pose).velocity(velocity))
    }

    /// Add an aircraft with every option of [`Spawn`]: its body and colliders as
    /// [`scene::insert_aircraft`] builds them (kinematic on a replica), and its signals computed
    /// for the spawn state at once ([`World::refresh_signals`]), so that they read the spawn's
    /// altitude and airspeed before the first step.
    pub fn spawn(&mut self, aircraft: impl Into<Arc<Aircraft>>, spawn: &Spawn) -> AircraftId {
        let aircraft: Arc<Aircraft> = aircraft.into();
        let builder = match self.config.role {
            Role::Authority => RigidBodyBuilder::dynamic(),
            Role::Replica => RigidBodyBuilder::kinematic_position_based(),
        };
        let (handle, colliders) = scene::insert_body(
            &mut self.bodies,
            &mut self.colliders,
            &aircraft,
            spawn,
            builder,
        );
        let index = self.slots.len() as u32;
        let (flight, replica) = self.start_flight(handle, aircraft.clone(), spawn, index);
        self.slots.push(Some(Slot {
            flight,
            colliders,
            agl: spawn.pose.position.y,
            agl_cache: None,
            replica,
            radius: collider_radius(&aircraft),
            gear_reach: gear_reach(&aircraft),
            colliders_on: true,
            near: true,
            wind: Vec3::zeros(),
        }));
        let id = AircraftId(index);
        let refreshed = self.refresh_signals(id);
        debug_assert!(refreshed.is_ok(), "the aircraft was just added");
        id
    }

    /// The flight model (and, on a replica, the replicated signals) of aircraft `index` as it
    /// starts from `spawn`: gust seed, inputs and engine RPM of the spawn, everything else at rest.
    /// [`World::spawn`] and [`World::respawn`] share it, so a respawned aircraft starts exactly as
    /// a spawned one.
    fn start_flight(
        &self,
        handle: RigidBodyHandle,
        aircraft: Arc<Aircraft>,
        spawn: &Spawn,
        index: u32,
    ) -> (FlightBody, Option<Replica>) {
        let seed = spawn
            .gust_seed
            .unwrap_or_else(|| default_gust_seed(self.config.seed, index));
        let replica = (self.config.role == Role::Replica).then(|| Replica::new(&aircraft));
        let flight = scene::start_flight(handle, aircraft, spawn, seed)
            .with_impulse_mode(self.config.impulse_mode);
        (flight, replica)
    }

    /// Add an aircraft trimmed for steady level flight at `airspeed_ms` at `position`, pointing
    /// toward `heading_deg`: pitch attitude, elevator, throttle and engine RPM from
    /// [`trim::level`] at the altitude `position.y`.
    ///
    /// The trim is solved against the air: the body's ground velocity is the trim airspeed along
    /// the heading plus the steady wind at `position` ([`World::steady_wind_at`]; gusts are not
    /// trimmed out). Like any new aircraft it reads the weather source again at its first tick,
    /// so a source changed right after the spawn takes effect at once. In a crosswind the nose keeps `heading_deg` and the track crabs downwind;
    /// in a uniform steady wind the trim's attitude and throttle are those of calm air.
    pub fn spawn_trimmed(
        &mut self,
        aircraft: impl Into<Arc<Aircraft>>,
        position: Vec3,
        heading_deg: Real,
        airspeed_ms: Real,
    ) -> Result<(AircraftId, Trim), Error> {
        let aircraft: Arc<Aircraft> = aircraft.into();
        let t = trim::level(&aircraft, airspeed_ms, position.y)?;
        let mut body = scene::trimmed_body_state(position, heading_deg, &t);
        body.linear_velocity += self.steady_wind_at(&aircraft, position);
        Ok((self.spawn(aircraft, &scene::trimmed_spawn(&body, &t)), t))
    }

    /// Put aircraft `id` back where `spawn` starts it, as [`World::spawn`] would have: the spawn's
    /// pose and velocities, its inputs, a fresh flight model (engines at the spawn's RPM or at
    /// rest, wind clocks at zero, the spawn's gust seed or the world's default one for this id,
    /// signals recomputed for the spawn state at once, [`World::refresh_signals`]). The body, its
    /// colliders, the id, the aircraft's own wind ([`World::set_aircraft_wind`]) and its
    /// [`ImpulseMode`](crate::ImpulseMode) stay.
    pub fn respawn(&mut self, id: AircraftId, spawn: &Spawn) -> Result<(), Error> {
        self.set_body_state(
            id,
            &BodyState {
                position: spawn.pose.position,
                orientation: spawn.pose.orientation,
                linear_velocity: spawn.velocity,
                angular_velocity: spawn.angular_velocity,
            },
        )?;
        let slot = self.slot(id)?;
        let (handle, aircraft) = (slot.flight.handle(), slot.flight.aircraft().clone());
        let mode = slot.flight.impulse_mode();
        let (mut flight, replica) = self.start_flight(handle, aircraft, spawn, id.0);
        flight.set_impulse_mode(mode);
        let Some(slot) = self.slots.get_mut(id.0 as usize).and_then(Option::as_mut) else {
            return Err(Error::UnknownAircraft(id));
        };
        slot.flight = flight;
        slot.replica = replica;
        slot.agl = spawn.pose.position.y;
        slot.near = true;
        if !slot.colliders_on {
            slot.colliders_on = true;
            for c in &slot.colliders {
                if let Some(c) = self.colliders.get_mut(*c) {
                    c.set_enabled(true);
                }
            }
        }
        self.refresh_signals(id)
    }

    /// Put aircraft `id` in the trimmed flight `t` at the altitude `t.altitude_m`, over the
    /// point where it is now and keeping its heading: the trim's attitude ([`Trim::orientation`]:
    /// its pitch, and its bank, 0 on a symmetric aircraft), the trim airspeed along its flight
    /// path relative to the air ([`Trim::air_velocity`]: level, or climbing or sinking at
    /// V·sin γ on a [`trim::steady`] path; plus the steady wind there, as
    /// in [`World::spawn_trimmed`]: the weather source's, [`World::steady_wind_at`], with the
    /// aircraft's own wind added, [`World::set_aircraft_wind`]), no rotation, the trim's
    /// controls ([`Trim::controls`], its roll and yaw trim and flap lever included) with the flaps already at the trim's
    /// `flap_angle_deg`, every engine at the trim RPM, that steady wind
    /// as the one the aircraft last read (the next read 0.5 s later), the smoothed signals
    /// restarted and the signals recomputed at once ([`World::refresh_signals`]).
    pub fn retrim(&mut self, id: AircraftId, t: &Trim) -> Result<(), Error> {
        let now = self.body_state(id)?;
        let position = Vec3::new(now.position.x, t.altitude_m, now.position.z);
        let mut body = scene::trimmed_body_state(position, heading_deg(now.orientation), t);
        let aircraft = self.flight(id)?.aircraft().clone();
        let own = self.aircraft_wind(id)?;
        let wind = self.steady_wind_with(&aircraft, own, position);
        body.linear_velocity += wind;
        self.set_body_state(id, &body)?;
        let flight = self.flight_mut(id)?;
        flight.settle_trimmed(t);
        // Settled with the flaps up; a trim with flaps (`trim::level_with_flaps`) holds them down.
        flight.state_mut().flap_angle_deg = t.flap_angle_deg;
        // The wind just read at the new place and height replaces the one sampled before the jump.
        flight.state_mut().wind.set_steady(wind);
        self.refresh_signals(id)
    }

    /// The steady wind, m/s (world), that `aircraft` at `position` would read from the weather
    /// source now: the source's wind at `position` and the world's time, scaled by the
    /// aircraft's `wind_scale` and the boundary-layer gradient at the height above ground there
    /// (docs/model.md §6), without gusts. Reads the weather source once.
    pub fn steady_wind_at(&mut self, aircraft: &Aircraft, position: Vec3) -> Vec3 {
        self.steady_wind_with(aircraft, Vec3::zeros(), position)
    }

    /// [`World::steady_wind_at`] for an aircraft whose own wind is `own` (m/s, world).
    fn steady_wind_with(&mut self, aircraft: &Aircraft, own: Vec3, position: Vec3) -> Vec3 {
        let agl = self.height_above_ground(position);
        let raw = AircraftWeather::new(&mut *self.weather, own).wind(position, self.time as Real);
        aircraft.def().wind.steady_wind(raw, agl)
    }

    /// Give aircraft `id` a steady wind of its own, `wind` m/s (world frame, pointing where the
    /// air moves), on top of the weather source's: each time the aircraft reads the source
    /// (every 0.5 s, docs/model.md §6) it reads the source's wind plus this one. The sum then
    /// takes the aircraft's `wind_scale`, the boundary-layer gradient and the gusts exactly as
    /// the source's wind alone would, so an aircraft with its own wind `w` in a calm world flies
    /// bit for bit as in a world whose source is `ConstantWind(w)`. Many aircraft of one world can
    /// fly in different winds this way (a batch of episodes, each with its own crosswind).
    ///
    /// The aircraft feels it from its next read of the source (within 0.5 s), or at once after
    /// [`World::retrim`], which trims against it. It is zero at spawn, kept by
    /// [`World::respawn`], [`World::retrim`] and [`World::teleport`], and saved in a
    /// [`World::snapshot`]. A sum that is not finite reads as calm, as any source's reading does
    /// ([`pfc_core::wind::WindParams::steady_wind`]).
    pub fn set_aircraft_wind(&mut self, id: AircraftId, wind: Vec3) -> Result<(), Error> {
        self.slot_mut(id)?.wind = wind;
        Ok(())
    }

    /// Aircraft `id`'s own steady wind, m/s (world frame): what [`World::set_aircraft_wind`] set,
    /// zero by default.
    pub fn aircraft_wind(&self, id: AircraftId) -> Result<Vec3, Error> {
        Ok(self.slot(id)?.wind)
    }

    /// Teleport aircraft `id` to `state` (a game master's lift, a reset to a saved point): the
    /// body state is replaced, the smoothed signals restart (so the jump shows as no spike in
    /// `gLoad` or `altitudeAGL`) and the signals are recomputed for the new state at once
    /// ([`World::refresh_signals`]). Engines, wind clocks and inputs are kept. Use
    /// [`World::set_body_state`] to change the body alone.
    pub fn teleport(&mut self, id: AircraftId, state: &BodyState) -> Result<(), Error> {
        self.set_body_state(id, state)?;
        self.flight_mut(id)?.restart_smoothing();
        self.refresh_signals(id)
    }

    /// Recompute aircraft `id`'s signals from its body state as it is now (after a teleport or a
    /// trim), so that they do not show the state before the jump until the next step.
    ///
    /// A copy of the flight model runs one tick of the substep on the current body state; only its
    /// signals are kept, so the body, the engines and the wind clocks are untouched. The weather
    /// source is not read: the copy uses the last steady wind sampled, without gusts' new phase.
    pub fn refresh_signals(&mut self, id: AircraftId) -> Result<(), Error> {
        let body = self.body_state(id)?;
        let agl = self.height_above_ground(body.position);
        let dt = self.integration_parameters.dt;
        let flight = self.flight_mut(id)?;
        let (aircraft, inputs) = (flight.aircraft().clone(), flight.inputs);
        model::refresh_signals(&aircraft, flight.state_mut(), &body, &inputs, agl, dt);
        Ok(())
    }

    /// Remove an aircraft, its body and its colliders. Its id is not reused.
    pub fn remove_aircraft(&mut self, id: AircraftId) -> Result<(), Error> {
        let slot = self
            .slots
            .get_mut(id.0 as usize)
            .and_then(Option::take)
            .ok_or(Error::UnknownAircraft(id))?;
        self.bodies.remove(
            slot.flight.handle(),
            &mut self.islands,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            true,
        );
        Ok(())
    }

    /// The ids of the aircraft in the world, in spawn order.
    pub fn aircraft_ids(&self) -> impl Iterator<Item = AircraftId> + '_ {
        self.slots
            .iter()
            .enumerate()
            .filter(|(_, s)| s.is_some())
            .map(|(i, _)| AircraftId(i as u32))
    }

    /// How many aircraft are in the world.
    pub fn aircraft_count(&self) -> usize {
        self.slots.iter().flatten().count()
    }
}

/// The weather source as one aircraft reads it: the world's source plus the aircraft's own steady
/// wind ([`World::set_aircraft_wind`]). With no wind of its own the source's reading is returned
/// as it is (not plus zero, which could flip the sign of a zero).
pub(crate) struct AircraftWeather<'a> {
    source: &'a mut dyn WeatherSource,
    own: Vec3,
}

impl<'a> AircraftWeather<'a> {
    /// `source` as read by an aircraft whose own wind is `own`, m/s (world).
    pub(crate) fn new(source: &'a mut dyn WeatherSource, own: Vec3) -> Self {
        Self { source, own }
    }
}

impl WeatherSource for AircraftWeather<'_> {
    fn wind(&mut self, position: Vec3, time: Real) -> Vec3 {
        let w = self.source.wind(position, time);
        if self.own == Vec3::zeros() {
            w
        } else {
            w + self.own
        }
    }
}

/// The radius of a sphere about the centre of mass that holds every collider of `aircraft`, and
/// every wheel with its strut at full extension, m.
/// Radius of a sphere about the centre of mass that holds every wheel's strut ray, top to end,
/// m (0 without `[[gear]]`).
fn gear_reach(aircraft: &Aircraft) -> Real {
    let com = convert::array_to_rapier(aircraft.def().center_of_mass);
    aircraft
        .wheels()
        .iter()
        .map(|w| (convert::to_rapier_vec(w.strut_top()) - com).length() + w.ray_length())
        .fold(0.0, Real::max)
}

fn collider_radius(aircraft: &Aircraft) -> Real {
    let def = aircraft.def();
    let com = convert::array_to_rapier(def.center_of_mass);
    let colliders = def.colliders.iter().map(|c| {
        let extent = match c.kind {
            ColliderKind::Ball => c.radius,
            ColliderKind::Cuboid => convert::array_to_rapier(c.half_extents).length(),
            ColliderKind::Capsule => c.half_height + c.radius,
        };
        (convert::array_to_rapier(c.position) - com).length() + extent
    });
    let wheels = aircraft
        .wheels()
        .iter()
        .map(|w| (convert::to_rapier_vec(w.position) - com).length() + w.radius);
    colliders.chain(wheels).fold(0.0, Real::max)
}

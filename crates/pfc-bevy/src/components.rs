//! The components of an aircraft entity and the [`Weather`] resource.
//!
//! An aircraft entity carries [`Aircraft`] (the definition and, from its first physics step on,
//! the flight model), [`FlightControls`] (what the pilot or an agent commands, read every step)
//! and [`FlightSignals`] (the instruments, written every step), beside bevy_rapier's rigid-body
//! components that [`crate::spawn_aircraft`] inserts.

use std::sync::Arc;

use bevy::prelude::*;
use bevy_rapier3d::rapier::prelude::ColliderHandle;
use pfc_core::aircraft::Aircraft as Definition;
use pfc_core::model::Inputs;
use pfc_core::signals::Signals;
use pfc_core::wind::{ConstantWind, WeatherSource};
use pfc_rapier::{FlightBody, Spawn};

/// An aircraft: its validated definition, how it starts, and its flight model.
///
/// The flight model ([`FlightBody`]) needs the rapier handle of the entity's rigid body, which
/// bevy_rapier assigns when it inserts the body in its physics step; so [`Aircraft::flight`] is
/// `None` until the first physics step that sees the body, and then the plugin builds it from
/// [`Aircraft::spawn`] (engines at the spawn's RPM, its inputs, its gust seed or else a default
/// one from [`GustSeeds`]), exactly as `pfc_rapier::World::spawn` does.
#[derive(Component)]
#[require(FlightControls, FlightSignals)]
pub struct Aircraft {
    definition: Arc<Definition>,
    spawn: Spawn,
    pub(crate) collider_entities: Vec<Entity>,
    pub(crate) collider_handles: Vec<ColliderHandle>,
    pub(crate) flight: Option<FlightBody>,
    /// Within [`crate::NEAR_SCENE_AGL_M`] of the ground at the last step's start.
    pub(crate) near: bool,
    /// Radius of a sphere about the centre of mass that holds every strut ray, m (0 without
    /// gear).
    pub(crate) gear_reach: pfc_core::math::Real,
    /// The gust seed its flight model got (the spawn's, or [`GustSeeds`]' next), kept for a body
    /// bevy_rapier re-creates, rad.
    pub(crate) gust_seed: Option<pfc_core::math::Real>,
}

impl Aircraft {
    /// An aircraft of `definition` that starts as `spawn` says. [`crate::spawn_aircraft`] builds
    /// the whole entity (rigid body, colliders, mass); this component alone flies nothing.
    pub fn new(definition: impl Into<Arc<Definition>>, spawn: Spawn) -> Self {
        Self {
            definition: definition.into(),
            spawn,
            collider_entities: Vec::new(),
            collider_handles: Vec::new(),
            flight: None,
            near: true,
            gear_reach: 0.0,
            gust_seed: None,
        }
    }

    /// The validated definition.
    pub fn definition(&self) -> &Arc<Definition> {
        &self.definition
    }

    /// How the aircraft starts (pose, velocities, inputs, engine RPM, gust seed).
    pub fn spawn(&self) -> &Spawn {
        &self.spawn
    }

    /// The flight model, from the first physics step on (`None` before it).
    pub fn flight(&self) -> Option<&FlightBody> {
        self.flight.as_ref()
    }

    /// The flight model, to set engine RPM, flaps or the impulse mode directly.
    pub fn flight_mut(&mut self) -> Option<&mut FlightBody> {
        self.flight.as_mut()
    }

    /// The entities that carry the aircraft's colliders: the aircraft entity itself, with one
    /// compound collider, when the definition's colliders share one friction and restitution;
    /// else one child entity per collider, in the definition's order (see [`crate::spawn`]).
    pub fn collider_entities(&self) -> &[Entity] {
        &self.collider_entities
    }
}

/// What the aircraft is commanded: the core's [`Inputs`] (stick, pedals, throttle, flap lever,
/// brakes in [`Inputs::controls`]; hull health, engine failures). The plugin hands them to the
/// flight model at every physics step.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct FlightControls(pub Inputs);

/// The instrument signals of the last physics step (airspeed in km/h, altitude and AGL in m,
/// attitude in degrees, RPM, load factor, contact flags: [`Signals`] lists each with its unit).
/// Zero until the first physics step.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct FlightSignals(pub Signals);

/// Where the default gust seeds come from. An aircraft whose [`Spawn`] gives no gust seed gets
/// `pfc_rapier::world::default_gust_seed(seed, n)` (rad, in [0, 2π)) for the n-th such aircraft
/// the plugin starts in this App, counting from 0 in the order it first flies them (aircraft
/// spawned in the same frame: in the order of Bevy's query, the spawn order for aircraft built
/// alike): the seeds `pfc_rapier::World` gives its slots 0, 1, 2... So aircraft spawned alike do
/// not all fly the same gusts, and the same sequence of spawns flies the same gusts again. A body
/// that bevy_rapier re-creates keeps its aircraft's seed.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GustSeeds {
    /// The seed the defaults are mixed from (`pfc_rapier::WorldConfig::seed`'s role); 0 by
    /// default.
    pub seed: u64,
    /// Default seeds handed out so far.
    pub(crate) next: u32,
}

impl GustSeeds {
    /// Default seeds mixed from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { seed, next: 0 }
    }

    /// Default seeds handed out so far.
    pub fn handed_out(&self) -> u32 {
        self.next
    }

    /// The next default seed, rad.
    pub(crate) fn take(&mut self) -> pfc_core::math::Real {
        let s = pfc_rapier::world::default_gust_seed(self.seed, self.next);
        self.next += 1;
        s
    }
}

/// The weather every aircraft flies in: any [`WeatherSource`] (calm by default). The core samples
/// it at 2 Hz per aircraft and adds its gusts.
#[derive(Resource)]
pub struct Weather(pub Box<dyn WeatherSource + Send + Sync>);

impl Weather {
    /// Weather from any source.
    pub fn new(source: impl WeatherSource + Send + Sync + 'static) -> Self {
        Self(Box::new(source))
    }
}

impl Default for Weather {
    fn default() -> Self {
        Self::new(ConstantWind::calm())
    }
}

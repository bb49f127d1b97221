//! `.aircraft.toml` files as Bevy assets: [`AircraftAsset`], its [`AircraftLoader`], and
//! [`AircraftFromAsset`], a component that becomes a whole aircraft once its asset has loaded.
//!
//! The loader parses and validates the file with `pfc_rapier::presets::parse`, so a broken file
//! fails to load with an error that names the file and the field path (for example
//! `broken.aircraft.toml: surfaces[0].chord: must be > 0, got -1.0`): the asset server's
//! `LoadState::Failed` carries it, and the plugin logs it and sends an [`AircraftLoadFailed`]
//! message for each entity that waited for it.

use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext, LoadState};
use bevy::prelude::*;
use pfc_core::aircraft::{Aircraft as Definition, AircraftDef};
use pfc_rapier::Spawn;
use std::sync::Arc;

use crate::spawn::insert_aircraft;

/// An aircraft definition loaded from a `.aircraft.toml` file: the definition as written and
/// validated.
#[derive(Asset, TypePath, Debug)]
pub struct AircraftAsset {
    /// The definition as the file wrote it.
    pub def: AircraftDef,
    /// The validated aircraft, ready to fly.
    pub aircraft: Arc<Definition>,
}

/// Loads `.aircraft.toml` files into [`AircraftAsset`]s (registered by [`crate::PfcPlugin`]).
#[derive(Default, TypePath)]
pub struct AircraftLoader;

/// Why an aircraft file did not load: not UTF-8, or not a valid aircraft (the message names the
/// file and the field path).
#[derive(Debug)]
pub struct AircraftLoadError(pub String);

impl std::fmt::Display for AircraftLoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for AircraftLoadError {}

impl AssetLoader for AircraftLoader {
    type Asset = AircraftAsset;
    type Settings = ();
    type Error = AircraftLoadError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<AircraftAsset, AircraftLoadError> {
        let origin = load_context.path().to_string();
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .await
            .map_err(|e| AircraftLoadError(format!("{origin}: {e}")))?;
        let text = String::from_utf8(bytes)
            .map_err(|e| AircraftLoadError(format!("{origin}: not UTF-8 text: {e}")))?;
        let (def, aircraft) = pfc_rapier::presets::parse(&text, &origin)
            .map_err(|e| AircraftLoadError(e.to_string()))?;
        Ok(AircraftAsset {
            def,
            aircraft: Arc::new(aircraft),
        })
    }

    fn extensions(&self) -> &[&str] {
        &["aircraft.toml"]
    }
}

/// An aircraft waiting for its definition file: once the asset has loaded, the plugin inserts
/// the whole aircraft on this entity (as [`crate::spawn_aircraft`] builds it) and removes this
/// component. If the file fails to load, it logs the error, sends [`AircraftLoadFailed`] and
/// removes this component.
#[derive(Component, Clone, Debug)]
pub struct AircraftFromAsset {
    /// The definition file.
    pub handle: Handle<AircraftAsset>,
    /// Where and how it starts.
    pub spawn: Spawn,
}

/// An aircraft file failed to load for an [`AircraftFromAsset`] entity.
#[derive(Message, Clone, Debug)]
pub struct AircraftLoadFailed {
    /// The entity that waited for it.
    pub entity: Entity,
    /// The asset server's error: the file, the field path and what is wrong.
    pub error: String,
}

/// Turn each [`AircraftFromAsset`] whose asset has loaded into an aircraft.
pub fn spawn_from_assets(
    mut commands: Commands,
    pending: Query<(Entity, &AircraftFromAsset)>,
    assets: Res<Assets<AircraftAsset>>,
    server: Res<AssetServer>,
    mut failures: MessageWriter<AircraftLoadFailed>,
) {
    for (entity, wait) in &pending {
        if let Some(asset) = assets.get(&wait.handle) {
            commands.entity(entity).remove::<AircraftFromAsset>();
            insert_aircraft(&mut commands, entity, asset.aircraft.clone(), &wait.spawn);
        } else if let LoadState::Failed(e) = server.load_state(&wait.handle) {
            let error = e.to_string();
            log::error!("pfc-bevy: aircraft of {entity}: {error}");
            commands.entity(entity).remove::<AircraftFromAsset>();
            failures.write(AircraftLoadFailed { entity, error });
        }
    }
}

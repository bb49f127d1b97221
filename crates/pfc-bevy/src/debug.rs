//! [`PfcDebugPlugin`] (feature `debug-gizmos`): pfc-rapier's debug lines
//! (`pfc_rapier::debug::flight_lines`: each panel's force arrow and outline, the body axes, the
//! wind, the flight path, the net aerodynamic force) drawn as Bevy gizmo lines every frame, for
//! every aircraft. [`PfcDebugPlugin::TOGGLE_KEY`] (F3) turns them on and off when Bevy's input
//! plugin is present.

use bevy::prelude::*;
use bevy_rapier3d::plugin::context::{
    DefaultRapierContext, RapierContextEntityLink, RapierRigidBodySet,
};
use pfc_rapier::DebugLine;
use pfc_rapier::debug::flight_lines;

use crate::components::Aircraft;

/// Draws the flight model's debug lines as gizmos (see the [module](self) docs).
#[derive(Default)]
pub struct PfcDebugPlugin;

impl PfcDebugPlugin {
    /// The key that turns the lines on and off.
    pub const TOGGLE_KEY: KeyCode = KeyCode::F3;
}

/// Whether the debug lines are drawn (on by default).
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq)]
pub struct DebugDraw(pub bool);

impl Default for DebugDraw {
    fn default() -> Self {
        Self(true)
    }
}

impl Plugin for PfcDebugPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<DebugDraw>()
            .add_systems(Update, (toggle, draw).chain());
    }
}

fn toggle(keys: Option<Res<ButtonInput<KeyCode>>>, mut draw: ResMut<DebugDraw>) {
    if keys.is_some_and(|k| k.just_pressed(PfcDebugPlugin::TOGGLE_KEY)) {
        draw.0 = !draw.0;
    }
}

/// Every aircraft's lines, from its last physics step.
fn draw(
    draw: Res<DebugDraw>,
    sets: Query<(Entity, &RapierRigidBodySet, Has<DefaultRapierContext>)>,
    aircraft: Query<(&Aircraft, Option<&RapierContextEntityLink>)>,
    mut gizmos: Gizmos,
    mut lines: Local<Vec<DebugLine>>,
) {
    if !draw.0 {
        return;
    }
    let default = sets.iter().find(|s| s.2).map(|s| s.0);
    for (a, link) in &aircraft {
        let Some(flight) = a.flight() else {
            continue;
        };
        // The body's rapier context: the aircraft's link, or the default one.
        let Some(Ok((_, set, _))) = link.map(|l| l.0).or(default).map(|c| sets.get(c)) else {
            continue;
        };
        let Some(body) = set.bodies.get(flight.handle()) else {
            continue;
        };
        lines.clear();
        flight_lines(flight, body, &mut lines);
        for l in lines.iter() {
            let [r, g, b, alpha] = l.color;
            gizmos.line(
                Vec3::from_array(l.a),
                Vec3::from_array(l.b),
                Color::linear_rgba(r, g, b, alpha),
            );
        }
    }
}

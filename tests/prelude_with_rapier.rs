//! `use pfc::prelude::*;` and `use rapier3d::prelude::*;` together: the two globs must not both
//! export a name, or every use of it is ambiguous (error E0659). This file uses every name of pfc's
//! prelude next to rapier's math types, so that a colliding name added to either prelude stops it
//! compiling.

#![deny(ambiguous_glob_imports)]

use pfc::prelude::*;
use rapier3d::prelude::*;

#[test]
fn both_preludes_glob_imported_together() {
    // pfc's prelude, every name.
    let _: Option<AeroParams> = None;
    let _: Option<LiftModel> = None;
    let _: Option<SurfaceFrame> = None;
    let _: Option<Aircraft> = None;
    let _: Option<AircraftDef> = None;
    let _: Option<AirflowMode> = None;
    let _: Option<DefinitionError> = None;
    let _: Option<SurfaceDef> = None;
    let _: Option<Atmosphere> = None;
    let _: Option<AtmosphereModel> = None;
    let _: Option<ControlAxis> = None;
    let _: Option<ControlInputs> = None;
    let _: Option<EngineDef> = None;
    let _: Option<BodyState> = None;
    let _: Option<Environment> = None;
    let _: Option<Inputs> = None;
    let _: Option<Output> = None;
    let _: Option<State> = None;
    let _ = step;
    let _: Option<Signals> = None;
    let _: Option<ConstantWind> = None;
    let _: Option<FnWind<()>> = None;
    let _: Option<&dyn WeatherSource> = None;
    let _: Option<WindParams> = None;
    // The math names are rapier's (glam's `Vec3::ZERO`, rapier's `Real`); the core's (nalgebra's
    // `Vector3::zeros`) are at `pfc::math`.
    let glam: Vec3 = Vec3::ZERO;
    let _: Vector = glam;
    let _: Real = glam.x;
    let _: Option<RigidBodySet> = None;
    let core: pfc::math::Vec3 = pfc::math::Vec3::zeros();
    let _: pfc::math::Quat = pfc::math::Quat::identity();
    let _: pfc::math::Real = core.x;
    assert_eq!((glam.x, core.x), (0.0, 0.0));
}

//! [`AircraftId`]: how a [`crate::World`] names its aircraft.
//!
//! It lives in its own module, below both the world and the error type, so that
//! [`crate::Error::UnknownAircraft`] can carry one without the error module importing the world.

/// An aircraft's index in its world, in spawn order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct AircraftId(pub u32);

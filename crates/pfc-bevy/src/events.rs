//! Touchdown and crash messages: what [`pfc_core::contact`] reports after a physics step, for an
//! aircraft entity. Read them with `MessageReader<Touchdown>` / `MessageReader<Crash>`.

use bevy::prelude::*;

/// An aircraft touched down: its first ground contact since it was last airborne.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Touchdown {
    /// The aircraft entity.
    pub entity: Entity,
    /// What the core measured: sink rate (m/s, positive down), ground speed (m/s), time (s).
    pub touchdown: pfc_core::contact::Touchdown,
}

/// An aircraft crashed (latched in the flight model until it is reset).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Crash {
    /// The aircraft entity.
    pub entity: Entity,
    /// Why, when (s) and at what ground load factor (g).
    pub crash: pfc_core::contact::Crash,
}

//! # pfc: a force-based fixed-wing flight model on rapier
//!
//! This is the front door. It re-exports the no_std core [`core`] (`pfc-core`) and its common names
//! in [`prelude`].
pub use pfc_core as core;
pub use pfc_core::prelude;

/// The README's Rust examples, compiled and run as doctests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

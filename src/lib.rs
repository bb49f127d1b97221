pub use pfc_core as core;

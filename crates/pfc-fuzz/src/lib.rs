//! # pfc-fuzz: the coverage-guided fuzzing harness of pfc
//!
//! Property tests (proptest, `crates/pfc-core/tests/proptest_tick.rs`) try random inputs from
//! distributions someone wrote down. A coverage-guided fuzzer (libFuzzer, through cargo-fuzz)
//! instead mutates inputs toward the branches no input has reached yet, which is how it finds the
//! one TOML byte offset or the one 10³⁰ that nobody thought to draw. This crate holds what is
//! fuzzed: one function per target, each taking the fuzzer's bytes and panicking when a property
//! fails. It is plain stable Rust, so the same functions serve two callers:
//!
//! - `fuzz/fuzz_targets/<target>.rs` (cargo-fuzz's layout, built by `cargo +nightly fuzz`, outside
//!   the workspace) wraps each function in libFuzzer's `fuzz_target!`: `make fuzz` and
//!   `make fuzz-smoke`.
//! - `tests/corpus.rs` replays every committed input (`fuzz/corpus/<target>/` and
//!   `fuzz/regressions/<target>/`) through the same functions in `cargo test --workspace`, so a
//!   crash once found stays fixed without nightly.
//!
//! | target | what it fuzzes | input |
//! |---|---|---|
//! | [`toml_definition`](mod@toml_definition) | the TOML loader, validation and the write/read round trip | TOML text |
//! | [`model_step`](mod@model_step) | the tick on edited presets, hostile body states, inputs, weather, `dt` | structured ([`arbitrary`]) |
//! | [`signal_decode`](mod@signal_decode) | the signals' wire decode, and the encode/decode round trip | raw bytes, also read as structured |
//! | [`world_ops`](mod@world_ops) | a rapier `World` under a sequence of operations, snapshots included | structured |
//!
//! Each target's module documents its properties and why they are the promise: the guards'
//! limits (docs/model.md §7), SafeNum and the wire resolution (§8), bit-identical snapshots.
//!
//! ## Where it sits
//!
//! pfc-fuzz is a leaf above pfc-rapier and pfc-core: it uses their public API only, and nothing
//! depends on it. It is not published. [`num`] holds the float shapes the structured targets draw
//! from.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod model_step;
pub mod num;
pub mod signal_decode;
pub mod toml_definition;
pub mod world_ops;

pub use model_step::{MAX_EDITS, MAX_TICKS, model_step};
pub use signal_decode::{MAX_ENGINES_ON_WIRE, signal_decode};
pub use toml_definition::toml_definition;
pub use world_ops::{MAX_OPS, MAX_STEPS_PER_OP, world_ops};

/// A fuzz target: the fuzzer's bytes in, a panic when a property fails.
pub type Target = fn(&[u8]);

/// Every target by name, as cargo-fuzz and the corpus directories name them.
pub const TARGETS: [(&str, Target); 4] = [
    ("toml_definition", toml_definition),
    ("model_step", model_step),
    ("signal_decode", signal_decode),
    ("world_ops", world_ops),
];

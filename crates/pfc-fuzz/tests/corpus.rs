//! Replay every committed fuzz input through its target, on stable, in `cargo test --workspace`.
//!
//! `fuzz/corpus/<target>/` holds the seeds and the inputs `make fuzz` kept for new coverage;
//! `fuzz/regressions/<target>/` holds every input that once crashed or failed a property, each
//! fixed since. A panic here is a regression (or a new finding in a corpus entry): the test names
//! the file, which `cargo +nightly fuzz run <target> <file>` replays under libFuzzer.

use std::path::{Path, PathBuf};

use pfc_fuzz::{TARGETS, Target};

/// The files of `dir`, sorted (none when it does not exist).
fn files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("a readable directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

/// Run `target` on every file of `dir`; returns how many there were.
fn replay(name: &str, target: Target, dir: &Path) -> usize {
    let files = files(dir);
    for f in &files {
        let data = std::fs::read(f).expect("a readable corpus file");
        let run = std::panic::catch_unwind(|| target(&data));
        assert!(run.is_ok(), "{name} failed on {}", f.display());
    }
    files.len()
}

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz")
}

#[test]
fn every_corpus_and_regression_input_passes_its_target() {
    let root = fuzz_dir();
    for (name, target) in TARGETS {
        let corpus = replay(name, target, &root.join("corpus").join(name));
        let regressions = replay(name, target, &root.join("regressions").join(name));
        assert!(corpus > 0, "fuzz/corpus/{name}/ has no inputs");
        eprintln!("{name}: {corpus} corpus inputs, {regressions} regressions replayed");
    }
}

#[test]
fn there_is_a_corpus_directory_for_every_target_and_no_other() {
    let mut dirs: Vec<String> = std::fs::read_dir(fuzz_dir().join("corpus"))
        .expect("fuzz/corpus exists")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    dirs.sort();
    let mut names: Vec<&str> = TARGETS.iter().map(|(n, _)| *n).collect();
    names.sort();
    assert_eq!(dirs, names);
}

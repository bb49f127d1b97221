//! Print the structured input a fuzz input decodes to: `cargo run -p pfc-fuzz --example describe --
//! <target> <file>`, e.g. for a crash in `fuzz/artifacts/model_step/`. Then run the target on it, so
//! that a failing property prints its message and backtrace on stable.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [target, file] = args.as_slice() else {
        eprintln!("usage: describe <target> <file>");
        return ExitCode::from(2);
    };
    let data = match std::fs::read(file) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("{file}: {e}");
            return ExitCode::from(2);
        }
    };
    let text = match target.as_str() {
        "model_step" => pfc_fuzz::model_step::describe(&data),
        "world_ops" => pfc_fuzz::world_ops::describe(&data),
        "signal_decode" => pfc_fuzz::signal_decode::describe(&data),
        "toml_definition" => Some(String::from_utf8_lossy(&data).into_owned()),
        _ => {
            eprintln!(
                "unknown target {target}; one of {:?}",
                pfc_fuzz::TARGETS.map(|t| t.0)
            );
            return ExitCode::from(2);
        }
    };
    println!(
        "{}",
        text.unwrap_or_else(|| "(too short for a structured input)".into())
    );
    let run = pfc_fuzz::TARGETS
        .iter()
        .find(|t| t.0 == target)
        .expect("a known target")
        .1;
    run(&data);
    ExitCode::SUCCESS
}

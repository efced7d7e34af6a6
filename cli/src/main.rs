//! The `articulate` command line: look at a robot model (`inspect`),
//! evaluate its kinematics and dynamics at one state (`eval`), and print the
//! code `robot!` generates for it (`expand`), or write it as a product of
//! exponentials (`poe`).
//! `cargo install --path cli`; the guide: `docs/model.md#command-line`.
//!
//! Every failure prints `error: <message>` on stderr and exits with code 2:
//! clap's usage errors, and the model's (a file that does not load, a state
//! of the wrong size, an unknown frame).

mod args;
mod batch;
mod eval;
mod expand;
mod format;
mod inspect;

use args::{Cli, Command};
use clap::{CommandFactory, Parser};
use std::io::Write;
use std::process::ExitCode;

/// What a successful command prints: `stdout` on stdout, `notes` on stderr.
pub struct Output {
    pub stdout: String,
    pub notes: Vec<String>,
}

fn run(command: Option<Command>) -> Result<Output, String> {
    match command {
        None => Ok(Output { stdout: Cli::command().render_long_help().to_string(), notes: vec![] }),
        Some(Command::Inspect(a)) => inspect::run(&a),
        Some(Command::Eval(a)) => eval::run(&a),
        Some(Command::Expand(a)) => expand::run(&a),
        Some(Command::Poe(a)) => {
            a.fixed_base("poe")?;
            let model = a.load(0.0)?;
            let table = articulate_runtime::model::poe::PoeTable::from_model(&model).map_err(|e| e.to_string())?;
            Ok(Output {
                stdout: table.to_toml(),
                notes: model.warnings.iter().map(|w| format!("warning: {w}")).collect(),
            })
        }
    }
}

fn main() -> ExitCode {
    // Usage errors, `--help` and `--version`: clap prints them and exits (2 on errors).
    match run(Cli::parse().command) {
        Ok(out) => {
            let mut stderr = std::io::stderr().lock();
            for note in &out.notes {
                let _ = writeln!(stderr, "{note}");
            }
            let mut stdout = std::io::stdout().lock();
            match stdout.write_all(out.stdout.as_bytes()).and_then(|()| stdout.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                // `articulate inspect robot.urdf | head`: not an error of ours.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    let _ = writeln!(stderr, "error: cannot write the output: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Err(message) => {
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(2)
        }
    }
}

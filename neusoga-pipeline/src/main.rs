//! The `neusoga` command-line tool. Exit codes: 0 success, 1 runtime failure, 2 bad input.

use std::process::ExitCode;

use clap::Parser;
use neusoga_pipeline::cli::Cli;
use neusoga_pipeline::commands;

fn main() -> ExitCode {
    // An interrupted run removes its staging folders (a killed one: the next run into the same
    // folder does); 130 is the shell's status for SIGINT.
    let _ = ctrlc::set_handler(|| {
        neusoga_pipeline::outdir::remove_staged();
        std::process::exit(130);
    });
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // --help and --version print to stdout and succeed; usage errors are one line on
            // stderr and exit with 2.
            if !e.use_stderr() {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            let text = e.render().to_string();
            let line = text
                .lines()
                .map(str::trim)
                .find(|l| !l.is_empty())
                .unwrap_or("error: invalid arguments");
            let line = if line.starts_with("error:") {
                line.to_string()
            } else {
                format!("error: {line}")
            };
            eprintln!("{line} (see neusoga --help)");
            return ExitCode::from(2);
        }
    };
    match commands::execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

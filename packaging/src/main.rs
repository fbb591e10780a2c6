//! `cargo run -p packaging --release [-- --example] [--extra-binary PLATFORM=PATH]... [--out DIR]`
//!
//! Builds the release cdylib of every FMU in [`packaging::fmus::FMUS`] (or the `Decay` reference
//! model with `--example`) and writes `<target>/fmu/<modelIdentifier>.fmu`.
#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;

use packaging::{fmus, package, ExtraBinary, PackagingError};

const USAGE: &str =
    "usage: packaging [--example] [--debug] [--extra-binary PLATFORM=PATH]... [--out DIR]";

fn run() -> Result<(), PackagingError> {
    let mut example = false;
    let mut release = true;
    let mut extra = Vec::new();
    let mut out: Option<PathBuf> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--example" => example = true,
            "--debug" => release = false,
            "--extra-binary" => {
                let v = args.next().unwrap_or_default();
                extra.push(v.parse::<ExtraBinary>()?);
            }
            "--out" => out = args.next().map(PathBuf::from),
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => {
                return Err(PackagingError::Cargo {
                    command: "packaging".into(),
                    reason: format!("unknown argument {other:?}; {USAGE}"),
                })
            }
        }
    }
    let entries: Vec<fmus::FmuEntry> = if example {
        vec![fmus::EXAMPLE]
    } else {
        fmus::FMUS.to_vec()
    };
    if entries.is_empty() {
        return Err(PackagingError::Cargo {
            command: "packaging".into(),
            reason: "no FMU registered in packaging::fmus::FMUS (use --example for Decay)".into(),
        });
    }
    for e in &entries {
        let path = package(e, release, &extra, out.as_deref())?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging: {e}");
            ExitCode::FAILURE
        }
    }
}

//! `cargo run -p packaging --release [-- OPTIONS]`
//!
//! Builds the release cdylib of every FMU in [`packaging::fmus::FMUS`] (or the `Decay` reference
//! model with `--example`) and writes `<target>/fmu/<modelIdentifier>.fmu`. By default the
//! `linux64` library is built with `cargo-zigbuild` against glibc 2.17 and stripped, its debug
//! information kept in `<out>/debug/linux64/`; `--no-zig` builds it with a plain `cargo build`.
//! The FMI 3.0 FMUs of [`packaging::fmus::FMUS_FMI3`] go to `<out>/fmi3/` the same way.
#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;

use packaging::{fmus, package_all, ExtraBinary, Options, PackagingError, Toolchain};

const USAGE: &str = "usage: packaging [--example] [--debug] [--no-zig] \
[--extra-binary MODEL:PLATFORM=PATH]... [--extra-binary-fmi3 MODEL:PLATFORM=PATH]... [--out DIR]

  --example       package the Decay test model (tests/decay) instead of the FMUs
  --debug         debug profile instead of release
  --no-zig        build the linux64 library with a plain `cargo build` (it then needs this
                  machine's glibc or newer) instead of cargo-zigbuild against glibc 2.17
  --extra-binary MODEL:PLATFORM=PATH
                  add a library built elsewhere to the FMU whose modelIdentifier is MODEL, as
                  binaries/PLATFORM/MODEL.<dll|dylib|so>; PLATFORM one of win32, win64, linux32,
                  darwin64, aarch64-linux, aarch64-darwin. It must be a shared library of that
                  platform's format and architecture exporting every fmi2 function the FMU's own
                  linux64 library exports
  --extra-binary-fmi3 MODEL:PLATFORM=PATH
                  the same for the FMI 3.0 FMU of MODEL (<out>/fmi3/), as
                  binaries/PLATFORM/MODEL.<dll|dylib|so> with PLATFORM an FMI 3.0 platform tuple:
                  x86-windows, x86_64-windows, x86-linux, x86_64-darwin, aarch64-linux,
                  aarch64-darwin; the library must export every fmi3 function of the FMI 3.0
                  FMU's own x86_64-linux library
  --out DIR       write the .fmu files to DIR (default <target>/fmu; the FMI 3.0 FMUs
                  to DIR/fmi3)

--extra-binary libraries go into the FMI 2.0 FMUs only, --extra-binary-fmi3 ones into the
FMI 3.0 FMUs only.";

fn usage_error(reason: String) -> PackagingError {
    PackagingError::Cargo {
        command: "packaging".into(),
        reason: format!("{reason}\n{USAGE}"),
    }
}

fn run() -> Result<(), PackagingError> {
    let mut example = false;
    let mut options = Options::default();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--example" => example = true,
            "--debug" => options.release = false,
            "--no-zig" => options.toolchain = Toolchain::Cargo,
            "--extra-binary" => {
                let v = args.next().ok_or_else(|| {
                    usage_error("--extra-binary needs MODEL:PLATFORM=PATH".into())
                })?;
                options.extra.push(v.parse::<ExtraBinary>()?);
            }
            "--extra-binary-fmi3" => {
                let v = args.next().ok_or_else(|| {
                    usage_error("--extra-binary-fmi3 needs MODEL:PLATFORM=PATH".into())
                })?;
                options.extra.push(ExtraBinary::parse_fmi3(&v)?);
            }
            "--out" => {
                let d = args
                    .next()
                    .ok_or_else(|| usage_error("--out needs a directory".into()))?;
                options.out_dir = Some(PathBuf::from(d));
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => return Err(usage_error(format!("unknown argument {other:?}"))),
        }
    }
    let entries: Vec<fmus::FmuEntry> = if example {
        vec![fmus::EXAMPLE]
    } else {
        fmus::FMUS.iter().chain(fmus::FMUS_FMI3).copied().collect()
    };
    if entries.is_empty() {
        return Err(usage_error(
            "no FMU registered in packaging::fmus::FMUS (use --example for Decay)".into(),
        ));
    }
    for path in package_all(&entries, &options)? {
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

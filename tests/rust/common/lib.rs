//! Shared helpers of the end-to-end tests of the packaged `MovingCantileverBeam.fmu`:
//! locating the archive the packaging tool wrote, unpacking it, reading the variable names,
//! value references and GUID from its `modelDescription.xml` (so no test hard-codes a value
//! reference), finding the Python that has fmpy, and calling the cdylib through its C ABI
//! ([`abi`]; the FMI 3.0 ABI of the FMI 3.0 FMUs: [`abi3`]).

pub mod abi;
pub mod abi3;
pub mod description;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub use description::{Description, VarType, Variable};

/// The FMU under test (its modelIdentifier).
pub const MODEL_IDENTIFIER: &str = "MovingCantileverBeam";

/// Errors of the helpers, each carrying the offending path or value.
#[derive(Debug, thiserror::Error)]
pub enum E2eError {
    /// The packaged FMU is not there.
    #[error("{path} is missing: run `cargo run -p packaging --release` first (with the same CARGO_TARGET_DIR)")]
    FmuMissing {
        /// Where it was looked for.
        path: PathBuf,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The archive is not a zip file.
    #[error("{path} is not a zip archive: {source}")]
    Zip {
        /// The archive.
        path: PathBuf,
        /// Why.
        source: zip::result::ZipError,
    },
    /// modelDescription.xml did not parse.
    #[error("modelDescription.xml: {0}")]
    Xml(String),
    /// No variable of that name.
    #[error("no variable named {0:?} in modelDescription.xml")]
    UnknownVariable(String),
}

/// The workspace root (parent of this crate's directory).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ lives inside the workspace")
        .to_path_buf()
}

/// The cargo target directory: `$CARGO_TARGET_DIR` (relative paths taken from the workspace
/// root, as cargo does when run there), else `<workspace>/target`.
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => workspace_root().join(d),
        _ => workspace_root().join("target"),
    }
}

/// `<target dir>/fmu/MovingCantileverBeam.fmu`, or an error telling how to build it.
pub fn fmu_path() -> Result<PathBuf, E2eError> {
    packaged(MODEL_IDENTIFIER)
}

/// `<target dir>/fmu/<model>.fmu`, or an error telling how to build it.
pub fn packaged(model: &str) -> Result<PathBuf, E2eError> {
    let path = target_dir().join("fmu").join(format!("{model}.fmu"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(E2eError::FmuMissing { path })
    }
}

/// The `Decay` test model packaged into `<target dir>/fmu/test/Decay.fmu` by the packaging
/// tool's self-test mode, once per test process (cargo rebuilds it only when it changed).
pub fn decay_fmu_path() -> &'static Path {
    static CELL: OnceLock<PathBuf> = OnceLock::new();
    CELL.get_or_init(|| {
        let out = target_dir().join("fmu").join("test");
        let status = std::process::Command::new(env!("CARGO"))
            .args([
                "run",
                "-q",
                "-p",
                "packaging",
                "--release",
                "--",
                "--example",
                "--out",
            ])
            .arg(&out)
            .current_dir(workspace_root())
            .status()
            .expect("run the packaging tool");
        assert!(status.success(), "packaging --example failed");
        out.join("Decay.fmu")
    })
}

/// Extracts every entry of the archive at `fmu` below `dest`.
pub fn unpack(fmu: &Path, dest: &Path) -> Result<(), E2eError> {
    let file = std::fs::File::open(fmu).map_err(|source| E2eError::Io {
        path: fmu.to_path_buf(),
        source,
    })?;
    let mut zip = zip::ZipArchive::new(file).map_err(|source| E2eError::Zip {
        path: fmu.to_path_buf(),
        source,
    })?;
    zip.extract(dest).map_err(|source| E2eError::Zip {
        path: fmu.to_path_buf(),
        source,
    })
}

/// The FMU unpacked once per test process, with its parsed description.
#[derive(Debug)]
pub struct Unpacked {
    /// Directory holding `modelDescription.xml`, `binaries/`, `documentation/`.
    pub dir: PathBuf,
    /// The parsed modelDescription.xml.
    pub description: Description,
}

impl Unpacked {
    /// Path of the Linux cdylib inside the unpacked FMU (`binaries/linux64/` for FMI 2.0,
    /// the platform tuple `binaries/<arch>-linux/` for FMI 3.0).
    pub fn library(&self) -> PathBuf {
        let platform = if self.description.fmi_version.starts_with('3') {
            format!("{}-linux", std::env::consts::ARCH)
        } else {
            "linux64".to_owned()
        };
        self.dir
            .join("binaries")
            .join(platform)
            .join(format!("{}.so", self.description.model_identifier))
    }
}

/// Unpacks the FMU into `<target dir>/fmu-e2e/unpacked-<pid>` on first use (panics with the reason,
/// e.g. that the FMU has not been built).
pub fn unpacked() -> &'static Unpacked {
    static CELL: OnceLock<Unpacked> = OnceLock::new();
    CELL.get_or_init(|| unpack_once(&fmu_path().unwrap_or_else(|e| panic!("{e}")), "unpacked"))
}

/// The packaged `ServoAxis.fmu`, unpacked once per test process.
pub fn unpacked_servo() -> &'static Unpacked {
    static CELL: OnceLock<Unpacked> = OnceLock::new();
    CELL.get_or_init(|| {
        unpack_once(
            &packaged("ServoAxis").unwrap_or_else(|e| panic!("{e}")),
            "servo",
        )
    })
}

/// `<target dir>/fmu/fmi3/<model>.fmu` (the FMI 3.0 Co-Simulation FMU), or an error telling how
/// to build it.
pub fn packaged_fmi3(model: &str) -> Result<PathBuf, E2eError> {
    packaged(&format!("fmi3/{model}"))
}

/// The packaged FMI 3.0 `MovingCantileverBeam.fmu`, unpacked once per test process.
pub fn unpacked_fmi3() -> &'static Unpacked {
    static CELL: OnceLock<Unpacked> = OnceLock::new();
    CELL.get_or_init(|| {
        unpack_once(
            &packaged_fmi3(MODEL_IDENTIFIER).unwrap_or_else(|e| panic!("{e}")),
            "fmi3beam",
        )
    })
}

/// The packaged FMI 3.0 `ServoAxis.fmu`, unpacked once per test process.
pub fn unpacked_fmi3_servo() -> &'static Unpacked {
    static CELL: OnceLock<Unpacked> = OnceLock::new();
    CELL.get_or_init(|| {
        unpack_once(
            &packaged_fmi3("ServoAxis").unwrap_or_else(|e| panic!("{e}")),
            "fmi3servo",
        )
    })
}

/// The `Decay` test model, packaged ([`decay_fmu_path`]) and unpacked once per test process.
pub fn unpacked_decay() -> &'static Unpacked {
    static CELL: OnceLock<Unpacked> = OnceLock::new();
    CELL.get_or_init(|| unpack_once(decay_fmu_path(), "decay"))
}

/// Unpack `fmu` into `<target dir>/fmu-e2e/<tag>-<pid>` and parse its description.
fn unpack_once(fmu: &Path, tag: &str) -> Unpacked {
    let scratch = target_dir().join("fmu-e2e");
    remove_stale_unpacks(&scratch);
    let dir = scratch.join(format!("{tag}-{}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).expect("clear a stale unpack directory");
    }
    unpack(fmu, &dir).unwrap_or_else(|e| panic!("{e}"));
    let xml_path = dir.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&xml_path)
        .unwrap_or_else(|e| panic!("{}: {e}", xml_path.display()));
    let description = Description::parse(&xml).unwrap_or_else(|e| panic!("{e}"));
    Unpacked { dir, description }
}

/// Removes the `unpacked-<pid>` directories of test processes that have exited (statics are
/// never dropped, so each process leaves its copy behind; Linux: liveness from `/proc`).
fn remove_stale_unpacks(scratch: &Path) {
    let Ok(entries) = std::fs::read_dir(scratch) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.rsplit_once('-'))
            .map(|(_, p)| p)
        else {
            continue;
        };
        if !Path::new("/proc").join(pid).exists() {
            // Another process may be removing it at the same time: ignore failures.
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// The Python interpreter with fmpy: `$FMPY_PYTHON`, else `<workspace>/.venv/bin/python`
/// (`make venv`); `None` if none exists.
pub fn python() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("FMPY_PYTHON").filter(|p| !p.is_empty()) {
        return Some(PathBuf::from(p));
    }
    Some(workspace_root().join(".venv/bin/python")).filter(|p| p.is_file())
}

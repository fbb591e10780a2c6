//! The packaging tool: builds a model's cdylib and writes a deterministic FMI 2.0 `.fmu` archive
//! with `modelDescription.xml`, `binaries/<platform>/<modelIdentifier>.<ext>` and
//! `documentation/index.html`, all generated from the model's variable table.
#![forbid(unsafe_code)]

pub mod archive;
pub mod build;
pub mod docs;
pub mod fmus;

use std::path::{Path, PathBuf};

pub use fmus::{BuildTarget, FmuEntry};

/// Why packaging failed.
#[derive(Debug, thiserror::Error)]
pub enum PackagingError {
    /// `cargo build` (or `cargo metadata`) failed.
    #[error("{command}: {reason}")]
    Cargo {
        /// The command line.
        command: String,
        /// What went wrong.
        reason: String,
    },
    /// A built or extra binary is missing.
    #[error("binary {0} not found")]
    MissingBinary(PathBuf),
    /// A malformed `--extra-binary` option.
    #[error("--extra-binary {0:?}: expected PLATFORM=PATH with PLATFORM one of win64, win32, linux64, linux32, darwin64")]
    ExtraBinary(String),
    /// The variable table is inconsistent.
    #[error(transparent)]
    Table(#[from] model_description::TableError),
    /// File or zip I/O.
    #[error("{path}: {source}")]
    Io {
        /// Path involved.
        path: PathBuf,
        /// Error.
        source: std::io::Error,
    },
    /// The zip writer failed.
    #[error(transparent)]
    Zip(#[from] zip::result::ZipError),
}

/// A binary built elsewhere, added as `binaries/<platform>/<modelIdentifier>.<ext>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExtraBinary {
    /// FMI platform folder: `win64`, `darwin64`, ...
    pub platform: String,
    /// The file to add.
    pub path: PathBuf,
}

impl std::str::FromStr for ExtraBinary {
    type Err = PackagingError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        const PLATFORMS: [&str; 5] = ["win64", "win32", "linux64", "linux32", "darwin64"];
        match s.split_once('=') {
            Some((p, path)) if PLATFORMS.contains(&p) && !path.is_empty() => Ok(ExtraBinary {
                platform: p.to_owned(),
                path: PathBuf::from(path),
            }),
            _ => Err(PackagingError::ExtraBinary(s.to_owned())),
        }
    }
}

/// The file extension of a shared library on an FMI platform.
pub fn platform_extension(platform: &str) -> &'static str {
    if platform.starts_with("win") {
        "dll"
    } else if platform.starts_with("darwin") {
        "dylib"
    } else {
        "so"
    }
}

/// The archive members of one FMU (path, bytes, executable), given its built Linux binary.
pub fn members(
    entry: &FmuEntry,
    linux_binary: &[u8],
    extra: &[ExtraBinary],
) -> Result<Vec<archive::Member>, PackagingError> {
    let def = (entry.definition)();
    let id = def.info.model_identifier;
    let xml = model_description::ModelDescription::from_definition(def)?
        .to_xml()
        .map_err(|source| PackagingError::Io {
            path: "modelDescription.xml".into(),
            source,
        })?;
    let mut out = vec![
        archive::Member::file("modelDescription.xml", xml.into_bytes()),
        archive::Member::executable(format!("binaries/linux64/{id}.so"), linux_binary.to_vec()),
        archive::Member::file(
            "documentation/index.html",
            docs::index_html(def).into_bytes(),
        ),
    ];
    for x in extra {
        let bytes = std::fs::read(&x.path).map_err(|source| PackagingError::Io {
            path: x.path.clone(),
            source,
        })?;
        out.push(archive::Member::executable(
            format!(
                "binaries/{}/{id}.{}",
                x.platform,
                platform_extension(&x.platform)
            ),
            bytes,
        ));
    }
    Ok(out)
}

/// Build `entry` (release profile when `release`), write `<out_dir>/<modelIdentifier>.fmu`
/// and return its path.
pub fn package(
    entry: &FmuEntry,
    release: bool,
    extra: &[ExtraBinary],
    out_dir: Option<&Path>,
) -> Result<PathBuf, PackagingError> {
    let target_dir = build::target_dir()?;
    let so = build::build(entry, release, &target_dir)?;
    let binary = std::fs::read(&so).map_err(|source| PackagingError::Io {
        path: so.clone(),
        source,
    })?;
    let members = members(entry, &binary, extra)?;
    let bytes = archive::write(members)?;
    let out_dir = out_dir.map_or_else(|| target_dir.join("fmu"), Path::to_path_buf);
    std::fs::create_dir_all(&out_dir).map_err(|source| PackagingError::Io {
        path: out_dir.clone(),
        source,
    })?;
    let path = out_dir.join(format!(
        "{}.fmu",
        (entry.definition)().info.model_identifier
    ));
    std::fs::write(&path, bytes).map_err(|source| PackagingError::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

//! The packaging tool: builds a model's cdylib and writes a deterministic `.fmu` archive
//! with `modelDescription.xml`, `binaries/<platform>/<modelIdentifier>.<ext>` and
//! `documentation/` (an `index.html` and its figures), all generated from the model's variable
//! table and its crates: FMI 2.0 ([`fmus::FMUS`], `<out>/<id>.fmu`) and FMI 3.0
//! ([`fmus::FMUS_FMI3`], `<out>/fmi3/<id>.fmu`, `binaries/x86_64-linux/`), see [`Fmi`].
//!
//! The `linux64` library is built by default with `cargo-zigbuild` against glibc
//! [`build::PORTABLE_GLIBC`] and stripped; its debug information is kept beside the archive
//! (`<out>/debug/linux64/`). Libraries of other platforms, built on their own machines, are
//! added with [`ExtraBinary`] after checking their format, architecture and FMI exports.
#![forbid(unsafe_code)]

pub mod archive;
pub mod beam_page;
pub mod binary;
pub mod build;
pub mod docs;
pub mod fmus;
pub mod svg;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

pub use binary::Platform;
pub use build::Toolchain;
pub use fmus::{BuildTarget, Fmi, FmuEntry};

/// Why an `--extra-binary` file was refused.
#[derive(Debug, thiserror::Error)]
pub enum ExtraProblem {
    /// No FMU being packaged has this modelIdentifier.
    #[error("no FMU with modelIdentifier {model:?} is being packaged (known: {})", known.join(", "))]
    UnknownModel {
        /// The model named.
        model: String,
        /// The modelIdentifiers being packaged.
        known: Vec<String>,
    },
    /// The same model and platform given twice.
    #[error("given twice for this model and platform")]
    Duplicate,
    /// The path (or a symlink on it) cannot be resolved or read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The path as given or as resolved.
        path: PathBuf,
        /// Error.
        source: std::io::Error,
    },
    /// The path resolves to something other than a regular file.
    #[error("{} is a {kind}, not a regular file", resolved.display())]
    NotRegularFile {
        /// The path after resolving symlinks.
        resolved: PathBuf,
        /// What it is.
        kind: &'static str,
    },
    /// Not a shared library of the platform, or missing FMI entry points.
    #[error(transparent)]
    Library(#[from] binary::PlatformMismatch),
}

/// Why packaging failed.
#[derive(Debug, thiserror::Error)]
pub enum PackagingError {
    /// `cargo build` (or `cargo metadata`, `cargo zigbuild`, `objcopy`) failed.
    #[error("{command}: {reason}")]
    Cargo {
        /// The command line.
        command: String,
        /// What went wrong.
        reason: String,
    },
    /// A program the build needs is not installed.
    #[error("{tool}: {reason}")]
    Tool {
        /// The program.
        tool: String,
        /// What to do.
        reason: String,
    },
    /// A built binary is missing.
    #[error("binary {0} not found")]
    MissingBinary(PathBuf),
    /// The built library exports no `fmi2...` function.
    #[error("{0}: the built library exports no fmi2 function")]
    NoEntryPoints(PathBuf),
    /// The built library is not the shared library expected (format, kind).
    #[error("{}: {source}", path.display())]
    BuiltLibrary {
        /// The built file.
        path: PathBuf,
        /// What is wrong with it.
        source: binary::LibraryError,
    },
    /// The portable build needs a newer glibc than it was asked to link against.
    #[error("{}: needs glibc {needed} (symbol {symbol}), more than the {limit} it was built for", path.display())]
    GlibcTooNew {
        /// The built library.
        path: PathBuf,
        /// The highest version required.
        needed: binary::GlibcVersion,
        /// A symbol that requires it.
        symbol: String,
        /// The version asked for.
        limit: &'static str,
    },
    /// A malformed `--extra-binary` (or `--extra-binary-fmi3`) option.
    #[error("{} {spec:?}: {reason}; expected MODEL:PLATFORM=PATH, MODEL a modelIdentifier and PLATFORM one of {} ({} is built here), e.g. MovingCantileverBeam:{}=path/to/MovingCantileverBeam.dll", fmi.extra_option(), fmi.platform_names(), Platform::Linux64.folder_for(*fmi), Platform::Win64.folder_for(*fmi))]
    ExtraBinarySpec {
        /// The FMI version of the option.
        fmi: Fmi,
        /// The option's value.
        spec: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An extra binary file that cannot go into the FMU.
    #[error("{} {model}:{}={}: {problem}", fmi.extra_option(), platform.folder_for(*fmi), path.display())]
    ExtraBinary {
        /// The FMI version of the FMUs it is for.
        fmi: Fmi,
        /// The modelIdentifier given.
        model: String,
        /// The platform given.
        platform: Platform,
        /// The path given.
        path: PathBuf,
        /// Why it was refused.
        problem: ExtraProblem,
    },
    /// The documentation of a model could not be computed.
    #[error("documentation of {model}: {reason}")]
    Documentation {
        /// The modelIdentifier.
        model: String,
        /// What failed.
        reason: String,
    },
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

impl Platform {
    /// The folder under `binaries/` in an FMU of version `fmi`.
    pub fn folder_for(self, fmi: Fmi) -> &'static str {
        match fmi {
            Fmi::V2 => self.folder(),
            Fmi::V3 => self.fmi3_folder(),
        }
    }
}

impl Fmi {
    /// The command-line option adding extra binaries to the FMUs of this version.
    pub fn extra_option(self) -> &'static str {
        match self {
            Fmi::V2 => "--extra-binary",
            Fmi::V3 => "--extra-binary-fmi3",
        }
    }

    fn platform_names(self) -> String {
        match self {
            Fmi::V2 => Platform::names(),
            Fmi::V3 => Platform::fmi3_names(),
        }
    }
}

/// A library built elsewhere for one model, added as
/// `binaries/<platform>/<modelIdentifier>.<ext>` to the FMI 2.0 FMU
/// (`--extra-binary MODEL:PLATFORM=PATH`, PLATFORM an FMI 2.0 folder such as `win64`) or to the
/// FMI 3.0 FMU (`--extra-binary-fmi3 MODEL:PLATFORM=PATH`, PLATFORM an FMI 3.0 platform tuple
/// such as `x86_64-windows`; [`ExtraBinary::parse_fmi3`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExtraBinary {
    /// The modelIdentifier of the FMU it belongs to.
    pub model: String,
    /// The FMI platform.
    pub platform: Platform,
    /// The file to add (symlinks are resolved when it is read).
    pub path: PathBuf,
    /// The FMI version of the FMU it goes into; it must export that version's functions.
    pub fmi: Fmi,
}

impl std::str::FromStr for ExtraBinary {
    type Err = PackagingError;
    /// `MODEL:PLATFORM=PATH` for the FMI 2.0 FMU.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ExtraBinary::parse(s, Fmi::V2)
    }
}

impl ExtraBinary {
    /// `MODEL:PLATFORM=PATH` for the FMI 3.0 FMU, PLATFORM an FMI 3.0 platform tuple.
    pub fn parse_fmi3(s: &str) -> Result<ExtraBinary, PackagingError> {
        ExtraBinary::parse(s, Fmi::V3)
    }

    fn parse(s: &str, fmi: Fmi) -> Result<ExtraBinary, PackagingError> {
        let refuse = |reason: String| PackagingError::ExtraBinarySpec {
            fmi,
            spec: s.to_owned(),
            reason,
        };
        let (head, path) = s
            .split_once('=')
            .ok_or_else(|| refuse("no '=' before the path".into()))?;
        if path.is_empty() {
            return Err(refuse("empty path".into()));
        }
        let (model, platform) = head.split_once(':').ok_or_else(|| {
            refuse("no MODEL: before the platform (the binary belongs to one FMU)".into())
        })?;
        if model.is_empty() {
            return Err(refuse("empty model identifier".into()));
        }
        let platform = match fmi {
            Fmi::V2 => platform.parse::<Platform>(),
            Fmi::V3 => Platform::from_fmi3_folder(platform),
        }
        .map_err(refuse)?;
        if platform == Platform::Linux64 {
            return Err(refuse(format!(
                "{} is the platform this tool builds itself",
                platform.folder_for(fmi)
            )));
        }
        Ok(ExtraBinary {
            model: model.to_owned(),
            platform,
            path: PathBuf::from(path),
            fmi,
        })
    }

    fn refuse(&self, problem: ExtraProblem) -> PackagingError {
        PackagingError::ExtraBinary {
            fmi: self.fmi,
            model: self.model.clone(),
            platform: self.platform,
            path: self.path.clone(),
            problem,
        }
    }

    /// Resolve symlinks, check for a regular file, read it, and check it is a library of
    /// `self.platform` that exports every name in `required`.
    pub fn read_checked(&self, required: &BTreeSet<String>) -> Result<Vec<u8>, PackagingError> {
        let resolved = std::fs::canonicalize(&self.path).map_err(|source| {
            self.refuse(ExtraProblem::Io {
                path: self.path.clone(),
                source,
            })
        })?;
        let meta = std::fs::metadata(&resolved).map_err(|source| {
            self.refuse(ExtraProblem::Io {
                path: resolved.clone(),
                source,
            })
        })?;
        if !meta.is_file() {
            let kind = if meta.is_dir() {
                "directory"
            } else {
                "special file"
            };
            return Err(self.refuse(ExtraProblem::NotRegularFile { resolved, kind }));
        }
        let bytes = std::fs::read(&resolved).map_err(|source| {
            self.refuse(ExtraProblem::Io {
                path: resolved.clone(),
                source,
            })
        })?;
        binary::check_platform_library(self.platform, &bytes, required)
            .map_err(|e| self.refuse(e.into()))?;
        Ok(bytes)
    }
}

/// What [`package`] does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Options {
    /// Release profile (else debug).
    pub release: bool,
    /// How the `linux64` library is built.
    pub toolchain: Toolchain,
    /// Libraries built elsewhere; each goes only into the FMU its `model` names.
    pub extra: Vec<ExtraBinary>,
    /// Where the `.fmu` files go (default `<target>/fmu`); the debug information goes to
    /// `<out>/debug/linux64/`.
    pub out_dir: Option<PathBuf>,
}

impl Default for Options {
    /// Release, portable (zig, glibc 2.17), no extra binaries, `<target>/fmu`.
    fn default() -> Self {
        Options {
            release: true,
            toolchain: Toolchain::default(),
            extra: Vec::new(),
            out_dir: None,
        }
    }
}

/// The archive members of one FMU, given its stripped Linux library: `modelDescription.xml`,
/// `binaries/linux64/<id>.so` (FMI 3.0: `binaries/x86_64-linux/`), the checked extra libraries
/// of this model and FMI version, and the
/// documentation (page and figures).
pub fn members(
    entry: &FmuEntry,
    linux_binary: &[u8],
    extra: &[ExtraBinary],
) -> Result<Vec<archive::Member>, PackagingError> {
    let def = (entry.definition)();
    let id = def.info.model_identifier;
    let description = model_description::ModelDescription::from_definition(def)?;
    let xml = match entry.fmi {
        Fmi::V2 => description.to_xml(),
        Fmi::V3 => description.to_xml_fmi3(),
    }
    .map_err(|source| PackagingError::Io {
        path: "modelDescription.xml".into(),
        source,
    })?;
    let linux_path = format!("binaries/{}/{id}.so", entry.fmi.linux_folder());
    let own = binary::read_shared_library(linux_binary).map_err(|source| {
        PackagingError::BuiltLibrary {
            path: linux_path.clone().into(),
            source,
        }
    })?;
    let required = binary::exports_with_prefix(&own, entry.fmi.prefix());
    if required.is_empty() {
        return Err(PackagingError::NoEntryPoints(linux_path.into()));
    }
    let documentation = match entry.documentation {
        Some(f) => f()?,
        None => docs::ModelDocumentation::default(),
    };
    let mut out = vec![
        archive::Member::file("modelDescription.xml", xml.into_bytes()),
        archive::Member::executable(linux_path, linux_binary.to_vec()),
        archive::Member::file(
            "documentation/index.html",
            docs::index_html(def, &documentation).into_bytes(),
        ),
    ];
    for f in documentation.files {
        out.push(archive::Member::file(
            format!("documentation/{}", f.name),
            f.bytes,
        ));
    }
    let mut seen = BTreeSet::new();
    // Libraries built elsewhere go into the FMU of their model and FMI version, checked
    // against the exports of that FMU's own library (fmi2... or fmi3...).
    for x in extra.iter().filter(|x| x.model == id && x.fmi == entry.fmi) {
        if !seen.insert(x.platform) {
            return Err(x.refuse(ExtraProblem::Duplicate));
        }
        let bytes = x.read_checked(&required)?;
        out.push(archive::Member::executable(
            format!(
                "binaries/{}/{id}.{}",
                x.platform.folder_for(x.fmi),
                x.platform.extension()
            ),
            bytes,
        ));
    }
    Ok(out)
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PackagingError + '_ {
    move |source| PackagingError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Build `entry`'s library, strip it (debug information to `<out>/debug/linux64/<id>.so.debug`,
/// the stripped copy beside it), write `<out>/<modelIdentifier>.fmu` and return its path.
/// With [`Toolchain::Zig`] the library is refused if it needs a newer glibc than asked for.
pub fn package(entry: &FmuEntry, options: &Options) -> Result<PathBuf, PackagingError> {
    let target_dir = build::target_dir()?;
    let base_dir = options
        .out_dir
        .clone()
        .unwrap_or_else(|| target_dir.join("fmu"));
    let out_dir = match entry.fmi {
        Fmi::V2 => base_dir,
        Fmi::V3 => base_dir.join("fmi3"),
    };
    let id = (entry.definition)().info.model_identifier;
    let built = build::build(entry, options.release, options.toolchain, &target_dir)?;
    let debug_dir = out_dir.join("debug").join("linux64");
    let stripped = debug_dir.join(format!("{id}.so"));
    let debug = debug_dir.join(format!("{id}.so.debug"));
    build::split_debug_info(&built, &stripped, &debug)?;
    let binary = std::fs::read(&stripped).map_err(io(&stripped))?;
    if let Toolchain::Zig { glibc } = options.toolchain {
        let deps =
            binary::elf_dependencies(&binary).map_err(|source| PackagingError::BuiltLibrary {
                path: stripped.clone(),
                source,
            })?;
        let limit = binary::GlibcVersion::parse(&format!("GLIBC_{glibc}"));
        if let (Some((needed, import)), Some(limit_v)) = (deps.max_glibc(), limit) {
            if needed > limit_v {
                return Err(PackagingError::GlibcTooNew {
                    path: stripped,
                    needed,
                    symbol: import.name.clone(),
                    limit: glibc,
                });
            }
        }
    }
    let members = members(entry, &binary, &options.extra)?;
    let bytes = archive::write(members)?;
    std::fs::create_dir_all(&out_dir).map_err(io(&out_dir))?;
    let path = out_dir.join(format!("{id}.fmu"));
    std::fs::write(&path, bytes).map_err(io(&path))?;
    Ok(path)
}

/// [`package`] every entry, after checking that each extra binary names one of them.
pub fn package_all(
    entries: &[FmuEntry],
    options: &Options,
) -> Result<Vec<PathBuf>, PackagingError> {
    let known: Vec<String> = entries
        .iter()
        .map(|e| (e.definition)().info.model_identifier.to_owned())
        .collect();
    for x in &options.extra {
        if !known.contains(&x.model) {
            return Err(x.refuse(ExtraProblem::UnknownModel {
                model: x.model.clone(),
                known: known.clone(),
            }));
        }
    }
    entries.iter().map(|e| package(e, options)).collect()
}

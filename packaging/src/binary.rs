//! Reading shared libraries: the FMI platform folders and the library format each holds, the
//! format, architectures and exported names of a library (ELF, PE/COFF, Mach-O and universal
//! Mach-O), and the dynamic dependencies of an ELF library (`DT_NEEDED`, imported symbols and
//! their GNU symbol versions).

use std::collections::BTreeSet;
use std::fmt;

use object::read::elf::{ElfFile, FileHeader};
use object::read::macho::{FatArch, MachOFatFile32, MachOFatFile64};
use object::{Architecture, BinaryFormat, FileKind, ImportFlags, Object, ObjectKind};

/// An FMI platform folder under `binaries/`.
///
/// The first five are the platform names of the FMI 2.0 standard (section 2.1 of the
/// specification; `darwin32` is left out: no 32-bit macOS runs today). `aarch64-linux` and
/// `aarch64-darwin` are the FMI 3.0 platform tuples for 64-bit Arm, which FMI 2.0 does not name;
/// see `docs/RELEASE.md` for what importers do with them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Platform {
    /// `win32`: 32-bit x86 Windows DLL.
    Win32,
    /// `win64`: x86_64 Windows DLL.
    Win64,
    /// `linux32`: 32-bit x86 Linux shared object.
    Linux32,
    /// `linux64`: x86_64 Linux shared object.
    Linux64,
    /// `darwin64`: 64-bit macOS dylib (x86_64, arm64, or a universal binary of the two).
    Darwin64,
    /// `aarch64-linux`: 64-bit Arm Linux shared object.
    Aarch64Linux,
    /// `aarch64-darwin`: arm64 macOS dylib.
    Aarch64Darwin,
}

impl Platform {
    /// Every platform this tool can package, in folder-name order of the FMI standard.
    pub const ALL: [Platform; 7] = [
        Platform::Win32,
        Platform::Win64,
        Platform::Linux32,
        Platform::Linux64,
        Platform::Darwin64,
        Platform::Aarch64Linux,
        Platform::Aarch64Darwin,
    ];

    /// The folder name under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Win32 => "win32",
            Platform::Win64 => "win64",
            Platform::Linux32 => "linux32",
            Platform::Linux64 => "linux64",
            Platform::Darwin64 => "darwin64",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::Aarch64Darwin => "aarch64-darwin",
        }
    }

    /// The file extension of the model's library there (`dll`, `so`, `dylib`).
    pub fn extension(self) -> &'static str {
        match self.format() {
            BinaryFormat::Pe => "dll",
            BinaryFormat::MachO => "dylib",
            _ => "so",
        }
    }

    /// The object-file format a library of this platform has.
    pub fn format(self) -> BinaryFormat {
        match self {
            Platform::Win32 | Platform::Win64 => BinaryFormat::Pe,
            Platform::Linux32 | Platform::Linux64 | Platform::Aarch64Linux => BinaryFormat::Elf,
            Platform::Darwin64 | Platform::Aarch64Darwin => BinaryFormat::MachO,
        }
    }

    /// The architectures a library of this platform may contain (a universal Mach-O library
    /// may hold several, each of them in this list).
    pub fn architectures(self) -> &'static [Architecture] {
        match self {
            Platform::Win32 | Platform::Linux32 => &[Architecture::I386],
            Platform::Win64 | Platform::Linux64 => &[Architecture::X86_64],
            Platform::Darwin64 => &[Architecture::X86_64, Architecture::Aarch64],
            Platform::Aarch64Linux | Platform::Aarch64Darwin => &[Architecture::Aarch64],
        }
    }

    /// The folder names, comma separated (for messages).
    pub fn names() -> String {
        Platform::ALL.map(Platform::folder).join(", ")
    }

    /// The folder under `binaries/` in an FMI 3.0 FMU: the platform tuple of the FMI 3.0
    /// standard (section 2.5.1.4), `<arch>-<sys>`.
    pub fn fmi3_folder(self) -> &'static str {
        match self {
            Platform::Win32 => "x86-windows",
            Platform::Win64 => "x86_64-windows",
            Platform::Linux32 => "x86-linux",
            Platform::Linux64 => "x86_64-linux",
            Platform::Darwin64 => "x86_64-darwin",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::Aarch64Darwin => "aarch64-darwin",
        }
    }

    /// The FMI 3.0 platform tuples, comma separated (for messages).
    pub fn fmi3_names() -> String {
        Platform::ALL.map(Platform::fmi3_folder).join(", ")
    }

    /// The platform of an FMI 3.0 platform tuple.
    pub fn from_fmi3_folder(s: &str) -> Result<Platform, String> {
        Platform::ALL
            .into_iter()
            .find(|p| p.fmi3_folder() == s)
            .ok_or_else(|| {
                format!(
                    "unknown FMI 3.0 platform tuple {s:?} (known: {})",
                    Platform::fmi3_names()
                )
            })
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.folder())
    }
}

impl std::str::FromStr for Platform {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Platform::ALL
            .into_iter()
            .find(|p| p.folder() == s)
            .ok_or_else(|| format!("unknown platform {s:?} (known: {})", Platform::names()))
    }
}

/// Why a file could not be read as a shared library.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LibraryError {
    /// Not an object file of a known kind (text, an archive, ...).
    #[error("not a shared library: {0}")]
    NotObject(String),
    /// An object file, but no shared library (an executable, an object file, ...).
    #[error("{format} file of kind {kind}, not a shared library")]
    NotShared {
        /// The format found.
        format: String,
        /// What it is instead.
        kind: String,
    },
    /// The object-file parser failed.
    #[error("malformed {format} file: {reason}")]
    Malformed {
        /// The format the header claims.
        format: String,
        /// The parser's message.
        reason: String,
    },
}

/// A shared library as far as packaging cares: format, architectures, exported names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SharedLibrary {
    /// ELF, PE or Mach-O.
    pub format: BinaryFormat,
    /// One architecture, or those of every slice of a universal Mach-O library.
    pub architectures: Vec<Architecture>,
    /// Names exported by every slice (Mach-O's leading `_` removed).
    pub exports: BTreeSet<String>,
}

fn format_name(f: BinaryFormat) -> &'static str {
    match f {
        BinaryFormat::Elf => "ELF",
        BinaryFormat::Pe => "PE/COFF",
        BinaryFormat::MachO => "Mach-O",
        BinaryFormat::Coff => "COFF",
        _ => "object",
    }
}

/// A readable name of an architecture (`x86_64`, `aarch64`, `i386`, ...).
pub fn architecture_name(a: Architecture) -> String {
    match a {
        Architecture::X86_64 => "x86_64".into(),
        Architecture::Aarch64 => "aarch64".into(),
        Architecture::I386 => "i386".into(),
        other => format!("{other:?}").to_lowercase(),
    }
}

fn malformed(format: &str, e: object::Error) -> LibraryError {
    LibraryError::Malformed {
        format: format.into(),
        reason: e.to_string(),
    }
}

/// One (thin) object file: its format, architecture and exports, if it is a shared library.
fn read_thin(bytes: &[u8]) -> Result<SharedLibrary, LibraryError> {
    let file = object::File::parse(bytes).map_err(|e| malformed("object", e))?;
    let format = format_name(file.format());
    if file.kind() != ObjectKind::Dynamic {
        return Err(LibraryError::NotShared {
            format: format.into(),
            kind: format!("{:?}", file.kind()).to_lowercase(),
        });
    }
    if file.format() == BinaryFormat::Elf && elf_is_pie(bytes)? {
        return Err(LibraryError::NotShared {
            format: format.into(),
            kind: "position-independent executable".into(),
        });
    }
    let strip_underscore = file.format() == BinaryFormat::MachO;
    let mut exports = BTreeSet::new();
    for e in file.exports().map_err(|e| malformed(format, e))? {
        let e = e.map_err(|e| malformed(format, e))?;
        if let object::NameOrOrdinal::Name(name) = e.name() {
            let name = String::from_utf8_lossy(name);
            let name = match (strip_underscore, name.strip_prefix('_')) {
                (true, Some(n)) => n.to_owned(),
                _ => name.into_owned(),
            };
            exports.insert(name);
        }
    }
    Ok(SharedLibrary {
        format: file.format(),
        architectures: vec![file.architecture()],
        exports,
    })
}

/// Whether an ELF file's `DT_FLAGS_1` has `DF_1_PIE`: an executable, though of type `ET_DYN`.
fn elf_is_pie(bytes: &[u8]) -> Result<bool, LibraryError> {
    fn pie<Elf: FileHeader>(bytes: &[u8]) -> object::Result<bool> {
        let file = ElfFile::<Elf>::parse(bytes)?;
        let endian = file.endian();
        let dynamic = file.elf_section_table().dynamic_table(endian, bytes)?;
        Ok(dynamic
            .iter()
            .any(|d| d.tag == object::elf::DT_FLAGS_1 && d.val & object::elf::DF_1_PIE.0 != 0))
    }
    match FileKind::parse(bytes) {
        Ok(FileKind::Elf64) => pie::<object::elf::FileHeader64<object::Endianness>>(bytes),
        Ok(FileKind::Elf32) => pie::<object::elf::FileHeader32<object::Endianness>>(bytes),
        _ => Ok(false),
    }
    .map_err(|e| malformed("ELF", e))
}

/// Each slice of a universal Mach-O file, read as a thin library; exports kept where every slice
/// has them.
fn read_fat<F: FatArch>(bytes: &[u8], arches: &[F]) -> Result<SharedLibrary, LibraryError> {
    let mut architectures = Vec::new();
    let mut exports: Option<BTreeSet<String>> = None;
    for arch in arches {
        let slice = arch
            .data(bytes)
            .map_err(|e| malformed("universal Mach-O", e))?;
        let thin = read_thin(slice)?;
        if thin.format != BinaryFormat::MachO {
            return Err(LibraryError::Malformed {
                format: "universal Mach-O".into(),
                reason: format!("a slice is a {} file", format_name(thin.format)),
            });
        }
        architectures.extend(thin.architectures);
        exports = Some(match exports {
            None => thin.exports,
            Some(e) => e.intersection(&thin.exports).cloned().collect(),
        });
    }
    if architectures.is_empty() {
        return Err(LibraryError::Malformed {
            format: "universal Mach-O".into(),
            reason: "no slice".into(),
        });
    }
    Ok(SharedLibrary {
        format: BinaryFormat::MachO,
        architectures,
        exports: exports.unwrap_or_default(),
    })
}

/// Read `bytes` as a shared library (ELF `ET_DYN`, PE with `IMAGE_FILE_DLL`, Mach-O
/// `MH_DYLIB`, or a universal Mach-O file of such dylibs).
pub fn read_shared_library(bytes: &[u8]) -> Result<SharedLibrary, LibraryError> {
    let kind = FileKind::parse(bytes).map_err(|_| {
        let head: String = bytes
            .iter()
            .take(8)
            .map(|b| format!("{b:02x}"))
            .collect::<Vec<_>>()
            .join(" ");
        LibraryError::NotObject(format!(
            "{} bytes, no ELF, PE or Mach-O header (starts with {head})",
            bytes.len()
        ))
    })?;
    match kind {
        FileKind::Elf32 | FileKind::Elf64 | FileKind::Pe32 | FileKind::Pe64 => read_thin(bytes),
        FileKind::MachO32 | FileKind::MachO64 => read_thin(bytes),
        FileKind::MachOFat32 => {
            let fat = MachOFatFile32::parse(bytes).map_err(|e| malformed("universal Mach-O", e))?;
            read_fat(bytes, fat.arches())
        }
        FileKind::MachOFat64 => {
            let fat = MachOFatFile64::parse(bytes).map_err(|e| malformed("universal Mach-O", e))?;
            read_fat(bytes, fat.arches())
        }
        other => Err(LibraryError::NotObject(format!(
            "a {other:?} file, not a shared library"
        ))),
    }
}

/// Why a library does not fit a platform folder.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlatformMismatch {
    /// The file is no shared library.
    #[error(transparent)]
    Unreadable(#[from] LibraryError),
    /// Wrong object-file format.
    #[error("it is a {found} library, {platform} needs {expected}")]
    Format {
        /// The platform folder.
        platform: Platform,
        /// Format found.
        found: &'static str,
        /// Format the platform needs.
        expected: &'static str,
    },
    /// Wrong architecture.
    #[error("it is built for {found}, {platform} needs {expected}")]
    Architecture {
        /// The platform folder.
        platform: Platform,
        /// Architectures found (comma separated).
        found: String,
        /// Architectures accepted (comma separated).
        expected: String,
    },
    /// Entry points the model's own Linux library exports and this one does not.
    #[error("it does not export {} of the model's FMI functions: {}", missing.len(), missing.join(", "))]
    MissingExports {
        /// The missing names.
        missing: Vec<String>,
    },
}

/// Check that `bytes` is a shared library of `platform`'s format and architecture exporting
/// every name in `required`.
pub fn check_platform_library(
    platform: Platform,
    bytes: &[u8],
    required: &BTreeSet<String>,
) -> Result<SharedLibrary, PlatformMismatch> {
    let lib = read_shared_library(bytes)?;
    if lib.format != platform.format() {
        return Err(PlatformMismatch::Format {
            platform,
            found: format_name(lib.format),
            expected: format_name(platform.format()),
        });
    }
    let accepted = platform.architectures();
    if !lib.architectures.iter().all(|a| accepted.contains(a)) {
        let join = |a: &[Architecture]| {
            a.iter()
                .map(|&a| architecture_name(a))
                .collect::<Vec<_>>()
                .join(", ")
        };
        return Err(PlatformMismatch::Architecture {
            platform,
            found: join(&lib.architectures),
            expected: join(accepted),
        });
    }
    let missing: Vec<String> = required.difference(&lib.exports).cloned().collect();
    if !missing.is_empty() {
        return Err(PlatformMismatch::MissingExports { missing });
    }
    Ok(lib)
}

/// The FMI 2.0 functions (`fmi2...`) a library exports.
pub fn fmi2_exports(lib: &SharedLibrary) -> BTreeSet<String> {
    exports_with_prefix(lib, "fmi2")
}

/// The functions of a library whose names start with `prefix` (`fmi2`, `fmi3`).
pub fn exports_with_prefix(lib: &SharedLibrary, prefix: &str) -> BTreeSet<String> {
    lib.exports
        .iter()
        .filter(|n| n.starts_with(prefix))
        .cloned()
        .collect()
}

/// A GNU symbol version of the C library, `GLIBC_major.minor[.patch]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct GlibcVersion(pub u32, pub u32, pub u32);

impl GlibcVersion {
    /// Parses `GLIBC_2.17`, `GLIBC_2.2.5`; `None` for other version names (`GLIBC_PRIVATE`,
    /// `GCC_3.0`, ...).
    pub fn parse(version: &str) -> Option<GlibcVersion> {
        let rest = version.strip_prefix("GLIBC_")?;
        let mut parts = rest.split('.').map(|p| p.parse::<u32>().ok());
        let major = parts.next()??;
        let minor = parts.next()??;
        let patch = parts.next().unwrap_or(Some(0))?;
        if parts.next().is_some() {
            return None;
        }
        Some(GlibcVersion(major, minor, patch))
    }
}

impl fmt::Display for GlibcVersion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.2 == 0 {
            write!(f, "{}.{}", self.0, self.1)
        } else {
            write!(f, "{}.{}.{}", self.0, self.1, self.2)
        }
    }
}

/// One undefined dynamic symbol of an ELF library.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct ElfImport {
    /// Symbol name.
    pub name: String,
    /// The GNU version it requires (`GLIBC_2.14`), if versioned.
    pub version: Option<String>,
    /// The library that version belongs to (`vn_file` of `.gnu.version_r`, e.g. `libc.so.6`).
    pub library: Option<String>,
    /// A weak reference (the library runs without it).
    pub weak: bool,
}

/// The dynamic dependencies of an ELF library.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ElfDependencies {
    /// `DT_NEEDED` entries, in order.
    pub needed: Vec<String>,
    /// Undefined dynamic symbols, sorted by name.
    pub imports: Vec<ElfImport>,
}

impl ElfDependencies {
    /// The highest `GLIBC_x.y` version any import requires, with the symbol that requires it.
    pub fn max_glibc(&self) -> Option<(GlibcVersion, &ElfImport)> {
        self.imports
            .iter()
            .filter_map(|i| Some((GlibcVersion::parse(i.version.as_deref()?)?, i)))
            .max_by_key(|(v, _)| *v)
    }
}

/// `DT_NEEDED` and the undefined dynamic symbols (with versions) of an ELF file.
pub fn elf_dependencies(bytes: &[u8]) -> Result<ElfDependencies, LibraryError> {
    let file = object::File::parse(bytes).map_err(|e| malformed("object", e))?;
    if file.format() != BinaryFormat::Elf {
        return Err(LibraryError::NotShared {
            format: format_name(file.format()).into(),
            kind: "non-ELF".into(),
        });
    }
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    let mut needed = Vec::new();
    for l in file.import_libraries().map_err(|e| malformed("ELF", e))? {
        needed.push(text(l.map_err(|e| malformed("ELF", e))?.name()));
    }
    let mut imports = Vec::new();
    for i in file.imports().map_err(|e| malformed("ELF", e))? {
        let i = i.map_err(|e| malformed("ELF", e))?;
        let object::NameOrOrdinal::Name(name) = i.name() else {
            continue;
        };
        let version = match i.flags() {
            ImportFlags::Elf { version, .. } => version.map(text),
            _ => None,
        };
        imports.push(ElfImport {
            name: text(name),
            version,
            library: (!i.library().is_empty()).then(|| text(i.library())),
            weak: i.is_weak(),
        });
    }
    imports.sort();
    Ok(ElfDependencies { needed, imports })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn platform_names_round_trip_and_unknown_names_are_refused() {
        for p in Platform::ALL {
            assert_eq!(p.folder().parse::<Platform>(), Ok(p));
        }
        let e = "amiga".parse::<Platform>().unwrap_err();
        assert!(e.contains("amiga") && e.contains("win64"), "{e}");
        for p in Platform::ALL {
            assert_eq!(Platform::from_fmi3_folder(p.fmi3_folder()), Ok(p));
        }
        assert!(Platform::from_fmi3_folder("win64").is_err());
        assert_eq!(Platform::Win64.extension(), "dll");
        assert_eq!(Platform::Darwin64.extension(), "dylib");
        assert_eq!(Platform::Aarch64Linux.extension(), "so");
    }

    #[test]
    fn glibc_versions_parse_and_order() {
        assert_eq!(
            GlibcVersion::parse("GLIBC_2.2.5"),
            Some(GlibcVersion(2, 2, 5))
        );
        assert_eq!(
            GlibcVersion::parse("GLIBC_2.17"),
            Some(GlibcVersion(2, 17, 0))
        );
        assert_eq!(GlibcVersion::parse("GLIBC_PRIVATE"), None);
        assert_eq!(GlibcVersion::parse("GCC_3.0"), None);
        assert_eq!(GlibcVersion::parse("GLIBC_2.1.2.3"), None);
        assert!(GlibcVersion(2, 14, 0) < GlibcVersion(2, 17, 0));
        assert!(GlibcVersion(2, 2, 5) < GlibcVersion(2, 3, 0));
        assert!(GlibcVersion(2, 34, 0) > GlibcVersion(2, 17, 0));
        assert_eq!(GlibcVersion(2, 2, 5).to_string(), "2.2.5");
        assert_eq!(GlibcVersion(2, 17, 0).to_string(), "2.17");
    }

    #[test]
    fn text_is_not_a_library() {
        let e = read_shared_library(b"#!/bin/sh\necho not a library\n").unwrap_err();
        assert!(matches!(e, LibraryError::NotObject(_)), "{e}");
        assert!(e.to_string().contains("23 21 2f 62"), "{e}");
    }

    #[test]
    fn an_executable_is_not_a_library() {
        // This test executable is an ELF file: a position-independent one (ET_DYN with
        // DF_1_PIE) on current toolchains, ET_EXEC otherwise; neither is a shared library.
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        match read_shared_library(&exe) {
            Err(LibraryError::NotShared { format, kind }) => {
                assert_eq!(format, "ELF");
                assert!(kind.contains("executable"), "{kind}");
            }
            other => panic!("{other:?}"),
        }
    }
}

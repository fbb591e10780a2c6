//! `--extra-binary MODEL:PLATFORM=PATH`: the merge path with stand-in libraries of the right
//! formats, built here with `zig cc` (the pinned `ziglang` package of the venv) from a C file
//! that defines, as stubs, every fmi2 function the model's own Linux library exports; and the
//! refusals: text, a symlink to text, a directory, a dangling symlink, an ELF library without the
//! exports, the wrong architecture, a PE file for darwin64, a missing function, an unknown model,
//! a platform given twice, and malformed options; and, on the two real FMUs, that each library
//! goes only into the FMU it names. `--extra-binary-fmi3`: stand-ins of the fmi3 functions go
//! into the FMI 3.0 FMU under the FMI 3.0 platform tuples, and an fmi2 library is refused there.

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use packaging::{binary, fmus, package_all, ExtraBinary, Options, PackagingError};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("packaging-extra-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `zig` as a command: `$PACKAGING_ZIG` (the Makefile sets it to the venv's `python-zig`), else
/// `python3 -m ziglang` of the workspace's `.venv` (`make venv` installs the pinned ziglang).
fn zig() -> Command {
    if let Some(z) = std::env::var_os("PACKAGING_ZIG") {
        return Command::new(z);
    }
    let python = Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python3");
    assert!(
        python.is_file(),
        "{} is missing: run `make venv` (it installs the pinned ziglang) or set PACKAGING_ZIG",
        python.display()
    );
    let mut c = Command::new(python);
    c.args(["-m", "ziglang"]);
    c
}

/// The fmi2 functions the Decay example's own Linux library exports (packaged once).
fn required() -> &'static BTreeSet<String> {
    static R: OnceLock<BTreeSet<String>> = OnceLock::new();
    R.get_or_init(|| {
        let out = scratch("own");
        let fmu = package_all(
            &[fmus::EXAMPLE],
            &Options {
                out_dir: Some(out),
                ..Options::default()
            },
        )
        .unwrap()
        .remove(0);
        let so = member(&fmu, "binaries/linux64/Decay.so").unwrap();
        let names = binary::fmi2_exports(&binary::read_shared_library(&so).unwrap());
        assert!(names.len() >= 20, "{names:?}");
        names
    })
}

/// A C file defining `names` as exported stubs (and, for Windows, the DLL entry point the C
/// runtime would provide: the stand-ins are linked without any C library, which keeps a cold
/// zig cache from building one per target).
fn stub_source(names: &BTreeSet<String>) -> String {
    let mut c = String::from(
        "#if defined(_WIN32)\n#define EXPORT __declspec(dllexport)\n\
         int DllMainCRTStartup(void *h, unsigned reason, void *reserved) { return 1; }\n\
         #else\n#define EXPORT __attribute__((visibility(\"default\")))\n#endif\n",
    );
    for n in names {
        c.push_str(&format!("EXPORT int {n}(void) {{ return 0; }}\n"));
    }
    c
}

/// Compile `source` as a shared library for zig's `target` into `dir/file`, without a C library.
fn zig_shared(dir: &Path, target: &str, source: &str, file: &str) -> PathBuf {
    let c = dir.join(format!("{file}.c"));
    std::fs::write(&c, source).unwrap();
    let out = dir.join(file);
    let result = zig()
        .args(["cc", "-target", target, "-shared", "-nostdlib", "-O1", "-o"])
        .arg(&out)
        .arg(&c)
        .output()
        .unwrap();
    assert!(
        result.status.success(),
        "zig cc -target {target}: {}",
        String::from_utf8_lossy(&result.stderr)
    );
    out
}

/// The stand-ins, built once: full exports for win64, darwin64 (x86_64), aarch64-darwin,
/// aarch64-linux; x86_64 and aarch64 ELF libraries with no fmi2 export; a win64 DLL lacking
/// `fmi2DoStep`.
struct StandIns {
    dir: PathBuf,
    win64: PathBuf,
    darwin64: PathBuf,
    aarch64_darwin: PathBuf,
    aarch64_linux: PathBuf,
    elf_without_exports: PathBuf,
    aarch64_elf_without_exports: PathBuf,
    win64_without_do_step: PathBuf,
}

fn stand_ins() -> &'static StandIns {
    static S: OnceLock<StandIns> = OnceLock::new();
    S.get_or_init(|| {
        let dir = scratch("stand-ins");
        let all = stub_source(required());
        let mut fewer = required().clone();
        fewer.remove("fmi2DoStep");
        StandIns {
            win64: zig_shared(&dir, "x86_64-windows-gnu", &all, "stub.dll"),
            darwin64: zig_shared(&dir, "x86_64-macos", &all, "stub.dylib"),
            aarch64_darwin: zig_shared(&dir, "aarch64-macos", &all, "stub-arm.dylib"),
            aarch64_linux: zig_shared(&dir, "aarch64-linux-gnu", &all, "stub-arm.so"),
            elf_without_exports: zig_shared(
                &dir,
                "x86_64-linux-gnu",
                "int unrelated(void) { return 1; }\n",
                "unrelated.so",
            ),
            aarch64_elf_without_exports: zig_shared(
                &dir,
                "aarch64-linux-gnu",
                "int unrelated(void) { return 1; }\n",
                "unrelated-arm.so",
            ),
            win64_without_do_step: zig_shared(
                &dir,
                "x86_64-windows-gnu",
                &stub_source(&fewer),
                "fewer.dll",
            ),
            dir,
        }
    })
}

fn member(fmu: &Path, name: &str) -> Option<Vec<u8>> {
    let mut z = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut e = z.by_name(name).ok()?;
    let mut bytes = Vec::new();
    e.read_to_end(&mut bytes).unwrap();
    Some(bytes)
}

fn extra(model: &str, platform: &str, path: &Path) -> ExtraBinary {
    format!("{model}:{platform}={}", path.display())
        .parse()
        .unwrap()
}

fn package_with(extra: Vec<ExtraBinary>, out: &str) -> Result<PathBuf, PackagingError> {
    required();
    package_all(
        &[fmus::EXAMPLE],
        &Options {
            extra,
            out_dir: Some(scratch(out)),
            ..Options::default()
        },
    )
    .map(|mut v| v.remove(0))
}

/// The refusal of `extra`, as text; it must name the option and the value given.
fn refusal(extra: ExtraBinary, out: &str) -> String {
    let given = format!(
        "--extra-binary {}:{}={}",
        extra.model,
        extra.platform,
        extra.path.display()
    );
    let e = package_with(vec![extra], out).unwrap_err().to_string();
    assert!(e.starts_with(&given), "{e}");
    e
}

#[test]
fn stand_ins_of_every_format_are_merged_under_their_platform() {
    let s = stand_ins();
    let link = s.dir.join("linked.dll");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&s.win64, &link).unwrap();
    let fmu = package_with(
        vec![
            extra("Decay", "win64", &link),
            extra("Decay", "darwin64", &s.darwin64),
            extra("Decay", "aarch64-darwin", &s.aarch64_darwin),
            extra("Decay", "aarch64-linux", &s.aarch64_linux),
        ],
        "merge",
    )
    .unwrap();
    for (name, file) in [
        ("binaries/win64/Decay.dll", &s.win64),
        ("binaries/darwin64/Decay.dylib", &s.darwin64),
        ("binaries/aarch64-darwin/Decay.dylib", &s.aarch64_darwin),
        ("binaries/aarch64-linux/Decay.so", &s.aarch64_linux),
    ] {
        assert_eq!(
            member(&fmu, name).as_ref(),
            Some(&std::fs::read(file).unwrap()),
            "{name}"
        );
    }
    assert!(member(&fmu, "binaries/linux64/Decay.so").is_some());
}

/// The two real FMUs' own stripped `linux64` libraries, read from the archives `make fmu` wrote.
fn packaged_linux_library(id: &str) -> Vec<u8> {
    let target = match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(d),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"),
    };
    let fmu = target.join("fmu").join(format!("{id}.fmu"));
    assert!(
        fmu.is_file(),
        "{} is missing: run `cargo run -p packaging --release` (make fmu) first",
        fmu.display()
    );
    member(&fmu, &format!("binaries/linux64/{id}.so")).unwrap()
}

/// With both FMUs being packaged, each extra library lands in the FMU its `MODEL` names and in
/// no other (ServoAxis once received the beam's library), checked against the real entries.
#[test]
fn each_extra_binary_goes_only_into_its_own_fmu() {
    let s = stand_ins();
    let extras = vec![
        extra("MovingCantileverBeam", "win64", &s.win64),
        extra("ServoAxis", "darwin64", &s.darwin64),
    ];
    let paths = |entry: &packaging::FmuEntry| -> Vec<String> {
        let id = (entry.definition)().info.model_identifier;
        packaging::members(entry, &packaged_linux_library(id), &extras)
            .unwrap()
            .into_iter()
            .map(|m| m.path)
            .filter(|p| p.starts_with("binaries/"))
            .collect()
    };
    assert_eq!(fmus::FMUS.len(), 2);
    assert_eq!(
        paths(&fmus::FMUS[0]),
        [
            "binaries/linux64/MovingCantileverBeam.so",
            "binaries/win64/MovingCantileverBeam.dll"
        ]
    );
    assert_eq!(
        paths(&fmus::FMUS[1]),
        [
            "binaries/linux64/ServoAxis.so",
            "binaries/darwin64/ServoAxis.dylib"
        ]
    );
}

#[test]
fn the_stand_ins_are_libraries_of_their_format_and_architecture() {
    let s = stand_ins();
    for (file, platform) in [
        (&s.win64, "win64"),
        (&s.darwin64, "darwin64"),
        (&s.aarch64_darwin, "aarch64-darwin"),
        (&s.aarch64_linux, "aarch64-linux"),
    ] {
        let lib = binary::check_platform_library(
            platform.parse().unwrap(),
            &std::fs::read(file).unwrap(),
            required(),
        )
        .unwrap();
        assert_eq!(&binary::fmi2_exports(&lib), required(), "{platform}");
    }
}

#[test]
fn a_text_file_is_refused() {
    let d = scratch("text");
    let t = d.join("notes.dll");
    std::fs::write(&t, "not a library\n").unwrap();
    let e = refusal(extra("Decay", "win64", &t), "text-out");
    assert!(e.contains("not a shared library"), "{e}");
}

#[test]
fn a_symlink_to_a_text_file_is_refused() {
    let d = scratch("link-text");
    let t = d.join("notes.txt");
    std::fs::write(&t, "not a library\n").unwrap();
    let link = d.join("Decay.dylib");
    std::os::unix::fs::symlink(&t, &link).unwrap();
    let e = refusal(extra("Decay", "darwin64", &link), "link-text-out");
    assert!(e.contains("not a shared library"), "{e}");
}

#[test]
fn a_directory_and_a_dangling_symlink_are_refused() {
    let d = scratch("dir");
    let sub = d.join("Decay.dll");
    std::fs::create_dir_all(&sub).unwrap();
    let e = refusal(extra("Decay", "win64", &sub), "dir-out");
    assert!(e.contains("is a directory, not a regular file"), "{e}");
    let dangling = d.join("gone.dll");
    std::os::unix::fs::symlink(d.join("nothing-here"), &dangling).unwrap();
    let e = refusal(extra("Decay", "win64", &dangling), "dangling-out");
    assert!(e.contains("cannot read"), "{e}");
}

#[test]
fn an_elf_library_without_the_exports_is_refused() {
    let s = stand_ins();
    let e = refusal(
        extra("Decay", "linux32", &s.elf_without_exports),
        "elf-arch",
    );
    assert!(
        e.contains("built for x86_64, linux32 needs i386"),
        "wrong architecture first: {e}"
    );
    let e = refusal(
        extra("Decay", "aarch64-linux", &s.elf_without_exports),
        "elf-arch2",
    );
    assert!(e.contains("aarch64-linux needs aarch64"), "{e}");
    // The right format and architecture but no fmi2 function: every missing name is listed.
    let e = refusal(
        extra("Decay", "aarch64-linux", &s.aarch64_elf_without_exports),
        "elf-none",
    );
    assert!(
        e.contains(&format!(
            "it does not export {} of the model's FMI functions",
            required().len()
        )),
        "{e}"
    );
    for name in required() {
        assert!(e.contains(name.as_str()), "{name} not listed: {e}");
    }
}

#[test]
fn a_library_missing_one_function_is_refused_naming_it() {
    let s = stand_ins();
    let e = refusal(extra("Decay", "win64", &s.win64_without_do_step), "fewer");
    assert!(
        e.ends_with("it does not export 1 of the model's FMI functions: fmi2DoStep"),
        "{e}"
    );
}

#[test]
fn a_pe_library_for_darwin64_is_refused() {
    let s = stand_ins();
    let e = refusal(extra("Decay", "darwin64", &s.win64), "pe-darwin");
    assert!(
        e.contains("it is a PE/COFF library, darwin64 needs Mach-O"),
        "{e}"
    );
    let e = refusal(extra("Decay", "win64", &s.darwin64), "macho-win");
    assert!(
        e.contains("it is a Mach-O library, win64 needs PE/COFF"),
        "{e}"
    );
    let e = refusal(extra("Decay", "aarch64-darwin", &s.darwin64), "x86-arm");
    assert!(
        e.contains("built for x86_64, aarch64-darwin needs aarch64"),
        "{e}"
    );
}

#[test]
fn an_unknown_model_and_a_platform_given_twice_are_refused() {
    let s = stand_ins();
    let e = refusal(extra("ServoAxis", "win64", &s.win64), "unknown");
    assert!(
        e.contains("no FMU with modelIdentifier \"ServoAxis\" is being packaged (known: Decay)"),
        "{e}"
    );
    let e = package_with(
        vec![
            extra("Decay", "win64", &s.win64),
            extra("Decay", "win64", &s.win64),
        ],
        "twice",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.ends_with("given twice for this model and platform"),
        "{e}"
    );
}

#[test]
fn malformed_options_are_refused_naming_the_option() {
    for (spec, why) in [
        ("win64=x.dll", "no MODEL:"),
        ("Decay:win64", "no '='"),
        ("Decay:win64=", "empty path"),
        (":win64=x.dll", "empty model identifier"),
        ("Decay:amiga=x.so", "unknown platform \"amiga\""),
        (
            "Decay:linux64=x.so",
            "linux64 is the platform this tool builds",
        ),
    ] {
        let e = spec.parse::<ExtraBinary>().unwrap_err().to_string();
        assert!(e.starts_with(&format!("--extra-binary {spec:?}: ")), "{e}");
        assert!(e.contains(why), "{spec}: {e}");
        assert!(e.contains("expected MODEL:PLATFORM=PATH"), "{e}");
    }
    let ok: ExtraBinary = "MovingCantileverBeam:win64=path/to.dll".parse().unwrap();
    assert_eq!(ok.model, "MovingCantileverBeam");
    assert_eq!(ok.platform, binary::Platform::Win64);
    assert_eq!(ok.path, PathBuf::from("path/to.dll"));
}

/// The FMI 3.0 FMUs' own stripped `x86_64-linux` library, read from the archive `make fmu`
/// wrote.
fn packaged_fmi3_library(id: &str) -> Vec<u8> {
    let lib = packaged_linux_library(id);
    let target = match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(d),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"),
    };
    let fmu = target.join("fmu").join("fmi3").join(format!("{id}.fmu"));
    let own = member(&fmu, &format!("binaries/x86_64-linux/{id}.so")).unwrap();
    assert_ne!(own, lib, "the FMI 3.0 library is its own");
    own
}

/// `--extra-binary-fmi3`: stand-ins exporting every fmi3 function of the FMI 3.0 beam's own
/// library go into its FMI 3.0 FMU under the FMI 3.0 platform tuples and into no FMI 2.0 FMU;
/// an FMI 2.0 library offered for FMI 3.0 is refused listing the missing fmi3 functions, and
/// the option's spellings are those of FMI 3.0.
#[test]
fn fmi3_extra_binaries_go_into_the_fmi3_fmu_under_the_platform_tuple() {
    let id = "MovingCantileverBeam";
    let own = packaged_fmi3_library(id);
    let required3 =
        binary::exports_with_prefix(&binary::read_shared_library(&own).unwrap(), "fmi3");
    assert_eq!(required3.len(), 75);
    let dir = scratch("fmi3-stand-ins");
    let src = stub_source(&required3);
    let win = zig_shared(&dir, "x86_64-windows-gnu", &src, "stub3.dll");
    let arm = zig_shared(&dir, "aarch64-linux-gnu", &src, "stub3-arm.so");
    let fmi3 = |platform: &str, path: &Path| {
        ExtraBinary::parse_fmi3(&format!("{id}:{platform}={}", path.display())).unwrap()
    };
    let extras = vec![fmi3("x86_64-windows", &win), fmi3("aarch64-linux", &arm)];
    let entry = &fmus::FMUS_FMI3[0];
    assert_eq!((entry.definition)().info.model_identifier, id);
    let members = packaging::members(entry, &own, &extras).unwrap();
    let binaries: Vec<(&str, &Vec<u8>)> = members
        .iter()
        .filter(|m| m.path.starts_with("binaries/"))
        .map(|m| (m.path.as_str(), &m.bytes))
        .collect();
    let (w, a) = (std::fs::read(&win).unwrap(), std::fs::read(&arm).unwrap());
    assert_eq!(
        binaries,
        [
            ("binaries/x86_64-linux/MovingCantileverBeam.so", &own),
            ("binaries/x86_64-windows/MovingCantileverBeam.dll", &w),
            ("binaries/aarch64-linux/MovingCantileverBeam.so", &a),
        ]
    );
    // Not into the FMI 2.0 FMU of the same model.
    let two: Vec<String> = packaging::members(&fmus::FMUS[0], &packaged_linux_library(id), &extras)
        .unwrap()
        .into_iter()
        .map(|m| m.path)
        .filter(|p| p.starts_with("binaries/"))
        .collect();
    assert_eq!(two, ["binaries/linux64/MovingCantileverBeam.so"]);
    // An FMI 2.0 library (fmi2 stubs) offered as an FMI 3.0 one: every fmi3 function missing.
    let e = packaging::members(entry, &own, &[fmi3("x86_64-windows", &stand_ins().win64)])
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!(
            "--extra-binary-fmi3 {id}:x86_64-windows={}: ",
            stand_ins().win64.display()
        )),
        "{e}"
    );
    assert!(
        e.contains("it does not export 75 of the model's FMI functions"),
        "{e}"
    );
    // Spellings: FMI 3.0 tuples only, x86_64-linux is built here.
    for (spec, why) in [
        ("M:win64=x.dll", "unknown FMI 3.0 platform tuple \"win64\""),
        (
            "M:x86_64-linux=x.so",
            "x86_64-linux is the platform this tool builds",
        ),
    ] {
        let e = ExtraBinary::parse_fmi3(spec).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!("--extra-binary-fmi3 {spec:?}: ")),
            "{e}"
        );
        assert!(
            e.contains(why) && e.contains("x86_64-windows"),
            "{spec}: {e}"
        );
    }
    assert!(
        "M:x86_64-windows=x.dll".parse::<ExtraBinary>().is_err(),
        "an FMI 3.0 tuple is no FMI 2.0 folder"
    );
}

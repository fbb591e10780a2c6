//! Running cargo: the target directory and the release cdylib.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::fmus::{BuildTarget, FmuEntry};
use crate::PackagingError;

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned())
}

/// The target directory: `CARGO_TARGET_DIR` when set, else `cargo metadata`'s
/// `target_directory`.
pub fn target_dir() -> Result<PathBuf, PackagingError> {
    if let Some(d) = std::env::var_os("CARGO_TARGET_DIR") {
        let d = PathBuf::from(d);
        return Ok(if d.is_absolute() {
            d
        } else {
            std::env::current_dir()
                .map_err(|source| PackagingError::Io {
                    path: ".".into(),
                    source,
                })?
                .join(d)
        });
    }
    let command = format!("{} metadata --format-version 1 --no-deps", cargo());
    let out = Command::new(cargo())
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .output()
        .map_err(|e| PackagingError::Cargo {
            command: command.clone(),
            reason: e.to_string(),
        })?;
    if !out.status.success() {
        return Err(PackagingError::Cargo {
            command,
            reason: String::from_utf8_lossy(&out.stderr).into_owned(),
        });
    }
    let json = String::from_utf8_lossy(&out.stdout);
    json_string_field(&json, "target_directory")
        .map(PathBuf::from)
        .ok_or(PackagingError::Cargo {
            command,
            reason: "no target_directory in its output".into(),
        })
}

/// The string value of the first `"key":"..."` in `json` (JSON escapes `\\` and `\"` decoded).
pub fn json_string_field(json: &str, key: &str) -> Option<String> {
    let pat = format!("\"{key}\":\"");
    let start = json.find(&pat)? + pat.len();
    let mut out = String::new();
    let mut chars = json[start..].chars();
    while let Some(c) = chars.next() {
        match c {
            '"' => return Some(out),
            '\\' => out.push(chars.next()?),
            c => out.push(c),
        }
    }
    None
}

/// Build the cdylib of `entry` and return its path.
pub fn build(
    entry: &FmuEntry,
    release: bool,
    target_dir: &Path,
) -> Result<PathBuf, PackagingError> {
    let mut args = vec!["build", "-p", entry.package];
    if release {
        args.push("--release");
    }
    let profile = if release { "release" } else { "debug" };
    let path = match entry.target {
        BuildTarget::Lib { lib_name } => {
            args.push("--lib");
            target_dir.join(profile).join(format!("lib{lib_name}.so"))
        }
        BuildTarget::Example { name } => {
            args.extend(["--example", name]);
            target_dir
                .join(profile)
                .join("examples")
                .join(format!("lib{name}.so"))
        }
    };
    let command = format!("{} {}", cargo(), args.join(" "));
    let status = Command::new(cargo())
        .args(&args)
        .env("CARGO_TARGET_DIR", target_dir)
        .status()
        .map_err(|e| PackagingError::Cargo {
            command: command.clone(),
            reason: e.to_string(),
        })?;
    if !status.success() {
        return Err(PackagingError::Cargo {
            command,
            reason: format!("exit status {status}"),
        });
    }
    if !path.exists() {
        return Err(PackagingError::MissingBinary(path));
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::json_string_field;

    #[test]
    fn reads_the_target_directory_field() {
        let j = r#"{"packages":[],"target_directory":"/a/b \"c\"\\d","version":1}"#;
        assert_eq!(
            json_string_field(j, "target_directory").as_deref(),
            Some(r#"/a/b "c"\d"#)
        );
        assert_eq!(json_string_field(j, "workspace_root"), None);
        assert_eq!(
            json_string_field(r#"{"target_directory":"unterminated"#, "target_directory"),
            None
        );
    }
}

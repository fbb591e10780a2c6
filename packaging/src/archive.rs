//! The deterministic zip writer: entries sorted by path, a fixed timestamp (1980-01-01 00:00,
//! the zip epoch), fixed permissions (0644 files, 0755 binaries), Deflate.

use std::io::{Cursor, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::PackagingError;

/// One archive member.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Member {
    /// Path inside the archive (`/` separated).
    pub path: String,
    /// Content.
    pub bytes: Vec<u8>,
    /// Mode 0755 instead of 0644.
    pub executable: bool,
}

impl Member {
    /// A plain file (0644).
    pub fn file(path: impl Into<String>, bytes: Vec<u8>) -> Member {
        Member {
            path: path.into(),
            bytes,
            executable: false,
        }
    }

    /// A shared library (0755).
    pub fn executable(path: impl Into<String>, bytes: Vec<u8>) -> Member {
        Member {
            path: path.into(),
            bytes,
            executable: true,
        }
    }
}

/// The zip bytes of `members`, sorted by path.
pub fn write(mut members: Vec<Member>) -> Result<Vec<u8>, PackagingError> {
    members.sort_by(|a, b| a.path.cmp(&b.path));
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for m in &members {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(if m.executable { 0o755 } else { 0o644 });
        zip.start_file(m.path.as_str(), options)?;
        zip.write_all(&m.bytes)
            .map_err(|source| PackagingError::Io {
                path: m.path.clone().into(),
                source,
            })?;
    }
    Ok(zip.finish()?.into_inner())
}

//! The versioned envelope around a serialized FMU state.
//!
//! Layout (little endian): magic `b"RSFMI2ST"` (8 bytes), format version (u32), GUID length
//! (u32) and GUID bytes, body length (u64), body, SHA-256 of everything before it (32 bytes).
//! Opening checks, in order: minimum length, magic, version, total length, checksum, GUID; so a
//! truncated, bit-flipped, foreign-version or foreign-GUID blob is refused with its own error.

use sha2::{Digest, Sha256};

/// Magic at the start of every serialized state.
pub const MAGIC: [u8; 8] = *b"RSFMI2ST";
/// Format version written by this layer.
pub const FORMAT_VERSION: u32 = 3;
const CHECKSUM_LEN: usize = 32;
/// The shortest possible envelope (empty GUID, empty body).
pub const MIN_LEN: usize = 8 + 4 + 4 + 8 + CHECKSUM_LEN;

/// Why a serialized state was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EnvelopeError {
    /// Fewer bytes than the envelope's fixed part or than its lengths declare.
    #[error("serialized state truncated: {len} bytes, at least {needed} needed")]
    Truncated {
        /// Bytes given.
        len: usize,
        /// Bytes needed.
        needed: usize,
    },
    /// Not a state written by this layer.
    #[error("serialized state has no valid magic (not written by this FMU layer)")]
    BadMagic,
    /// Written by another format version.
    #[error("serialized state format version {found}, this FMU reads version {expected}")]
    Version {
        /// Version in the blob.
        found: u32,
        /// Version of this layer.
        expected: u32,
    },
    /// More bytes than the lengths declare.
    #[error("serialized state has {len} bytes, its header declares {declared}")]
    TrailingBytes {
        /// Bytes given.
        len: usize,
        /// Bytes declared.
        declared: usize,
    },
    /// The checksum does not match (corrupted).
    #[error("serialized state checksum mismatch (corrupted data)")]
    Checksum,
    /// The state belongs to another model or another version of this model's interface.
    #[error("serialized state belongs to GUID {found}, this FMU has GUID {expected}")]
    Guid {
        /// GUID in the blob.
        found: String,
        /// GUID of this FMU.
        expected: String,
    },
}

/// Wrap `body` for `guid`.
pub fn seal(guid: &str, body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(MIN_LEN + guid.len() + body.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(body);
    let sum: [u8; 32] = Sha256::digest(&out).into();
    out.extend_from_slice(&sum);
    out
}

fn read_u32(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[at..at + 4]);
    u32::from_le_bytes(a)
}

/// Check `bytes` and return the body, for an FMU whose GUID is `guid`.
pub fn open<'a>(guid: &str, bytes: &'a [u8]) -> Result<&'a [u8], EnvelopeError> {
    let len = bytes.len();
    if len < MIN_LEN {
        return Err(EnvelopeError::Truncated {
            len,
            needed: MIN_LEN,
        });
    }
    if bytes[..8] != MAGIC {
        return Err(EnvelopeError::BadMagic);
    }
    let version = read_u32(bytes, 8);
    if version != FORMAT_VERSION {
        return Err(EnvelopeError::Version {
            found: version,
            expected: FORMAT_VERSION,
        });
    }
    let guid_len = read_u32(bytes, 12) as usize;
    let body_len_at = 16usize.saturating_add(guid_len);
    let header_end = body_len_at.saturating_add(8);
    if len < header_end.saturating_add(CHECKSUM_LEN) {
        return Err(EnvelopeError::Truncated {
            len,
            needed: header_end.saturating_add(CHECKSUM_LEN),
        });
    }
    let mut b8 = [0u8; 8];
    b8.copy_from_slice(&bytes[body_len_at..header_end]);
    let body_len = usize::try_from(u64::from_le_bytes(b8)).unwrap_or(usize::MAX);
    let declared = header_end
        .saturating_add(body_len)
        .saturating_add(CHECKSUM_LEN);
    if len < declared {
        return Err(EnvelopeError::Truncated {
            len,
            needed: declared,
        });
    }
    if len > declared {
        return Err(EnvelopeError::TrailingBytes { len, declared });
    }
    let sum_at = declared - CHECKSUM_LEN;
    let sum: [u8; 32] = Sha256::digest(&bytes[..sum_at]).into();
    if sum[..] != bytes[sum_at..] {
        return Err(EnvelopeError::Checksum);
    }
    let found = &bytes[16..body_len_at];
    if found != guid.as_bytes() {
        return Err(EnvelopeError::Guid {
            found: String::from_utf8_lossy(found).into_owned(),
            expected: guid.to_owned(),
        });
    }
    Ok(&bytes[header_end..sum_at])
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: &str = "{00000000-1111-2222-3333-444444444444}";

    #[test]
    fn round_trip_returns_the_body() {
        let body = b"hello state".to_vec();
        let sealed = seal(G, &body);
        assert_eq!(open(G, &sealed).unwrap(), &body[..]);
    }

    #[test]
    fn every_truncation_is_refused() {
        let sealed = seal(G, b"0123456789");
        for n in 0..sealed.len() {
            assert!(
                matches!(open(G, &sealed[..n]), Err(EnvelopeError::Truncated { .. })),
                "length {n}"
            );
        }
    }

    #[test]
    fn every_single_bit_flip_is_refused() {
        let sealed = seal(G, b"0123456789");
        for i in 0..sealed.len() * 8 {
            let mut b = sealed.clone();
            b[i / 8] ^= 1 << (i % 8);
            assert!(open(G, &b).is_err(), "bit {i}");
        }
    }

    #[test]
    fn foreign_guid_and_version_are_named() {
        let other = seal("{other}", b"x");
        assert!(matches!(open(G, &other), Err(EnvelopeError::Guid { .. })));
        let mut v2 = seal(G, b"x");
        v2[8] = 7;
        assert_eq!(
            open(G, &v2),
            Err(EnvelopeError::Version {
                found: 7,
                expected: FORMAT_VERSION
            })
        );
        let mut extra = seal(G, b"x");
        extra.push(0);
        assert!(matches!(
            open(G, &extra),
            Err(EnvelopeError::TrailingBytes { .. })
        ));
    }
}

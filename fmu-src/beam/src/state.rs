//! The plant's state as plain data: time and modal coordinates.

use crate::error::BeamError;

/// Modal state of the relative deflection `r = w - f`: `r = sum phi_n eta_n`
/// (plus the static correction when enabled, which depends on the cart
/// acceleration, not on the state). Plain data: copy, compare and serialize
/// bit-exactly ([`ModalState::to_bytes`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalState {
    /// Time, s.
    pub time: f64,
    /// Modal displacements `eta_n`, in units of `sqrt(kg) m` (mass-normalized modes).
    pub eta: Vec<f64>,
    /// Modal velocities `eta_n'`.
    pub eta_dot: Vec<f64>,
}

/// Format tag at the start of a serialized state.
const MAGIC: &[u8; 8] = b"BEAMST01";

impl ModalState {
    /// The state at rest (`eta = eta' = 0`) with `modes` modes.
    pub fn rest(time: f64, modes: usize) -> Self {
        ModalState {
            time,
            eta: vec![0.0; modes],
            eta_dot: vec![0.0; modes],
        }
    }

    /// Number of modes.
    pub fn modes(&self) -> usize {
        self.eta.len()
    }

    /// Overwrite with `other` (same mode count) without allocating.
    pub fn copy_from(&mut self, other: &ModalState) {
        self.time = other.time;
        self.eta.copy_from_slice(&other.eta);
        self.eta_dot.copy_from_slice(&other.eta_dot);
    }

    /// True when the time and every modal coordinate and velocity are finite.
    pub fn is_finite(&self) -> bool {
        // Without an early exit, so it vectorizes: the state is finite on every step that counts.
        let all = |v: &[f64]| v.iter().fold(true, |ok, x| ok & x.is_finite());
        self.time.is_finite() & all(&self.eta) & all(&self.eta_dot)
    }

    /// Size in bytes of a serialized state of `modes` modes.
    pub fn byte_len(modes: usize) -> usize {
        8 + 8 + 8 + 16 * modes
    }

    /// Serialize: `"BEAMST01"`, the mode count (u64 LE), then `time`, `eta`,
    /// `eta_dot` as `f64::to_le_bytes`. Bit-exact round trip with [`Self::from_bytes`].
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(Self::byte_len(self.eta.len()));
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&(self.eta.len() as u64).to_le_bytes());
        out.extend_from_slice(&self.time.to_le_bytes());
        for v in self.eta.iter().chain(&self.eta_dot) {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// Deserialize what [`Self::to_bytes`] wrote, checking the tag, the length
    /// and that `eta` and `eta_dot` have the same length.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, BeamError> {
        let len = bytes.len();
        let bad = |reason| BeamError::StateBytes { reason, len };
        if len < 24 {
            return Err(bad("shorter than the header"));
        }
        if &bytes[..8] != MAGIC {
            return Err(bad("wrong format tag"));
        }
        let word = |i: usize| -> [u8; 8] { bytes[8 * i..8 * i + 8].try_into().expect("8 bytes") };
        let modes = u64::from_le_bytes(word(1));
        let expected = (modes as u128) * 16 + 24;
        if expected != len as u128 {
            return Err(bad("length does not match the mode count"));
        }
        let modes = modes as usize;
        let time = f64::from_le_bytes(word(2));
        let eta = (0..modes)
            .map(|k| f64::from_le_bytes(word(3 + k)))
            .collect();
        let eta_dot = (0..modes)
            .map(|k| f64::from_le_bytes(word(3 + modes + k)))
            .collect();
        Ok(ModalState { time, eta, eta_dot })
    }
}

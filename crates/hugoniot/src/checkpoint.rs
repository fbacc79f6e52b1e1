//! Checkpoints: the whole state of a run in one versioned, checksummed file, so that
//! `hugoniot run --resume` continues a run bit for bit as if it had never stopped.
//!
//! A file is
//!
//! ```text
//!     magic            16 bytes  "HUGONIOT-CKPT\0\0\0"
//!     format version   u32       FORMAT_VERSION
//!     program version  u32 length + UTF-8 (the crate version that wrote it)
//!     dimension        u32
//!     scenario hash    32 bytes  SHA-256 of the scenario's canonical echo (scenario.toml)
//!     step             u64
//!     time             f64 (s)
//!     payload length   u64
//!     payload CRC-32   u32
//!     payload          the fields, in the order `transfer` lists them
//! ```
//!
//! all little-endian. The state is listed once, in `transfer` functions generic over a
//! [`Codec`]: the same code writes it ([`Encoder`]) and reads it back ([`Decoder`]), so
//! the two cannot drift apart.

use bytemuck::Pod;
use sha2::{Digest, Sha256};
use std::fmt;
use std::path::{Path, PathBuf};

/// Bumped whenever the payload's layout changes.
pub const FORMAT_VERSION: u32 = 6;
const MAGIC: &[u8; 16] = b"HUGONIOT-CKPT\0\0\0";
/// How many checkpoints a run keeps.
pub const KEEP: usize = 2;

/// Reads or writes one value or vector of plain data.
pub trait Codec {
    fn val<T: Pod>(&mut self, v: &mut T);
    fn vec<T: Pod>(&mut self, v: &mut Vec<T>);
    /// A length: written as u64; read, it resizes nothing (the caller does).
    fn len(&mut self, n: &mut usize) {
        let mut x = *n as u64;
        self.val(&mut x);
        *n = x as usize;
    }
    fn nested<T: Pod>(&mut self, v: &mut Vec<Vec<T>>) {
        let mut n = v.len();
        self.len(&mut n);
        v.resize_with(n, Vec::new);
        for x in v.iter_mut() {
            self.vec(x);
        }
    }
    fn usize(&mut self, v: &mut usize) {
        self.len(v);
    }
    /// Whether this codec reads a checkpoint into the state (else it writes one).
    fn reading(&self) -> bool {
        false
    }
}

/// Writes into a byte buffer (kept between uses: clear it, reuse the allocation).
#[derive(Debug, Default)]
pub struct Encoder {
    pub buf: Vec<u8>,
}

impl Codec for Encoder {
    fn val<T: Pod>(&mut self, v: &mut T) {
        self.buf.extend_from_slice(bytemuck::bytes_of(v));
    }
    fn vec<T: Pod>(&mut self, v: &mut Vec<T>) {
        let mut n = v.len() as u64;
        self.val(&mut n);
        self.buf.extend_from_slice(bytemuck::cast_slice(v));
    }
}

/// Reads from a byte slice; the first short read sets `error` and every later read is a
/// no-op, so a truncated payload is reported once instead of panicking.
#[derive(Debug)]
pub struct Decoder<'a> {
    buf: &'a [u8],
    pos: usize,
    pub error: Option<String>,
}

impl<'a> Decoder<'a> {
    pub fn new(buf: &'a [u8]) -> Self {
        Decoder {
            buf,
            pos: 0,
            error: None,
        }
    }

    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        if self.error.is_some() {
            return None;
        }
        match self.pos.checked_add(n) {
            Some(end) if end <= self.buf.len() => {
                let s = &self.buf[self.pos..end];
                self.pos = end;
                Some(s)
            }
            _ => {
                self.error = Some(format!(
                    "the payload ends early (at byte {} of {}, {n} more wanted)",
                    self.pos,
                    self.buf.len()
                ));
                None
            }
        }
    }

    /// Bytes not read yet (a payload with bytes left over is corrupt, too).
    pub fn remaining(&self) -> usize {
        self.buf.len() - self.pos
    }
}

impl Codec for Decoder<'_> {
    fn reading(&self) -> bool {
        true
    }
    fn val<T: Pod>(&mut self, v: &mut T) {
        if let Some(b) = self.take(std::mem::size_of::<T>()) {
            *v = bytemuck::pod_read_unaligned(b);
        }
    }
    fn vec<T: Pod>(&mut self, v: &mut Vec<T>) {
        let mut n = 0u64;
        self.val(&mut n);
        let bytes = (n as usize).checked_mul(std::mem::size_of::<T>());
        match bytes.and_then(|b| self.take(b)) {
            Some(b) => *v = bytemuck::pod_collect_to_vec(b),
            None => {
                if self.error.is_none() {
                    self.error = Some(format!("a vector of {n} elements does not fit"));
                }
            }
        }
    }
}

/// SHA-256 of the scenario's canonical echo: a changed value changes it, a changed
/// comment or layout does not.
pub fn scenario_hash(sc: &crate::scenario::Scenario) -> [u8; 32] {
    Sha256::digest(crate::scenario::to_toml(sc).as_bytes()).into()
}

/// What the fixed header says.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub format_version: u32,
    pub program_version: String,
    pub dimension: u32,
    pub scenario_hash: [u8; 32],
    pub step: u64,
    pub time: f64,
}

/// Why a checkpoint was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum Refusal {
    /// Not a checkpoint, cut short, or its checksum does not match.
    Corrupt(String),
    /// Written by another format or program version.
    OtherVersion(String),
    /// Written for another scenario (or dimension).
    OtherScenario(String),
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::Corrupt(s) => write!(f, "corrupt: {s}"),
            Refusal::OtherVersion(s) => write!(f, "of another version: {s}"),
            Refusal::OtherScenario(s) => write!(f, "of another scenario: {s}"),
        }
    }
}

/// The whole file: header and payload.
pub fn encode_file(header: &Header, payload: &[u8]) -> Vec<u8> {
    let mut e = Encoder {
        buf: Vec::with_capacity(payload.len() + 128),
    };
    e.buf.extend_from_slice(MAGIC);
    let mut v = header.format_version;
    e.val(&mut v);
    let mut pv = header.program_version.as_bytes().to_vec();
    e.vec(&mut pv);
    let mut d = header.dimension;
    e.val(&mut d);
    e.buf.extend_from_slice(&header.scenario_hash);
    let mut s = header.step;
    e.val(&mut s);
    let mut t = header.time;
    e.val(&mut t);
    let mut n = payload.len() as u64;
    e.val(&mut n);
    let mut crc = crc32fast::hash(payload);
    e.val(&mut crc);
    e.buf.extend_from_slice(payload);
    e.buf
}

/// Check a file's header and checksum against what this program and scenario expect, and
/// return the header and the payload.
pub fn decode_file<'a>(
    bytes: &'a [u8],
    dimension: u32,
    hash: &[u8; 32],
) -> Result<(Header, &'a [u8]), Refusal> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err(Refusal::Corrupt(
            "it does not start with the Hugoniot checkpoint marker".into(),
        ));
    }
    let mut d = Decoder::new(&bytes[MAGIC.len()..]);
    let mut format_version = 0u32;
    d.val(&mut format_version);
    if d.error.is_none() && format_version != FORMAT_VERSION {
        return Err(Refusal::OtherVersion(format!(
            "checkpoint format {format_version}, this program reads format {FORMAT_VERSION}"
        )));
    }
    let mut pv: Vec<u8> = Vec::new();
    d.vec(&mut pv);
    let mut dim = 0u32;
    d.val(&mut dim);
    let mut h = [0u8; 32];
    d.val(&mut h);
    let mut step = 0u64;
    d.val(&mut step);
    let mut time = 0f64;
    d.val(&mut time);
    let mut n = 0u64;
    d.val(&mut n);
    let mut crc = 0u32;
    d.val(&mut crc);
    if let Some(e) = d.error.take() {
        return Err(Refusal::Corrupt(format!("the header is cut short: {e}")));
    }
    let start = MAGIC.len() + d.pos;
    let payload = &bytes[start..];
    if payload.len() as u64 != n {
        return Err(Refusal::Corrupt(format!(
            "the payload has {} bytes, the header says {n} (a file cut short?)",
            payload.len()
        )));
    }
    if crc32fast::hash(payload) != crc {
        return Err(Refusal::Corrupt(
            "the payload's CRC-32 does not match the header's".into(),
        ));
    }
    let program_version = String::from_utf8_lossy(&pv).into_owned();
    if program_version != env!("CARGO_PKG_VERSION") {
        return Err(Refusal::OtherVersion(format!(
            "written by hugoniot {program_version}, this is {}: a resumed run would not be bitwise identical",
            env!("CARGO_PKG_VERSION")
        )));
    }
    if dim != dimension {
        return Err(Refusal::OtherScenario(format!(
            "it is a {dim}D run, the scenario is {dimension}D"
        )));
    }
    if &h != hash {
        return Err(Refusal::OtherScenario(
            "the scenario's values changed since the checkpoint was written (its SHA-256 differs); \
             run the changed scenario from the start without --resume, or restore the old one"
                .into(),
        ));
    }
    Ok((
        Header {
            format_version,
            program_version,
            dimension: dim,
            scenario_hash: h,
            step,
            time,
        },
        payload,
    ))
}

/// The checkpoint folder of an output directory.
pub fn folder(dir: &Path) -> PathBuf {
    dir.join("checkpoint")
}

/// File name of the checkpoint of `step`.
pub fn file_name(step: u64) -> String {
    format!("step_{step:012}.ckpt")
}

/// The checkpoints in `dir/checkpoint`, newest (highest step) first.
pub fn list(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let f = folder(dir);
    if !f.exists() {
        return Ok(Vec::new());
    }
    let mut found: Vec<(u64, PathBuf)> = Vec::new();
    for entry in std::fs::read_dir(&f)? {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if let Some(step) = name
            .strip_prefix("step_")
            .and_then(|s| s.strip_suffix(".ckpt"))
            .and_then(|s| s.parse::<u64>().ok())
        {
            found.push((step, path));
        }
    }
    found.sort_by_key(|f| std::cmp::Reverse(f.0));
    Ok(found.into_iter().map(|(_, p)| p).collect())
}

/// Write a checkpoint atomically (temporary file, fsync, rename, directory fsync) and
/// delete all but the newest [`KEEP`].
pub fn write(dir: &Path, header: &Header, payload: &[u8]) -> std::io::Result<PathBuf> {
    let f = folder(dir);
    std::fs::create_dir_all(&f).map_err(|e| crate::output::with_path(&f, e))?;
    let path = f.join(file_name(header.step));
    crate::output::write_atomic(&path, &encode_file(header, payload))?;
    for old in list(dir)?.into_iter().skip(KEEP) {
        if old != path {
            std::fs::remove_file(&old).map_err(|e| crate::output::with_path(&old, e))?;
        }
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> Header {
        Header {
            format_version: FORMAT_VERSION,
            program_version: env!("CARGO_PKG_VERSION").into(),
            dimension: 2,
            scenario_hash: [7; 32],
            step: 42,
            time: 1.5e-6,
        }
    }

    #[test]
    fn codec_round_trips_every_kind_of_field() {
        let mut a = vec![1.0f64, -2.5, f64::MIN_POSITIVE];
        let mut b: Vec<[f64; 3]> = vec![[1.0, 2.0, 3.0]];
        let mut c: Vec<[[f64; 2]; 2]> = vec![[[1.0, 2.0], [3.0, 4.0]]; 3];
        let mut d: Vec<u16> = vec![3, 4];
        let mut e: Vec<Vec<f64>> = vec![vec![], vec![9.0]];
        let mut x = 17.25f64;
        let mut enc = Encoder::default();
        enc.vec(&mut a);
        enc.vec(&mut b);
        enc.vec(&mut c);
        enc.vec(&mut d);
        enc.nested(&mut e);
        enc.val(&mut x);
        let mut dec = Decoder::new(&enc.buf);
        let (mut a2, mut b2, mut c2, mut d2, mut e2, mut x2) = (
            Vec::new(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
            0.0f64,
        );
        dec.vec(&mut a2);
        dec.vec(&mut b2);
        dec.vec(&mut c2);
        dec.vec(&mut d2);
        dec.nested(&mut e2);
        dec.val(&mut x2);
        assert!(dec.error.is_none() && dec.remaining() == 0);
        assert_eq!((a, b, c, d, e, x), (a2, b2, c2, d2, e2, x2));
        // Cut short: an error, no panic.
        let mut dec = Decoder::new(&enc.buf[..enc.buf.len() - 3]);
        let mut v: Vec<f64> = Vec::new();
        for _ in 0..8 {
            dec.vec(&mut v);
        }
        assert!(dec.error.is_some());
    }

    #[test]
    fn file_checks_say_which_refusal() {
        let payload = vec![1u8, 2, 3, 4, 5];
        let bytes = encode_file(&header(), &payload);
        let (h, p) = decode_file(&bytes, 2, &[7; 32]).unwrap();
        assert_eq!((h, p), (header(), &payload[..]));
        // A flipped payload byte, a cut file, a foreign file: corrupt.
        let mut bad = bytes.clone();
        *bad.last_mut().unwrap() ^= 1;
        assert!(matches!(
            decode_file(&bad, 2, &[7; 32]),
            Err(Refusal::Corrupt(_))
        ));
        assert!(matches!(
            decode_file(&bytes[..bytes.len() - 1], 2, &[7; 32]),
            Err(Refusal::Corrupt(_))
        ));
        assert!(matches!(
            decode_file(&bytes[..20], 2, &[7; 32]),
            Err(Refusal::Corrupt(_))
        ));
        assert!(matches!(
            decode_file(b"hello", 2, &[7; 32]),
            Err(Refusal::Corrupt(_))
        ));
        // Another scenario or dimension.
        assert!(matches!(
            decode_file(&bytes, 2, &[8; 32]),
            Err(Refusal::OtherScenario(_))
        ));
        assert!(matches!(
            decode_file(&bytes, 3, &[7; 32]),
            Err(Refusal::OtherScenario(_))
        ));
        // Another format or program version.
        let mut other = header();
        other.format_version = FORMAT_VERSION + 1;
        let e = decode_file(&encode_file(&other, &payload), 2, &[7; 32]).unwrap_err();
        assert!(matches!(e, Refusal::OtherVersion(_)), "{e}");
        let mut other = header();
        other.program_version = "0.0.0-old".into();
        let e = decode_file(&encode_file(&other, &payload), 2, &[7; 32]).unwrap_err();
        assert!(e.to_string().contains("0.0.0-old"), "{e}");
    }
}

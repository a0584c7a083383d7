//! The limits one request may take: memory (bytes) and work (an operation
//! count, roughly floating-point operations), checked against the
//! estimate of [`crate::system::cost`] before any assembly. The defaults
//! fit a laptop; a user raises them (CLI `--max-memory`, `--max-work`;
//! Python `aeroplate.set_limits`).

use crate::error::{num, Error, Result};

/// Default memory limit: 4 GiB.
pub const DEFAULT_MAX_MEMORY: u64 = 4 << 30;

/// Default work limit: 1e12 operations of the estimate (about a minute
/// on one core of a laptop; docs/reliability.md gives the measured rate).
pub const DEFAULT_MAX_WORK: f64 = 1e12;

/// Upper bound on x * y sine modes (the state matrix is 2N x 2N, dense).
pub const MAX_MODES: usize = 2500;

/// The largest `nonlinear.modes` of the large-deflection model: its
/// condensed membrane holds (n (n + 1) / 2)^2 numbers and its Floquet
/// monodromy 4 n^2 states.
pub const MAX_NONLINEAR_MODES: usize = 40;

/// What one request may take; [`Limits::default`] is the documented default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Most bytes the estimate of a request may reach (all threads together).
    pub max_memory: u64,
    /// Most operations the estimate of a request may reach.
    pub max_work: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { max_memory: DEFAULT_MAX_MEMORY, max_work: DEFAULT_MAX_WORK }
    }
}

impl Limits {
    /// Limits of `max_memory` bytes and `max_work` operations, each checked
    /// (positive; the work finite). `key_memory` and `key_work` name them
    /// in the error (`--max-memory`, `max_memory`).
    pub fn new(max_memory: u64, max_work: f64, keys: (&str, &str)) -> Result<Limits> {
        if max_memory == 0 {
            return Err(Error::invalid(keys.0, max_memory, "a memory limit is a positive number of bytes"));
        }
        if !(max_work.is_finite() && max_work > 0.0) {
            return Err(Error::invalid(keys.1, num(max_work), "a work limit is a positive, finite operation count"));
        }
        Ok(Limits { max_memory, max_work })
    }
}

/// A byte count as written by a user: a number with an optional suffix,
/// `B`, `K`/`KB`, `M`/`MB`, `G`/`GB`, `T`/`TB` (powers of 1000) or `KiB`,
/// `MiB`, `GiB`, `TiB` (powers of 1024), case-insensitive; `4GiB`,
/// `512 MiB`, `1e9`, `2.5G`. Refused (naming `key`): no number, a negative
/// or non-finite one, an unknown suffix, zero, or more than 2^64 bytes.
pub fn parse_bytes(key: &str, text: &str) -> Result<u64> {
    let t = text.trim();
    let split = t.find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E').unwrap_or(t.len());
    // "1e9" keeps its exponent; "4GiB" splits at G.
    let (number, suffix) = t.split_at(split);
    let scale: f64 = match suffix.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kb" => 1e3,
        "m" | "mb" => 1e6,
        "g" | "gb" => 1e9,
        "t" | "tb" => 1e12,
        "kib" => 1024.0,
        "mib" => 1024.0 * 1024.0,
        "gib" => 1024.0 * 1024.0 * 1024.0,
        "tib" => 1024.0 * 1024.0 * 1024.0 * 1024.0,
        _ => return Err(Error::invalid(
            key,
            text,
            "a byte count: a number with an optional suffix B, KB, MB, GB, TB (1000s) or KiB, MiB, GiB, TiB (1024s)",
        )),
    };
    let v: f64 = number.trim().parse().map_err(|_| {
        Error::invalid(key, text, "a byte count: a number with an optional suffix, e.g. 4GiB, 512MiB, 1e9")
    })?;
    let bytes = v * scale;
    if !(1.0..1.8e19).contains(&bytes) {
        return Err(Error::invalid(key, text, "a memory limit lies between 1 byte and 2^64 bytes"));
    }
    Ok(bytes as u64)
}

/// An operation count as written by a user (`1e12`, `5e11`); refused
/// (naming `key`) unless a positive finite number.
pub fn parse_work(key: &str, text: &str) -> Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(Error::invalid(key, text, "an operation count: a positive number, e.g. 1e12")),
    }
}

/// A byte count in its binary unit (`4 GiB`, `312.5 MiB`).
pub fn show_bytes(bytes: f64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = bytes;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if v == v.round() {
        format!("{v:.0} {}", UNITS[u])
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_with_suffixes() {
        assert_eq!(parse_bytes("m", "4GiB").unwrap(), 4 << 30);
        assert_eq!(parse_bytes("m", "512 MiB").unwrap(), 512 << 20);
        assert_eq!(parse_bytes("m", "1e9").unwrap(), 1_000_000_000);
        assert_eq!(parse_bytes("m", "2.5g").unwrap(), 2_500_000_000);
        assert_eq!(parse_bytes("m", "100").unwrap(), 100);
        assert_eq!(parse_bytes("m", "3KB").unwrap(), 3000);
        for bad in ["", "GiB", "-1GiB", "4 parsecs", "nan", "inf", "0", "1e30"] {
            let e = parse_bytes("max_memory", bad).unwrap_err();
            assert_eq!(e.key(), Some("max_memory"), "{bad}");
        }
        assert_eq!(show_bytes(4.0 * (1u64 << 30) as f64), "4 GiB");
        assert_eq!(show_bytes(1536.0), "1.5 KiB");
        assert!(parse_work("w", "1e12").unwrap() == 1e12);
        assert!(parse_work("w", "-1").is_err() && parse_work("w", "x").is_err());
    }
}

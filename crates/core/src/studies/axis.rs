//! The grammar of a study's axes (the CLI's `--vary`, a study preset's
//! series): `KEY=START:STOP:STEP`, an inclusive arithmetic range, or
//! `KEY=v1,v2,...`, a list of TOML values; and the typing of a range's
//! values for the key they are set on.

use crate::error::{Error, Result};
use crate::input::config::Config;
use crate::input::overrides::parse_value;

/// Largest number of values one range may expand to, and of points in a study.
pub const MAX_POINTS: usize = 1_000_000;

/// One varied key and its values, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted config key, e.g. `gpl.weight_fraction`.
    pub key: String,
    /// The values taken, as typed TOML values.
    pub values: Vec<toml::Value>,
}

impl Axis {
    /// Parse `KEY=START:STOP:STEP` (an inclusive arithmetic range; STOP is
    /// reached when it lies on the grid, to within 1e-9 steps) or
    /// `KEY=v1,v2,...` (a list of TOML values; bare words are strings, e.g.
    /// `gpl.pattern=X,O`). Errors name the key (or `--vary` when there is
    /// none), the text and what is wrong.
    pub fn parse(spec: &str) -> Result<Axis> {
        if spec.contains(['\n', '\r']) {
            return Err(Error::invalid("study.axis", spec.escape_debug(), "a value must be on one line"));
        }
        let (key, list) = spec
            .split_once('=')
            .ok_or_else(|| Error::invalid("study.axis", spec, "expected KEY=START:STOP:STEP or KEY=v1,v2,..."))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(Error::invalid("study.axis", spec, "the key before `=` is empty"));
        }
        let list = list.trim();
        let values = if list.contains(':') && !list.starts_with('[') {
            parse_range(key, list)?.into_iter().map(toml::Value::Float).collect()
        } else {
            split_list(list)
                .into_iter()
                .map(
                    |v| if v.is_empty() { Err(Error::invalid(key, list, "an empty value in the list")) } else { Ok(v) },
                )
                .map(|v| v.map(|v| parse_value(&v)))
                .collect::<Result<Vec<_>>>()?
        };
        if values.is_empty() {
            return Err(Error::invalid(key, list, "no values given"));
        }
        Ok(Axis { key: key.to_string(), values })
    }
}

/// Split a comma-separated list at bracket depth 0 (so `[0.1,0.3],[0.2,0.4]`
/// is two array values).
fn split_list(s: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth) = (Vec::new(), String::new(), 0i32);
    for ch in s.chars() {
        match ch {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(cur.trim().to_string());
                cur.clear();
                continue;
            }
            _ => {}
        }
        cur.push(ch);
    }
    out.push(cur.trim().to_string());
    out
}

/// Expand `START:STOP:STEP` into its values start + i step, i = 0..n, with
/// STOP included when it lies on the grid (to within 1e-9 steps). A
/// negative STEP counts down. Each value is rounded to 12 significant
/// digits, so 0:0.01:0.0005 gives 0.0015, not 0.0015000000000000002.
/// Errors (naming `key`): not three numbers, a non-finite number, a step
/// of zero, a step pointing away from STOP, more than [`MAX_POINTS`] values.
pub fn parse_range(key: &str, spec: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(Error::invalid(key, spec, "a range is START:STOP:STEP, e.g. 0:0.01:0.0005"));
    }
    let mut num = [0.0; 3];
    for (i, (p, name)) in parts.iter().zip(["START", "STOP", "STEP"]).enumerate() {
        num[i] = p.parse::<f64>().map_err(|_| Error::invalid(key, spec, format!("{name} `{p}` is not a number")))?;
        if !num[i].is_finite() {
            return Err(Error::invalid(key, spec, format!("{name} must be finite")));
        }
    }
    let [start, stop, step] = num;
    if step == 0.0 {
        return Err(Error::invalid(key, spec, "STEP must not be zero"));
    }
    let span = (stop - start) / step;
    if span < -1e-9 {
        return Err(Error::invalid(key, spec, "STEP points away from STOP (use a negative STEP to count down)"));
    }
    let n = (span + 1e-9).floor() + 1.0;
    if n > MAX_POINTS as f64 {
        return Err(Error::invalid(key, spec, format!("expands to {n:.0} values, more than {MAX_POINTS}")));
    }
    Ok((0..n as usize).map(|i| round12(start + i as f64 * step)).collect())
}

/// A range of whole numbers over an integer key (`modes.x=10:12:1`): its
/// float values become integers when the key refuses the float and takes
/// the integer.
pub(crate) fn integral_axis(base: &Config, axis: &mut Axis) {
    let whole = |v: &toml::Value| v.as_float().filter(|f| f.fract() == 0.0 && f.abs() < 9.0e15);
    if !axis.values.iter().all(|v| whole(v).is_some()) {
        return;
    }
    let Some(first) = axis.values.first().cloned() else { return };
    let as_int = |v: &toml::Value| toml::Value::Integer(whole(v).map_or(0, |f| f as i64));
    if base.with_toml_value(&axis.key, first.clone()).is_err()
        && base.with_toml_value(&axis.key, as_int(&first)).is_ok()
    {
        axis.values = axis.values.iter().map(as_int).collect();
    }
}

fn round12(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_stop_and_round() {
        assert_eq!(parse_range("k", "0:0.002:0.0005").unwrap(), vec![0.0, 0.0005, 0.001, 0.0015, 0.002]);
        assert_eq!(parse_range("k", "3:1:-1").unwrap(), vec![3.0, 2.0, 1.0]);
        assert_eq!(parse_range("k", "1:1:0.1").unwrap(), vec![1.0]);
        // STOP off the grid: the last value is below it.
        assert_eq!(parse_range("k", "0:1:0.3").unwrap(), vec![0.0, 0.3, 0.6, 0.9]);
    }

    #[test]
    fn bad_ranges_name_the_key_and_the_fault() {
        for (spec, needle) in [
            ("0:1:0", "zero"),
            ("0:1:-0.1", "away"),
            ("0:1", "START:STOP:STEP"),
            ("0:x:1", "STOP `x`"),
            ("0:inf:1", "finite"),
            ("0:1e9:1e-3", "more than"),
        ] {
            let e = parse_range("gpl.weight_fraction", spec).unwrap_err();
            let msg = e.to_string();
            assert_eq!(e.key(), Some("gpl.weight_fraction"), "{spec} ({needle}): {msg}");
        }
    }

    #[test]
    fn lists_and_arrays() {
        let a = Axis::parse("gpl.pattern=X,O").unwrap();
        assert_eq!(a.values, vec![toml::Value::String("X".into()), toml::Value::String("O".into())]);
        let a = Axis::parse("patch.x=[0.1,0.3],[0.2,0.4]").unwrap();
        assert_eq!(a.values.len(), 2);
        assert!(a.values[1].is_array());
        assert!(Axis::parse("gpl.pattern").is_err());
        assert!(Axis::parse("=1,2").is_err());
        assert!(Axis::parse("control.kd=1,,2").is_err());
    }
}

//! Overrides: `key=value` changes applied to a [`Config`], the one way the
//! CLI's `--set`, study axes, the presets' series and Python's `with_`
//! change a case. Each key is set on the case's TOML tree and the tree is
//! read back with the file's own checks, so an override is exactly a line
//! of a file.

use crate::error::{Error, Result};
use crate::input::config::{Config, ControlConfig, LoadConfig, Patches};
use crate::input::config_error::typed_error;

impl Config {
    /// A copy with one dotted key set, e.g. `("gpl.weight_fraction", "0.01")`
    /// or `("gpl.pattern", "O")`: [`crate::input::overrides::apply`] with one
    /// [`Override`] read from text.
    pub fn with_value(&self, key: &str, value: &str) -> Result<Self> {
        apply(self, &[Override::from_text(key, value)?])
    }

    /// As [`Config::with_value`], with an already typed TOML value.
    pub fn with_toml_value(&self, key: &str, value: toml::Value) -> Result<Self> {
        apply(self, &[Override::new(key, value)])
    }
}

/// One dotted key and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// `table.field`, e.g. `gpl.weight_fraction`.
    pub key: String,
    /// The value, as a TOML value.
    pub value: toml::Value,
}

impl Override {
    /// An override of `key` with `value`.
    pub fn new(key: &str, value: toml::Value) -> Override {
        Override { key: key.to_string(), value }
    }

    /// `key` with the value written as `text` (read by [`parse_value`]); a
    /// value of several lines is refused.
    pub fn from_text(key: &str, text: &str) -> Result<Override> {
        if text.contains(['\n', '\r']) {
            return Err(Error::invalid(key, text.escape_debug(), "a value must be on one line"));
        }
        Ok(Override::new(key, parse_value(text)))
    }

    /// Read `KEY=VALUE` (the CLI's `--set`); errors name the key, or
    /// `override` when the text has none.
    pub fn parse(spec: &str) -> Result<Override> {
        let (k, v) = spec
            .split_once('=')
            .ok_or_else(|| Error::invalid("override", spec, "expected KEY=VALUE, e.g. gpl.pattern=O"))?;
        Override::from_text(k.trim(), v.trim())
    }
}

/// Read a command-line value as TOML: numbers, booleans, arrays; a bare
/// word is a string.
pub fn parse_value(value: &str) -> toml::Value {
    let doc = format!("v = {value}");
    match toml::from_str::<toml::Table>(&doc) {
        Ok(mut t) => t.remove("v").unwrap_or_else(|| toml::Value::String(value.to_string())),
        Err(_) => toml::Value::String(value.to_string()),
    }
}

/// `cfg` with `overrides` applied in order. A key of the absent `[patch]`
/// table is refused (one field must not bring in a whole default patch:
/// the table is given in the case itself); a key of an absent `[control]`
/// table creates it with zero gains first, and one of an absent `[load]`
/// table creates it with zero resultants. Three-part keys set a field of
/// an entry or a named table: `patch.N.field` and `layer.N.field` (the
/// N-th `[[patch]]` entry or `[[layer]]` ply, from 1) and
/// `materials.NAME.field`, and `control.lqg.field` sets a field of the LQG
/// design's `[control.lqg]` (created with its defaults). A key that is not `table.field` of the case (or
/// names a ply or material the case does not have) is
/// [`Error::UnknownKey`]; a value of the wrong type or out of the key's
/// domain is [`Error::InvalidParameter`] naming the key.
pub fn apply(cfg: &Config, overrides: &[Override]) -> Result<Config> {
    overrides.iter().try_fold(cfg.clone(), |c, o| set(c, &o.key, &o.value))
}

/// Where a three-part key points: the N-th (from 1) entry of an array of
/// tables (`patch.N.field`, `layer.N.field`) or a named table
/// (`materials.NAME.field`).
enum Inner {
    Entry(usize),
    Named(String),
}

fn set(mut cfg: Config, key: &str, value: &toml::Value) -> Result<Config> {
    let path: Vec<&str> = key.split('.').collect();
    let unknown = |reason: String| Error::UnknownKey { key: key.to_string(), value: value.to_string(), reason };
    let inner = match path.as_slice() {
        _ if path.iter().any(|s| s.is_empty()) => None,
        ["patch", n, _] => match n.parse::<usize>() {
            Ok(n) => Some(Inner::Entry(n)),
            Err(_) => return Err(unknown("an entry's key is patch.N.field, N = 1, 2, ...".into())),
        },
        ["layer", n, _] => match n.parse::<usize>() {
            Ok(n) => Some(Inner::Entry(n)),
            Err(_) => return Err(unknown("a ply's key is layer.N.field, N = 1, 2, ... from the bottom".into())),
        },
        ["materials", name, _] => Some(Inner::Named(name.to_string())),
        ["control", "lqg", _] => Some(Inner::Named("lqg".to_string())),
        ["control", _, _] => {
            return Err(unknown("the one sub-table of [control] is [control.lqg]: control.lqg.field".into()))
        }
        _ => None,
    };
    if path.iter().any(|s| s.is_empty()) || (path.len() != 2 && inner.is_none()) {
        return Err(unknown("keys are written table.field, e.g. gpl.weight_fraction".into()));
    }
    match (path[0], &inner) {
        ("layer", None) => return Err(unknown("a ply's key is layer.N.field, N = 1, 2, ... from the bottom".into())),
        ("materials", None) => {
            return Err(unknown("a material's key is materials.NAME.field, e.g. materials.cfrp.e1".into()))
        }
        ("patch", Some(Inner::Entry(n))) => {
            let count =
                match &cfg.patch {
                    Some(Patches::Many(v)) => v.len(),
                    _ => return Err(unknown(
                        "this case has no [[patch]] entries (patch.N.field sets a field of entry N; the one [patch] \
                         table is patch.field)"
                            .into(),
                    )),
                };
            if *n == 0 || *n > count {
                return Err(unknown(format!("there is no patch entry {n}: the case has {count} (1..={count})")));
            }
        }
        ("layer", Some(Inner::Entry(n))) => {
            let count = cfg.layer.len();
            if *n == 0 || *n > count {
                let has = if count == 0 { "no [[layer]] plies".to_string() } else { format!("{count} (1..={count})") };
                return Err(unknown(format!("there is no ply {n}: the case has {has}")));
            }
        }
        ("materials", Some(Inner::Named(name))) if !cfg.materials.contains_key(name) => {
            let known: Vec<&str> = cfg.materials.keys().map(String::as_str).collect();
            let has = if known.is_empty() { "none".to_string() } else { known.join(", ") };
            return Err(unknown(format!(
                "there is no [materials.{name}] table (the case has {has}); write a new material's table, with its \
                 kind, into the case file"
            )));
        }
        _ => {}
    }
    match path[0] {
        "patch" if cfg.patch.is_none() => {
            return Err(unknown(
                "this case has no [patch] table, and setting one key would add a whole default patch: write the \
                 [patch] table (every field) into the case file, or start from a case that has one (e.g. the \
                 built-in case)"
                    .into(),
            ))
        }
        "control" if cfg.control.is_none() => cfg.control = Some(ControlConfig::default()),
        "load" if cfg.load.is_none() => cfg.load = Some(LoadConfig::default()),
        _ => {}
    }
    let mut tree = toml::Value::try_from(&cfg).map_err(|e| Error::Parse(e.to_string()))?;
    // A table whose defaults are not printed is absent from the tree: give it back empty.
    if path[0] == "nonlinear" {
        if let Some(t) = tree.as_table_mut() {
            t.entry("nonlinear").or_insert_with(|| toml::Value::Table(toml::map::Map::new()));
        }
    }
    // [control.lqg] is not printed when absent: give it back empty.
    if let ("control", Some(Inner::Named(name))) = (path[0], &inner) {
        if let Some(t) = tree.get_mut("control").and_then(|t| t.as_table_mut()) {
            t.entry(name.as_str()).or_insert_with(|| toml::Value::Table(toml::map::Map::new()));
        }
    }
    let top = tree.get_mut(path[0]);
    let table = match &inner {
        Some(Inner::Entry(n)) => top.and_then(|t| t.as_array_mut()).and_then(|a| a.get_mut(n - 1)),
        Some(Inner::Named(name)) => top.and_then(|t| t.get_mut(name.as_str())),
        None => top,
    }
    .and_then(|t| t.as_table_mut())
    .ok_or_else(|| match (path[0], &cfg.patch) {
        ("patch", Some(Patches::Many(_))) => {
            unknown("this case has [[patch]] entries: set a field of one entry as patch.N.field, N = 1, 2, ...".into())
        }
        _ => unknown(format!("unknown table `{}`", path[0])),
    })?;
    table.insert(path[path.len() - 1].to_string(), value.clone());
    let text = toml::to_string(&tree).map_err(|e| Error::Parse(e.to_string()))?;
    let de = toml::Deserializer::parse(&text).map_err(|e| Error::Parse(e.to_string()))?;
    // An unknown field is already [`Error::UnknownKey`] ([`typed_error`]).
    serde_path_to_error::deserialize(de).map_err(|e| typed_error(&e, &text, Some((key, value))))
}

//! The configuration schema (`aeroplate::input::schema::config_schema`),
//! from which the documentation site's keys reference is rendered: every
//! key and every named choice has a description, every key a preset or
//! the example case writes is in it, and its defaults are the built-in
//! case's.

use aeroplate::input::presets;
use aeroplate::input::schema::config_schema;
use aeroplate::Config;
use serde_json::Value;
use std::collections::BTreeMap;

/// One key of the schema: its dotted path (`materials.NAME.e1`,
/// `layer.thickness`), its description and its default, if any.
#[derive(Debug, Default)]
struct Key {
    description: Option<String>,
    default: Option<Value>,
    /// A table (its own keys follow) rather than a value.
    table: bool,
}

/// A `$ref` followed to its definition.
fn resolve<'a>(root: &'a Value, node: &'a Value) -> &'a Value {
    match node.get("$ref").and_then(Value::as_str) {
        Some(r) => {
            let name = r.strip_prefix("#/$defs/").unwrap_or_else(|| panic!("unexpected $ref {r}"));
            resolve(root, &root["$defs"][name])
        }
        None => node,
    }
}

/// Every key below `node` (a schema), with `path` its dotted prefix: the
/// properties of tables, through `anyOf`/`oneOf` branches (an optional
/// table, `[patch]` or `[[patch]]`), array items (`[[layer]]`) and named
/// entries (`[materials.NAME]`, written NAME).
fn walk(root: &Value, node: &Value, path: &str, keys: &mut BTreeMap<String, Key>) {
    let node = resolve(root, node);
    if let Some(props) = node.get("properties").and_then(Value::as_object) {
        for (name, prop) in props {
            let p = if path.is_empty() { name.clone() } else { format!("{path}.{name}") };
            let key = keys.entry(p.clone()).or_default();
            if key.description.is_none() {
                key.description = prop.get("description").and_then(Value::as_str).map(str::to_string);
            }
            if key.default.is_none() {
                key.default = prop.get("default").cloned();
            }
            let before = keys.len();
            walk(root, prop, &p, keys);
            if keys.len() > before {
                keys.get_mut(&p).expect("inserted above").table = true;
            }
        }
    }
    for branch in ["anyOf", "oneOf"] {
        for b in node.get(branch).and_then(Value::as_array).into_iter().flatten() {
            walk(root, b, path, keys);
        }
    }
    if let Some(items) = node.get("items").filter(|i| i.is_object()) {
        walk(root, items, path, keys);
    }
    if let Some(entry) = node.get("additionalProperties").filter(|a| a.is_object()) {
        // A named entry is described by its table's type.
        let p = format!("{path}.NAME");
        let description = resolve(root, entry).get("description").and_then(Value::as_str).map(str::to_string);
        keys.entry(p.clone()).or_default().description = description;
        let before = keys.len();
        walk(root, entry, &p, keys);
        keys.get_mut(&p).expect("inserted above").table = keys.len() > before;
    }
}

fn keys() -> BTreeMap<String, Key> {
    let schema = config_schema();
    let mut keys = BTreeMap::new();
    walk(&schema, &schema, "", &mut keys);
    keys
}

/// The dotted paths of the leaves of a serialized case, entries of
/// `[[patch]]` / `[[layer]]` under their table's key, `[materials.X]` as
/// `materials.NAME`.
fn leaves(v: &Value, path: &str, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let k = if path == "materials" { "NAME" } else { k.as_str() };
                let p = if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
                leaves(x, &p, out);
            }
        }
        Value::Array(a) if a.iter().any(Value::is_object) => a.iter().for_each(|x| leaves(x, path, out)),
        _ => out.push((path.to_string(), v.clone())),
    }
}

fn case_leaves(c: &Config) -> Vec<(String, Value)> {
    let mut out = Vec::new();
    leaves(&serde_json::to_value(c).unwrap(), "", &mut out);
    out
}

#[test]
fn the_walk_reaches_every_kind_of_table() {
    let keys = keys();
    // Plain tables, an optional table, an entry table, an array of tables,
    // named entries, a nested inline table.
    for k in [
        "plate.length",
        "control.kd",
        "patch.x",
        "patch.sensor",
        "load.delta_t",
        "layer.thickness",
        "materials.NAME.e1",
        "materials.NAME.kind",
        "modes.target.relative_error",
        "discretization.kind",
        "analysis.theory",
        "flow.angle",
    ] {
        assert!(keys.contains_key(k), "{k} missing from the schema's keys: {:?}", keys.keys().collect::<Vec<_>>());
    }
    for t in ["plate", "patch", "materials", "materials.NAME", "layer", "modes.target"] {
        assert!(keys[t].table, "{t} should be a table");
    }
    assert!(!keys["patch.x"].table && !keys["patch.sensor"].table);
}

#[test]
fn every_key_has_a_description() {
    let missing: Vec<String> = keys()
        .into_iter()
        .filter(|(_, k)| k.description.as_deref().is_none_or(|d| d.trim().is_empty()))
        .map(|(p, _)| p)
        .collect();
    assert!(missing.is_empty(), "keys without a description (add a doc comment to the field): {missing:?}");
}

#[test]
fn every_named_choice_has_a_description() {
    let schema = config_schema();
    let mut choices = 0;
    let mut missing = Vec::new();
    for (name, def) in schema["$defs"].as_object().unwrap() {
        for b in def.get("oneOf").and_then(Value::as_array).into_iter().flatten() {
            if let Some(c) = b.get("const").or_else(|| b.get("enum")) {
                choices += 1;
                if b.get("description").and_then(Value::as_str).is_none_or(|d| d.trim().is_empty()) {
                    missing.push(format!("{name} {c}"));
                }
            }
        }
        assert!(def.get("enum").is_none(), "{name}: choices without descriptions (document each variant)");
    }
    // Pattern (4), Theory, Kind, Face, InPlane, MaterialKind.
    assert!(choices >= 15, "only {choices} named choices found");
    assert!(missing.is_empty(), "choices without a description: {missing:?}");
}

#[test]
fn every_key_of_every_preset_and_the_example_case_is_in_the_schema() {
    let keys = keys();
    let real = Config::from_toml_str(include_str!("../examples/real_panel.toml")).unwrap();
    let mut cases: Vec<(String, Config)> = presets::all().into_iter().map(|p| (p.name.to_string(), p.config)).collect();
    cases.push(("examples/real_panel.toml".to_string(), real));
    assert!(cases.len() > 10);
    let mut seen = 0;
    for (name, c) in &cases {
        for (path, _) in case_leaves(c) {
            seen += 1;
            let k = keys.get(&path).unwrap_or_else(|| panic!("{name}: key {path} is not in the schema"));
            assert!(!k.table, "{name}: {path} is a value in the case but a table in the schema");
        }
    }
    assert!(seen > 500, "only {seen} keys seen");
}

#[test]
fn the_schema_defaults_are_the_built_in_case() {
    let keys = keys();
    let mut compared = 0;
    for (path, value) in case_leaves(&Config::default()) {
        if let Some(d) = &keys[&path].default {
            assert_eq!(d, &value, "{path}: schema default {d} against the built-in case's {value}");
            compared += 1;
        }
    }
    // plate, matrix, gpl, flow, analysis, modes, discretization.
    assert!(compared >= 25, "only {compared} defaults compared");
}

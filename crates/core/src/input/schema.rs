//! The JSON Schema of a case file ([`Config`]), derived from the serde
//! types with `schemars` so that it follows them: every key, its type, its
//! default (the built-in case's, where a table has one) and its
//! description (the field's doc comment). The documentation site renders
//! its keys reference from it; a test fails when a key has no description.

use crate::input::config::{Config, SensorConfig};
use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use std::borrow::Cow;

/// The JSON Schema (draft 2020-12) of a whole case, as a JSON value:
/// `properties` are the top-level tables, `$defs` the tables' types, each
/// key with a `description` and, where it has one, a `default`.
pub fn config_schema() -> serde_json::Value {
    let generator = schemars::generate::SchemaSettings::draft2020_12().into_generator();
    generator.into_root_schema_for::<Config>().into()
}

/// A sensor is written as a point `[x, y]` or as the string `"patch"`
/// (its serde form is hand-written in [`crate::input::config`]).
impl JsonSchema for SensorConfig {
    fn schema_name() -> Cow<'static, str> {
        "SensorConfig".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "A point [x, y] (m) whose deflection w the voltage law reads, or \"patch\": the patch's own strain K2^T r (collocated and dual).",
            "anyOf": [
                {
                    "description": "w at the point [x, y] (m).",
                    "type": "array",
                    "items": { "type": "number" },
                    "minItems": 2,
                    "maxItems": 2
                },
                {
                    "description": "The patch's own strain: s = K2, collocated and dual.",
                    "const": "patch"
                }
            ]
        })
    }
}

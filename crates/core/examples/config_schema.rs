//! Print the case file's JSON Schema and the built-in case, as one JSON
//! object `{"schema": ..., "default": ...}`: `scripts/docs` renders the
//! keys reference of the documentation site from it.
//!
//! `cargo run -p aeroplate --example config_schema > schema.json`

fn main() {
    let default = serde_json::to_value(aeroplate::Config::default()).expect("the built-in case serializes");
    let out = serde_json::json!({
        "schema": aeroplate::input::schema::config_schema(),
        "default": default,
    });
    println!("{}", serde_json::to_string_pretty(&out).expect("JSON values serialize"));
}

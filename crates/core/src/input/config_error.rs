//! The serde error mapping of the case file: a deserialisation error of
//! [`Config`](crate::Config) (from TOML text, or one `key=value` of an
//! override) as the crate's typed [`Error`], naming the dotted key where it
//! arose, the value as written and the reason with its line and column.

use crate::error::Error;

/// A deserialisation error as an [`Error::InvalidParameter`] naming the
/// dotted key where it arose (array indices dropped), or [`Error::Parse`]
/// at the top level. `set`: the key and value of a `with_toml_value`
/// (shown instead of the generated text's).
pub(crate) fn typed_error(
    e: &serde_path_to_error::Error<toml::de::Error>,
    text: &str,
    set: Option<(&str, &toml::Value)>,
) -> Error {
    let inner = e.inner();
    let mut key = String::new();
    let segs: Vec<_> = e.path().iter().collect();
    for (i, seg) in segs.iter().enumerate() {
        use serde_path_to_error::Segment;
        let part = match seg {
            Segment::Map { key: k } | Segment::Enum { variant: k } => k.clone(),
            // An entry of an array of tables ([[patch]]): its number from 1,
            // as overrides write it (patch.2.x).
            Segment::Seq { index } if matches!(segs.get(i + 1), Some(Segment::Map { .. })) => (index + 1).to_string(),
            _ => continue,
        };
        if !key.is_empty() {
            key.push('.');
        }
        key.push_str(&part);
    }
    let mut reason = inner.message().trim_end().to_string();
    if reason == "wanted string or table" {
        // toml's words for a non-string given to a named choice (gpl.pattern, analysis.theory).
        reason = "invalid type: expected a string naming one of the choices".to_string();
    }
    // serde quotes the value in its reason: a long one is shown once, cut.
    if let Some(q) = reason.split('`').nth(1).filter(|q| q.chars().count() > 200).map(str::to_string) {
        let cut: String = q.chars().take(200).collect();
        reason = reason.replacen(&q, &format!("{cut}…"), 1);
    }
    // serde's deny_unknown_fields error, the only one that starts so: the
    // key is unknown, not its value.
    let unknown = reason.starts_with("unknown field");
    let invalid = |key: &str, value: String, reason: String| match Error::invalid(key, value, reason) {
        Error::InvalidParameter { key, value, reason } if unknown => Error::UnknownKey { key, value, reason },
        other => other,
    };
    match set {
        Some((k, v)) => invalid(if key.is_empty() { k } else { &key }, v.to_string(), reason),
        None if key.is_empty() => Error::Parse(inner.to_string().trim_end().to_string()),
        None => {
            let span = inner.span();
            let value = span.clone().and_then(|r| text.get(r)).unwrap_or("?").to_string();
            let at = span
                .map(|r| {
                    let before = &text[..r.start.min(text.len())];
                    let line = before.matches('\n').count() + 1;
                    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                    format!(" (line {line}, column {column})")
                })
                .unwrap_or_default();
            invalid(&key, value, format!("{reason}{at}"))
        }
    }
}

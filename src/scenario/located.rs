//! Schema errors that keep their place: the dotted path of the field that failed, found while
//! deserializing, so that the error can name the file, line and column where the field is written
//! even when the value was merged from several files (`extends`) or read through a tagged union
//! (fault entries), where serde_yaml itself has no position to give.
//!
//! A located message has the form ``field `PATH`: MESSAGE``; [`split`] takes it apart again.

use crate::RallyError;
use serde::de::DeserializeOwned;
use serde_yaml::Value;
use std::path::Path;

/// Prefix of a located message.
const FIELD_PREFIX: &str = "field `";

/// Deserializes `value`; an error is a located message with the dotted path of the field.
pub fn from_value<T: DeserializeOwned>(value: Value) -> Result<T, String> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let mut path = String::new();
        for segment in e.path().iter() {
            match segment {
                serde_path_to_error::Segment::Map { key } => {
                    if !path.is_empty() {
                        path.push('.');
                    }
                    path.push_str(key);
                }
                serde_path_to_error::Segment::Seq { index } => {
                    path.push_str(&format!("[{index}]"));
                }
                _ => {}
            }
        }
        let message = e.into_inner().to_string();
        let (inner, rest) = split(&message);
        // An error from a nested reader that located itself (a fault entry) adds its own path.
        // (An unknown key is already the path's last segment: the path records each key
        // before its field is read.)
        let field = match inner {
            Some(inner) => join(&path, &inner),
            None => path,
        };
        if field.is_empty() {
            rest
        } else {
            format!("{FIELD_PREFIX}{field}`: {rest}")
        }
    })
}

/// Prefixes the path of a located message (or locates a plain one) with `prefix`.
pub fn nested(prefix: &str, message: &str) -> String {
    let (inner, rest) = split(message);
    let field = inner.map_or_else(|| prefix.to_owned(), |i| join(prefix, &i));
    format!("{FIELD_PREFIX}{field}`: {rest}")
}

/// The field path of a located message and the message without it.
pub fn split(message: &str) -> (Option<String>, String) {
    if let Some(rest) = message.strip_prefix(FIELD_PREFIX) {
        if let Some((field, tail)) = rest.split_once("`: ") {
            return (Some(field.to_owned()), tail.to_owned());
        }
    }
    (None, message.to_owned())
}

fn join(prefix: &str, field: &str) -> String {
    match (prefix.is_empty(), field.starts_with('[')) {
        (true, _) => field.to_owned(),
        (false, true) => format!("{prefix}{field}"),
        (false, false) => format!("{prefix}.{field}"),
    }
}

/// Reads a YAML file of type `T` from its `text`: syntax errors with serde_yaml's position,
/// schema errors at the line and column of the field they name.
pub fn from_yaml_str<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, RallyError> {
    let value: Value = serde_yaml::from_str(text).map_err(|e| RallyError::yaml(path, &e))?;
    from_value(value).map_err(|m| schema_error(path, text, &m))
}

/// A schema error of the file `path` (text `text`), located at the field its message names.
pub fn schema_error(path: &Path, text: &str, message: &str) -> RallyError {
    let (field, rest) = split(message);
    RallyError::invalid(path, text, field.as_deref().unwrap_or(""), rest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Outer {
        a: Inner,
        #[serde(default)]
        list: Vec<Inner>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        x: f64,
    }

    fn err(text: &str) -> String {
        from_value::<Outer>(serde_yaml::from_str(text).unwrap()).unwrap_err()
    }

    #[test]
    fn unknown_fields_and_type_errors_name_their_path() {
        assert!(err("a: { x: 1, bogus: 2 }").starts_with("field `a.bogus`: unknown field `bogus`"));
        assert!(err("a: { x: 1 }\nlist: [{ x: 1 }, { x: nope }]")
            .starts_with("field `list[1].x`: invalid type"));
        assert!(err("a: { x: 1 }\nzzz: 1").starts_with("field `zzz`: unknown field"));
    }

    #[test]
    fn nested_messages_join_their_paths() {
        assert_eq!(
            nested("faults[2]", "field `std`: bad"),
            "field `faults[2].std`: bad"
        );
        assert_eq!(nested("kind", "bad"), "field `kind`: bad");
        assert_eq!(split("plain"), (None, "plain".into()));
    }
}

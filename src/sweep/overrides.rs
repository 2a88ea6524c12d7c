//! Setting a field of a YAML document by its dotted path (`estimation.particle_filter.particles`).

use serde_yaml::{Mapping, Value};

/// Sets `path` (dot-separated keys) in `doc` to `value`, creating the mappings on the way.
/// Fails when a key on the way holds something other than a mapping.
pub fn set_field(doc: &mut Value, path: &str, value: Value) -> Result<(), String> {
    if path.is_empty() || path.split('.').any(str::is_empty) {
        return Err(format!("`{path}` is not a dotted field path"));
    }
    let mut node = doc;
    let keys: Vec<&str> = path.split('.').collect();
    for (depth, key) in keys.iter().enumerate() {
        if node.is_null() {
            *node = Value::Mapping(Mapping::new());
        }
        let Value::Mapping(map) = node else {
            return Err(format!(
                "`{}` is not a mapping, so `{path}` cannot be set",
                keys[..depth].join(".")
            ));
        };
        let k = Value::String((*key).to_owned());
        if depth + 1 == keys.len() {
            map.insert(k, value);
            return Ok(());
        }
        node = map.entry(k).or_insert(Value::Null);
    }
    unreachable!("the loop returns at the last key")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_nested_fields_and_keeps_the_rest() {
        let mut doc: Value = serde_yaml::from_str("a: { b: 1, c: 2 }\nd: 3\n").unwrap();
        set_field(&mut doc, "a.b", Value::from(10)).unwrap();
        set_field(&mut doc, "e.f.g", Value::from(true)).unwrap();
        let expect: Value =
            serde_yaml::from_str("a: { b: 10, c: 2 }\nd: 3\ne: { f: { g: true } }\n").unwrap();
        assert_eq!(doc, expect);
        assert!(set_field(&mut doc, "d.x", Value::from(1)).is_err());
        assert!(set_field(&mut doc, "a..b", Value::from(1)).is_err());
    }
}

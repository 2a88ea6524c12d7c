//! `extends:`: a scenario built on another. The base is read first (recursively), then the
//! scenario's own fields are laid over it: mappings merge key by key, anything else replaces.

use crate::RallyError;
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

/// Fields that hold file paths, resolved relative to the file that sets them.
const PATH_FIELDS: [&[&str]; 3] = [
    &["track"],
    &["controller", "model"],
    &["estimation", "perception", "onnx", "model"],
];

/// How deep bases may nest.
const MAX_DEPTH: usize = 8;

/// One file of an `extends` chain: its path, text and parsed YAML.
#[derive(Debug, Clone)]
pub struct Layer {
    /// The file.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// Its YAML, with `extends` removed and relative paths made relative to the top file.
    pub value: Value,
}

/// Resolves the `extends` chain of the scenario `text` read from `path`: returns the merged YAML
/// and the layers, top file first.
pub fn resolve(text: &str, path: &Path) -> Result<(Value, Vec<Layer>), RallyError> {
    let mut layers = Vec::new();
    let mut current = (path.to_owned(), text.to_owned());
    let top_dir = path.parent().unwrap_or(Path::new(".")).to_owned();
    loop {
        let (p, t) = current;
        let mut value: Value = serde_yaml::from_str(&t).map_err(|e| RallyError::yaml(&p, &e))?;
        let next = match &mut value {
            Value::Mapping(m) => m.remove("extends"),
            _ => None,
        };
        let dir = p.parent().unwrap_or(Path::new(".")).to_owned();
        if dir != top_dir {
            // Absolute, so that joining with the top file's directory leaves it alone.
            let abs = std::fs::canonicalize(&dir).unwrap_or_else(|_| dir.clone());
            rebase_paths(&mut value, &abs);
        }
        layers.push(Layer {
            path: p.clone(),
            text: t.clone(),
            value,
        });
        let Some(next) = next else { break };
        let Some(rel) = next.as_str() else {
            return Err(RallyError::invalid(
                &p,
                &t,
                "extends",
                "must be the path of a scenario file",
            ));
        };
        let base = dir.join(rel);
        if layers.iter().any(|l| l.path == base) || layers.len() > MAX_DEPTH {
            return Err(RallyError::invalid(
                &p,
                &t,
                "extends",
                format!(
                    "{} extends itself or nests deeper than {MAX_DEPTH}",
                    base.display()
                ),
            ));
        }
        let base_text = std::fs::read_to_string(&base).map_err(|e| {
            RallyError::invalid(
                &p,
                &t,
                "extends",
                format!("cannot read {}: {e}", base.display()),
            )
        })?;
        current = (base, base_text);
    }
    let mut merged = Value::Mapping(Mapping::new());
    for layer in layers.iter().rev() {
        merge(&mut merged, layer.value.clone());
    }
    Ok((merged, layers))
}

/// Lays `over` onto `under`: mappings merge key by key, anything else replaces.
pub fn merge(under: &mut Value, over: Value) {
    match (under, over) {
        (Value::Mapping(u), Value::Mapping(o)) => {
            for (k, v) in o {
                match u.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        u.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

/// Makes the relative path fields of a base file relative to the scenario that extends it.
fn rebase_paths(value: &mut Value, dir: &Path) {
    for field in PATH_FIELDS {
        let node = field.iter().try_fold(&mut *value, |n, key| n.get_mut(*key));
        if let Some(Value::String(s)) = node {
            if Path::new(s.as_str()).is_relative() {
                *s = dir.join(&*s).to_string_lossy().into_owned();
            }
        }
    }
}

/// The layer that sets the dotted `field` (`faults[2].std`; the top file if none does), for
/// naming errors.
pub fn layer_of<'a>(layers: &'a [Layer], field: &str) -> &'a Layer {
    layers
        .iter()
        .find(|l| value_at(&l.value, field).is_some())
        .unwrap_or(&layers[0])
}

/// The node at the dotted `field` of `value`, with `[i]` indexing sequences.
fn value_at<'a>(value: &'a Value, field: &str) -> Option<&'a Value> {
    use tracks::yaml::PathStep;
    tracks::yaml::parse_path(field)
        .into_iter()
        .try_fold(value, |node, step| match step {
            PathStep::Key(k) => node.get(k),
            PathStep::Index(i) => node.get(i),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_layer_that_writes_an_indexed_field() {
        let layer = |name: &str, text: &str| Layer {
            path: name.into(),
            text: text.into(),
            value: serde_yaml::from_str(text).unwrap(),
        };
        let layers = [
            layer("top", "laps: 2\n"),
            layer("base", "faults:\n  - kind: mud\n    friction: 0.3\n"),
        ];
        assert_eq!(
            layer_of(&layers, "faults[0].friction").path,
            Path::new("base")
        );
        assert_eq!(
            layer_of(&layers, "faults[1].friction").path,
            Path::new("top")
        );
        assert_eq!(layer_of(&layers, "laps").path, Path::new("top"));
    }
}

//! The sweep file and its resolution against the base scenario.

use super::grid::GridPoint;
use super::overrides::set_field;
use crate::scenario::Scenario;
use crate::RallyError;
use serde::{Deserialize, Serialize};
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

/// Which seeds every grid point runs with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Seeds {
    /// Seeds 1 to N.
    Count(u64),
    /// These seeds.
    List(Vec<u64>),
}

impl Seeds {
    /// The seeds in order.
    pub fn list(&self) -> Vec<u64> {
        match self {
            Seeds::Count(n) => (1..=*n).collect(),
            Seeds::List(v) => v.clone(),
        }
    }
}

fn default_seeds() -> Seeds {
    Seeds::Count(1)
}

/// A sweep file as written.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Name of the sweep; results go to `<output>/<name>/`. Defaults to the file's stem.
    #[serde(default)]
    pub name: Option<String>,
    /// What the sweep asks.
    #[serde(default)]
    pub description: String,
    /// The base scenario, relative to the sweep file.
    pub base: PathBuf,
    /// Dotted scenario field -> list of values; the grid is their cartesian product, in the
    /// order written (the first key varies slowest).
    pub grid: Mapping,
    /// Seeds every grid point runs with: a count (1..N) or a list.
    #[serde(default = "default_seeds")]
    pub seeds: Seeds,
    /// Fields set on every run (dotted paths, like the grid's keys).
    #[serde(default)]
    pub overrides: Mapping,
    /// Directory under which `<name>/` is written.
    #[serde(default)]
    pub output: Option<PathBuf>,
}

/// A sweep resolved: every grid point's scenario text, checked.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file.
    pub file: SweepFile,
    /// Where it was read from.
    pub path: PathBuf,
    /// Its name.
    pub name: String,
    /// The swept fields in grid order.
    pub keys: Vec<String>,
    /// Every run: grid values times seeds, in index order.
    pub points: Vec<GridPoint>,
    /// The base scenario's path (relative files resolve from its directory).
    pub base_path: PathBuf,
}

impl Sweep {
    /// Reads and checks a sweep file.
    pub fn load(path: &Path) -> Result<Sweep, RallyError> {
        let text = std::fs::read_to_string(path).map_err(|e| RallyError::io(path, e))?;
        Sweep::from_yaml_str(&text, path)
    }

    /// Parses and checks a sweep from YAML text; `path` locates relative files and names errors.
    pub fn from_yaml_str(text: &str, path: &Path) -> Result<Sweep, RallyError> {
        let file: SweepFile = crate::scenario::located::from_yaml_str(text, path)?;
        let invalid = |field: &str, msg: String| located(path, text, field, msg);
        let base_path = path.parent().unwrap_or(Path::new(".")).join(&file.base);
        let base_text = std::fs::read_to_string(&base_path).map_err(|e| {
            invalid(
                "base",
                format!("cannot read the base scenario {}: {e}", base_path.display()),
            )
        })?;
        let base: Value =
            serde_yaml::from_str(&base_text).map_err(|e| RallyError::yaml(&base_path, &e))?;
        let mut keys = Vec::new();
        let mut axes = Vec::new();
        for (k, v) in &file.grid {
            let Some(key) = k.as_str() else {
                return Err(invalid(
                    "grid",
                    format!("keys must be dotted field names, got {k:?}"),
                ));
            };
            let field = format!("grid.{key}");
            let values = match v {
                Value::Sequence(s) if !s.is_empty() => s.clone(),
                _ => return Err(invalid(&field, "must be a non-empty list of values".into())),
            };
            if key == "seed" {
                return Err(invalid(
                    &field,
                    "sweep seeds with `seeds:`, not the grid".into(),
                ));
            }
            keys.push(key.to_owned());
            axes.push(values);
        }
        if keys.is_empty() {
            return Err(invalid("grid", "needs at least one field".into()));
        }
        use crate::limits::{MAX_SEEDS, MAX_SWEEP_RUNS};
        let seed_count = match &file.seeds {
            Seeds::Count(n) => *n,
            Seeds::List(v) => v.len() as u64,
        };
        if seed_count == 0 {
            return Err(invalid("seeds", "needs at least one seed".into()));
        }
        if seed_count > MAX_SEEDS {
            return Err(invalid(
                "seeds",
                format!("{seed_count} seeds exceed the limit of {MAX_SEEDS}"),
            ));
        }
        let runs = axes
            .iter()
            .try_fold(seed_count, |n, a| n.checked_mul(a.len() as u64))
            .filter(|n| *n <= MAX_SWEEP_RUNS);
        if runs.is_none() {
            return Err(invalid(
                "grid",
                format!(
                    "the grid times the seeds exceeds the limit of {MAX_SWEEP_RUNS} runs a sweep"
                ),
            ));
        }
        let seeds = file.seeds.list();
        let name = file.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "sweep".into())
        });
        if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
            return Err(invalid(
                "name",
                format!("`{name}` cannot name a results directory"),
            ));
        }
        let mut points = Vec::new();
        let combos = super::grid::cartesian(&axes);
        for combo in &combos {
            for &seed in &seeds {
                let mut doc = base.clone();
                // Sweep runs keep only their summary unless the sweep asks for more.
                for (k, v) in [("output.trace", false), ("output.plot", false)] {
                    set_field(&mut doc, k, Value::from(v)).map_err(|m| invalid("base", m))?;
                }
                for (k, v) in &file.overrides {
                    let key = k.as_str().unwrap_or_default();
                    set_field(&mut doc, key, v.clone())
                        .map_err(|m| invalid(&format!("overrides.{key}"), m))?;
                }
                for (key, v) in keys.iter().zip(combo) {
                    set_field(&mut doc, key, v.clone())
                        .map_err(|m| invalid(&format!("grid.{key}"), m))?;
                }
                set_field(&mut doc, "seed", Value::from(seed)).map_err(|m| invalid("seeds", m))?;
                let index = points.len();
                set_field(&mut doc, "name", Value::from(format!("{name}-r{index:05}")))
                    .map_err(|m| invalid("base", m))?;
                let scenario_yaml =
                    serde_yaml::to_string(&doc).map_err(|e| invalid("grid", e.to_string()))?;
                // Check every run now, naming the grid value that breaks it.
                if let Err(e) =
                    Scenario::from_yaml_str(&scenario_yaml, &base_path).map_err(|e| what(&e))
                {
                    let values: Vec<String> = keys
                        .iter()
                        .zip(combo)
                        .map(|(k, v)| format!("{k}={}", yaml_scalar(v)))
                        .collect();
                    let field = keys
                        .first()
                        .map(|k| format!("grid.{k}"))
                        .unwrap_or_else(|| "grid".into());
                    return Err(invalid(
                        &field,
                        format!(
                            "the run {} (seed {seed}) is not a valid scenario: {e}",
                            values.join(", ")
                        ),
                    ));
                }
                points.push(GridPoint {
                    index,
                    values: combo.clone(),
                    seed,
                    scenario_yaml,
                });
            }
        }
        Ok(Sweep {
            file,
            path: path.to_owned(),
            name,
            keys,
            points,
            base_path,
        })
    }

    /// The scenario of one run.
    pub fn scenario(&self, point: &GridPoint) -> Result<Scenario, RallyError> {
        Scenario::from_yaml_str(&point.scenario_yaml, &self.base_path)
    }

    /// The directory the sweep writes: `<output>/<name>/` (`out` overrides the file's output).
    pub fn dir(&self, out: Option<&Path>) -> PathBuf {
        out.map(Path::to_owned)
            .or_else(|| self.file.output.clone())
            .unwrap_or_else(|| PathBuf::from("results/sweeps"))
            .join(&self.name)
    }
}

/// An invalid field of the sweep file. Grid and override keys are dotted scenario paths written
/// as one key, so they are found as `key:` under their section rather than walked.
fn located(path: &Path, text: &str, field: &str, message: String) -> RallyError {
    for section in ["grid.", "overrides."] {
        if let Some(key) = field.strip_prefix(section) {
            let head = section.trim_end_matches('.');
            let lines: Vec<&str> = text.lines().collect();
            let start = lines
                .iter()
                .position(|l| l.trim_end() == format!("{head}:"));
            if let Some(at) = start.and_then(|s| {
                (s + 1..lines.len())
                    .find(|&i| lines[i].trim_start().starts_with(&format!("{key}:")))
            }) {
                let column = lines[at].len() - lines[at].trim_start().len() + 1;
                return tracks::FileError::Invalid {
                    path: path.to_owned(),
                    line: at + 1,
                    column,
                    field: field.to_owned(),
                    message,
                }
                .into();
            }
        }
    }
    RallyError::invalid(path, text, field, message)
}

/// What is wrong with a generated run's scenario, without the location in the generated text
/// (which is no file a user can open).
fn what(e: &RallyError) -> String {
    match e {
        RallyError::File(tracks::FileError::Invalid { field, message, .. }) => {
            format!("field `{field}`: {message}")
        }
        RallyError::File(tracks::FileError::Syntax { message, .. }) => message.clone(),
        other => other.to_string(),
    }
}

/// A YAML value as short text on one line (`1600`, `true`, `gl`, `race: 25.0`,
/// `wheel_model: front_axle, wheel_slip_sigma: 10.0`, `[1, 2]`): a table cell or a plot label.
pub fn yaml_scalar(v: &Value) -> String {
    match v {
        // The top-level mapping without braces: a grid value like `{ race: 25.0 }` reads as the
        // field it sets.
        Value::Mapping(m) => flow_entries(m),
        other => yaml_flow(other),
    }
}

/// `v` in YAML's flow style, on one line.
fn yaml_flow(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Mapping(m) => format!("{{ {} }}", flow_entries(m)),
        Value::Sequence(items) => format!(
            "[{}]",
            items.iter().map(yaml_flow).collect::<Vec<_>>().join(", ")
        ),
        Value::Tagged(t) => format!("!{} {}", t.tag, yaml_flow(&t.value)),
        other => serde_yaml::to_string(other)
            .unwrap_or_default()
            .trim()
            .to_owned(),
    }
}

fn flow_entries(m: &serde_yaml::Mapping) -> String {
    m.iter()
        .map(|(k, v)| format!("{}: {}", yaml_flow(k), yaml_flow(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::yaml_scalar;

    fn label(yaml: &str) -> String {
        yaml_scalar(&serde_yaml::from_str(yaml).unwrap())
    }

    #[test]
    fn grid_values_are_labelled_on_one_line() {
        assert_eq!(label("1600"), "1600");
        assert_eq!(label("gl"), "gl");
        assert_eq!(label("{ race: 25.0 }"), "race: 25.0");
        assert_eq!(
            label("{ wheel_model: front_axle, wheel_slip_sigma: 10.0 }"),
            "wheel_model: front_axle, wheel_slip_sigma: 10.0"
        );
        assert_eq!(
            label("{ window: { rows: 35, cols: 25 }, lambda: 30 }"),
            "window: { rows: 35, cols: 25 }, lambda: 30"
        );
        assert_eq!(label("[1, [2, 3]]"), "[1, [2, 3]]");
    }
}

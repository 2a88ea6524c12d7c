//! Property tests of every YAML loader: arbitrary bytes, arbitrary YAML values, and valid files
//! with one field replaced by an arbitrary value give a value or an error, never a panic (and,
//! with the size limits, never an abort).
//!
//! `cargo test --release --test integration fuzz_loaders` runs proptest's default 256 cases a property;
//! `PROPTEST_CASES=1000000 cargo test --release --test integration fuzz_loaders` runs a million.
use proptest::prelude::*;
use rally::scenario::located;
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The valid files each loader reads, the seeds of the shaped cases.
fn valid(name: &str) -> String {
    std::fs::read_to_string(root().join(name)).unwrap()
}

/// Field names of the project's files and a few wrong ones: keys that reach deep into the
/// schemas rather than bouncing off at the top level.
const KEYS: &[&str] = &[
    "track",
    "extends",
    "laps",
    "seeds",
    "seed",
    "duration_s",
    "objective",
    "target_speed_mps",
    "race",
    "estimation",
    "mode",
    "particle_filter",
    "particles",
    "controller",
    "mppi",
    "rate_hz",
    "dt",
    "rollouts",
    "horizon",
    "faults",
    "kind",
    "at",
    "time_s",
    "latency_ms",
    "stage",
    "mud",
    "friction",
    "from_m",
    "to_m",
    "vehicle",
    "chassis",
    "camera",
    "width",
    "height",
    "output",
    "trace_hz",
    "assert",
    "defaults",
    "centreline",
    "barrier",
    "offset",
    "thickness",
    "start",
    "s",
    "map_px_per_m",
    "grid",
    "base",
    "overrides",
    "scenarios",
    "runs",
    "params",
    "mass",
    "bogus",
    "",
];

fn scalar() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        prop_oneof![
            any::<f64>(),
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(-1e300),
            Just(1e12),
            Just(0.0),
            Just(-1.0)
        ]
        .prop_map(Value::from),
        prop::sample::select(KEYS).prop_map(Value::from),
        "[a-z_ ./]{0,12}".prop_map(Value::from),
    ]
}

/// An arbitrary YAML value whose mapping keys are mostly real field names.
fn yaml_value() -> impl Strategy<Value = Value> {
    scalar().prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Sequence),
            prop::collection::vec((prop::sample::select(KEYS), inner), 0..6).prop_map(|kv| {
                let mut m = Mapping::new();
                for (k, v) in kv {
                    m.insert(Value::from(k), v);
                }
                Value::Mapping(m)
            }),
        ]
    })
}

/// A dotted path of up to three keys, some list indices.
fn field_path() -> impl Strategy<Value = Vec<Value>> {
    prop::collection::vec(
        prop_oneof![
            3 => prop::sample::select(KEYS).prop_map(Value::from),
            1 => (0usize..4).prop_map(|i| Value::from(i as u64)),
        ],
        1..4,
    )
}

/// `doc` with the node at `path` replaced by `v` (created along the way where missing).
fn replaced(doc: &Value, path: &[Value], v: Value) -> Value {
    let mut doc = doc.clone();
    let mut node = &mut doc;
    for key in path {
        if let (Value::Sequence(seq), Value::Number(n)) = (&*node, key) {
            if !seq.is_empty() {
                let i = n.as_u64().unwrap_or(0) as usize % seq.len();
                node = &mut node.as_sequence_mut().unwrap()[i];
                continue;
            }
        }
        if !node.is_mapping() {
            *node = Value::Mapping(Mapping::new());
        }
        let m = node.as_mapping_mut().unwrap();
        if !m.contains_key(key) {
            m.insert(key.clone(), Value::Null);
        }
        node = m.get_mut(key).unwrap();
    }
    *node = v;
    doc
}

/// Every loader on one text: each gives Ok or Err, and an Err names the file. (The vehicle and
/// baseline loaders are a file read and `located::from_yaml_str`; the text goes to the latter
/// directly, so that tests running in parallel never share a file.)
fn load_all(text: &str) {
    if let Err(e) =
        rally::scenario::Scenario::from_yaml_str(text, &root().join("scenarios/fuzz.yaml"))
    {
        assert!(e.to_string().contains(".yaml"), "{e}");
    }
    if let Err(e) = tracks::Track::from_yaml_str(text, Path::new("fuzz-track.yaml")) {
        assert!(e.to_string().contains("fuzz-track.yaml"), "{e}");
    }
    if let Err(e) =
        rally::sweep::Sweep::from_yaml_str(text, &root().join("scenarios/sweeps/fuzz.yaml"))
    {
        assert!(e.to_string().contains(".yaml"), "{e}");
    }
    if let Err(e) = rally::identify::ModelFile::from_yaml_str(text, Path::new("fuzz-model.yaml")) {
        assert!(e.to_string().contains("fuzz-model.yaml"), "{e}");
    }
    let file = Path::new("fuzz-file.yaml");
    if let Err(e) = located::from_yaml_str::<sim::VehicleParams>(text, file) {
        assert!(e.to_string().contains("fuzz-file.yaml"), "{e}");
    }
    if let Err(e) = located::from_yaml_str::<rally::suite::Baseline>(text, file) {
        assert!(e.to_string().contains("fuzz-file.yaml"), "{e}");
    }
}

/// A scenario file that extends a shipped one, with `over` laid on top.
fn extending(over: &Value) -> String {
    let mut doc = Mapping::new();
    doc.insert("extends".into(), "gtarf-6ms-pf-oracle.yaml".into());
    let mut top = Value::Mapping(doc);
    if let Value::Mapping(m) = over {
        for (k, v) in m {
            if k.as_str() != Some("extends") {
                top.as_mapping_mut().unwrap().insert(k.clone(), v.clone());
            }
        }
    }
    serde_yaml::to_string(&top).unwrap()
}

/// The shipped network file with the value at `path` (object keys or array indices, taken
/// modulo the length) replaced by `v`.
fn network_with(path: &[u16], v: serde_json::Value) -> String {
    fn set(at: &mut serde_json::Value, path: &[u16], v: serde_json::Value) {
        let Some((step, rest)) = path.split_first() else {
            *at = v;
            return;
        };
        match at {
            serde_json::Value::Object(m) if !m.is_empty() => {
                let key = m.keys().nth(*step as usize % m.len()).unwrap().clone();
                set(m.get_mut(&key).unwrap(), rest, v);
            }
            serde_json::Value::Array(a) if !a.is_empty() => {
                let n = a.len();
                set(&mut a[*step as usize % n], rest, v);
            }
            _ => *at = v,
        }
    }
    let mut doc: serde_json::Value =
        serde_json::from_str(&valid("vehicles/autorally-network.json")).unwrap();
    set(&mut doc, path, v);
    doc.to_string()
}

fn json_scalar() -> impl Strategy<Value = serde_json::Value> {
    prop_oneof![
        Just(serde_json::Value::Null),
        any::<bool>().prop_map(serde_json::Value::from),
        any::<f64>().prop_map(|f| serde_json::json!(f)),
        any::<i64>().prop_map(serde_json::Value::from),
        "[a-z_]{0,12}".prop_map(serde_json::Value::from),
        Just(serde_json::json!([])),
        Just(serde_json::json!([1.0, 2.0])),
        Just(serde_json::json!({})),
    ]
}

proptest! {
    #[test]
    fn network_files_with_one_value_replaced_never_panic(
        path in prop::collection::vec(any::<u16>(), 0..5),
        v in json_scalar(),
    ) {
        let text = network_with(&path, v);
        if let Err(e) = rally::planning_model::network_from_json_str(&text, Path::new("fuzz-net.json")) {
            prop_assert!(e.to_string().contains("fuzz-net.json"), "{}", e);
        }
    }

    #[test]
    fn arbitrary_bytes_as_a_network_file_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        if let Err(e) = rally::planning_model::network_from_json_str(&text, Path::new("fuzz-net.json")) {
            prop_assert!(e.to_string().contains("fuzz-net.json"), "{}", e);
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        load_all(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn arbitrary_yaml_values_never_panic(v in yaml_value()) {
        load_all(&serde_yaml::to_string(&v).unwrap());
    }

    #[test]
    fn extending_files_with_arbitrary_fields_never_panic(v in yaml_value()) {
        let text = extending(&v);
        if let Err(e) = rally::scenario::Scenario::from_yaml_str(&text, &root().join("scenarios/fuzz.yaml")) {
            let e = e.to_string();
            prop_assert!(e.contains(".yaml:"), "{}", e);
        }
    }

    #[test]
    fn valid_files_with_one_field_replaced_never_panic(
        which in 0usize..6,
        path in field_path(),
        v in yaml_value(),
    ) {
        let name = [
            "scenarios/gtarf-6ms-pf-oracle.yaml",
            "scenarios/faults/mud-patch.yaml",
            "tracks/oval.yaml",
            "scenarios/sweeps/particles.yaml",
            "vehicles/autorally-single-track.yaml",
            "scenarios/baselines/ci.yaml",
        ][which];
        let doc: Value = serde_yaml::from_str(&valid(name)).unwrap();
        let text = serde_yaml::to_string(&replaced(&doc, &path, v)).unwrap();
        // Each shaped file is read by its own loader, from beside the file it came from.
        let at = root().join(name);
        match which {
            0 | 1 => { let _ = rally::scenario::Scenario::from_yaml_str(&text, &at); }
            2 => { let _ = tracks::Track::from_yaml_str(&text, &at); }
            3 => { let _ = rally::sweep::Sweep::from_yaml_str(&text, &at); }
            4 => { let _ = rally::identify::ModelFile::from_yaml_str(&text, &at); }
            _ => { let _ = located::from_yaml_str::<rally::suite::Baseline>(&text, &at); }
        }
    }
}

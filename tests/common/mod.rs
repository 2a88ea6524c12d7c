//! Helpers shared by the integration tests.
use rally::scenario::Scenario;
use std::path::Path;

/// A scenario on `track` (a file stem under tracks/) at a 5 m/s target with `seed`, no pictures,
/// plus the YAML lines in `extra`; it resolves paths as a file in scenarios/ would.
pub fn scenario_on(track: &str, seed: u64, extra: &str) -> Scenario {
    let text = format!(
        "track: ../tracks/{track}.yaml\nseed: {seed}\nobjective: {{ target_speed_mps: 5.0 }}\noutput: {{ plot: false }}\n{extra}"
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/test.yaml");
    Scenario::from_yaml_str(&text, &path).unwrap()
}

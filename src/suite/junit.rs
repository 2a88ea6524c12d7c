//! JUnit XML, the test-report format CI systems read: one test case per scenario.

use super::run_suite::SuiteReport;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The suite as JUnit XML.
pub fn junit_xml(r: &SuiteReport) -> String {
    let failures = r.scenarios.iter().filter(|s| !s.passed).count();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<testsuites tests=\"{}\" failures=\"{failures}\" time=\"{:.3}\">\n  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"0\" time=\"{:.3}\">\n",
        r.scenarios.len(),
        r.wall_s,
        escape(&r.suite),
        r.scenarios.len(),
        r.wall_s
    ));
    for sc in &r.scenarios {
        x.push_str(&format!(
            "    <testcase classname=\"rally.{}\" name=\"{}\" time=\"{:.3}\"",
            escape(&r.suite.replace(['/', '\\'], ".")),
            escape(&sc.scenario),
            sc.wall_s
        ));
        if sc.passed {
            x.push_str("/>\n");
            continue;
        }
        let mut lines = Vec::new();
        for run in &sc.runs {
            for f in &run.failed {
                lines.push(format!("seed {}: {f}", run.seed));
            }
        }
        for a in sc.assertions.iter().filter(|a| !a.passed) {
            lines.push(format!("over seeds: {}", a.describe()));
        }
        let first = lines.first().cloned().unwrap_or_default();
        x.push_str(&format!(
            ">\n      <failure message=\"{}\" type=\"assertion\">{}</failure>\n    </testcase>\n",
            escape(&first),
            escape(&lines.join("\n"))
        ));
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}

//! Limits on the sizes a track file decides, and the curvature rule: a file that would need an
//! unbounded allocation, or whose inner edge folds over, is refused with its field and line.
use std::path::Path;
use tracks::{
    FileError, GlobalCostMap, Track, MAX_CONTROL_POINTS, MAX_COSTMAP_CELLS, MAX_EXTENT_M,
    MAX_LENGTH_M,
};

/// A valid track file around `points`, with `extra` lines (such as `map_px_per_m: 1`) before the
/// centreline. The centreline is the last field, one control point per line.
fn track_yaml(points: &[[f64; 2]], width: f64, extra: &str) -> String {
    let mut y = format!(
        "name: t\nwidth: {width}\nfriction: 0.9\nnominal_direction: counter_clockwise\n\
         barrier: {{ height: 0.5, offset: 0.35 }}\nstart: {{ s: 0 }}\n{extra}centreline:\n"
    );
    for p in points {
        y.push_str(&format!("  - [{}, {}]\n", p[0], p[1]));
    }
    y
}

/// `n` points evenly around a circle of `radius`, counter-clockwise.
fn circle(radius: f64, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            [radius * a.cos(), radius * a.sin()]
        })
        .collect()
}

/// The 1-based line of control point `i` in a file written by [`track_yaml`].
fn line_of_point(yaml: &str, i: usize) -> usize {
    yaml.lines().position(|l| l == "centreline:").unwrap() + 2 + i
}

/// The parts of a refusal: (line, column, field, message).
fn refusal(yaml: &str) -> (usize, usize, String, String) {
    match Track::from_yaml_str(yaml, Path::new("big.yaml")) {
        Err(FileError::Invalid {
            line,
            column,
            field,
            message,
            ..
        }) => (line, column, field, message),
        Err(e) => panic!("not a located refusal: {e}"),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn a_track_a_billion_metres_across_is_refused_naming_the_point_and_the_limit() {
    // The file: before the limit, sampling this centreline asked for 2.5 TB and
    // aborted the process instead of returning an error.
    let y = track_yaml(&[[0.0, 0.0], [1e9, 0.0], [1e9, 1e9], [0.0, 1e9]], 3.0, "");
    let (line, column, field, message) = refusal(&y);
    assert_eq!(field, "centreline[1]");
    assert_eq!((line, column), (line_of_point(&y, 1), 3));
    assert!(
        message.contains("1000000000 m") && message.contains(&format!("{MAX_EXTENT_M} m")),
        "{message}"
    );
}

#[test]
fn a_centreline_longer_than_the_limit_is_refused_before_it_is_sampled() {
    // 6 km square: within the extent limit, but its control polygon alone is 24 km.
    let side = 6000.0;
    let y = track_yaml(
        &[[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]],
        3.0,
        "map_px_per_m: 1\n",
    );
    let (_, _, field, message) = refusal(&y);
    assert_eq!(field, "centreline");
    assert!(
        message.contains("at least 24000 m") && message.contains(&format!("{MAX_LENGTH_M} m")),
        "{message}"
    );
}

#[test]
fn a_large_track_within_every_limit_loads_and_projects() {
    // 18.8 km of centreline, 6 km across, its cost map 36 M cells at 1 px/m: near every limit
    // at once, and the projection grid must still be right (its cells grow on such a track).
    let r = 3000.0;
    let y = track_yaml(&circle(r, 400), 3.0, "map_px_per_m: 1\n");
    let t = Track::from_yaml_str(&y, Path::new("big.yaml")).unwrap();
    let c = t.centreline();
    assert!(
        (c.length() - std::f64::consts::TAU * r).abs() < 1.0,
        "{}",
        c.length()
    );
    assert!(c.length() < MAX_LENGTH_M);
    for s in [0.3, 4321.0, 12345.6] {
        let p = c.point_at(s);
        let n = c.tangent_at(s);
        let proj = c.project([p[0] - n[1], p[1] + n[0]]);
        assert!((proj.s - s).abs() < 0.05, "s {s} -> {}", proj.s);
        assert!(
            (proj.lateral - 1.0).abs() < 0.01,
            "lateral {}",
            proj.lateral
        );
    }
}

#[test]
fn a_cost_map_over_the_cell_limit_is_refused_at_map_px_per_m() {
    // 300 m across: 10 M cells at 10 px/m is fine, 1 G cells at 100 px/m is not.
    let points = circle(150.0, 64);
    let fine = track_yaml(&points, 3.0, "map_px_per_m: 10\n");
    Track::from_yaml_str(&fine, Path::new("big.yaml")).unwrap();
    let y = track_yaml(&points, 3.0, "map_px_per_m: 100\n");
    let (line, _, field, message) = refusal(&y);
    assert_eq!(field, "map_px_per_m");
    assert_eq!(line, 7);
    assert!(
        message.contains(&format!("limit of {MAX_COSTMAP_CELLS}")),
        "{message}"
    );
}

#[test]
#[should_panic(expected = "MAX_COSTMAP_CELLS")]
fn a_cost_map_finer_than_the_limit_chosen_in_code_panics_instead_of_aborting() {
    let oval = Track::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("oval.yaml")).unwrap();
    GlobalCostMap::from_track_at(&oval, 10_000.0);
}

#[test]
fn more_control_points_than_the_limit_are_refused() {
    // 1 km radius: the points are 0.6 m apart, so only their number is wrong.
    let at_limit = track_yaml(
        &circle(1000.0, MAX_CONTROL_POINTS),
        3.0,
        "map_px_per_m: 1\n",
    );
    Track::from_yaml_str(&at_limit, Path::new("big.yaml")).unwrap();
    let over = track_yaml(
        &circle(1000.0, MAX_CONTROL_POINTS + 1),
        3.0,
        "map_px_per_m: 1\n",
    );
    let (line, _, field, message) = refusal(&over);
    assert_eq!(field, "centreline");
    assert_eq!(line, line_of_point(&over, 0) - 1);
    assert!(
        message.contains(&format!("{} control points", MAX_CONTROL_POINTS + 1))
            && message.contains(&format!("limit of {MAX_CONTROL_POINTS}")),
        "{message}"
    );
}

#[test]
fn a_centreline_bending_tighter_than_its_half_width_and_barrier_is_refused() {
    // From the issue: the kink around [7, 12.6] turns with a radius of about 0.3 m while the
    // track needs 1.7 + 0.35 + 0.2 = 2.25 m; the inner edge and barrier folded over.
    let points = [
        [0.0, 0.0],
        [10.0, 0.0],
        [20.0, 0.0],
        [24.0, 6.0],
        [20.0, 12.0],
        [12.0, 13.0],
        [8.0, 14.0],
        [7.0, 12.6],
        [5.0, 14.5],
        [0.0, 12.0],
        [-4.0, 6.0],
    ];
    let y = track_yaml(&points, 3.4, "");
    let (line, column, field, message) = refusal(&y);
    let i: usize = field
        .strip_prefix("centreline[")
        .and_then(|f| f.strip_suffix(']'))
        .and_then(|i| i.parse().ok())
        .unwrap_or_else(|| panic!("field {field}"));
    assert!((6..=8).contains(&i), "near the kink, not at point {i}");
    assert_eq!((line, column), (line_of_point(&y, i), 3));
    assert!(
        message.contains("bends with a radius of")
            && message.contains(&format!("near control point {i}"))
            && message.contains("(2.25 m)")
            && message.contains("fold over"),
        "{message}"
    );
}

#[test]
fn every_shipped_track_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut loaded = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            Track::load(&path).unwrap_or_else(|e| panic!("{e}"));
            loaded += 1;
        }
    }
    assert!(loaded >= 2, "found {loaded} tracks");
}

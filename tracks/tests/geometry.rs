//! Geometry of the centreline, progress, cost maps and validation of track files.
use proptest::prelude::*;
use std::path::Path;
use tracks::{Direction, GlobalCostMap, LocalMapSpec, ProgressTracker, Track, TrackError};

fn gtarf() -> Track {
    Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/gtarf.yaml")).unwrap()
}

/// A stadium: two straights of `straight` metres joined by half circles of radius `r`.
fn stadium_yaml(straight: f64, r: f64, width: f64) -> String {
    let mut pts = Vec::new();
    let n_s = (straight / 2.0) as usize;
    for i in 0..n_s {
        pts.push((i as f64 * straight / n_s as f64, 0.0));
    }
    for i in 0..12 {
        let a = -std::f64::consts::FRAC_PI_2 + i as f64 / 12.0 * std::f64::consts::PI;
        pts.push((straight + r * a.cos(), r + r * a.sin()));
    }
    for i in 0..n_s {
        pts.push((straight - i as f64 * straight / n_s as f64, 2.0 * r));
    }
    for i in 0..12 {
        let a = std::f64::consts::FRAC_PI_2 + i as f64 / 12.0 * std::f64::consts::PI;
        pts.push((r * a.cos(), r + r * a.sin()));
    }
    let mut y = format!("name: stadium\nwidth: {width}\nfriction: 0.9\nnominal_direction: counter_clockwise\nbarrier: {{ height: 0.5, offset: 0.3 }}\nstart: {{ s: 5.0 }}\ncentreline:\n");
    for (x, yy) in pts {
        y.push_str(&format!("  - [{x:.4}, {yy:.4}]\n"));
    }
    y
}

fn err_of(yaml: &str) -> TrackError {
    Track::from_yaml_str(yaml, Path::new("bad.yaml")).unwrap_err()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn projection_inverts_point_at_s(s in 0.0f64..184.0, f in -0.95f64..0.95) {
        let t = gtarf();
        let c = t.centreline();
        let p = c.point_at(s);
        let n = c.tangent_at(s);
        let d = f * c.width_at(s) / 2.0;
        let q = [p[0] - n[1] * d, p[1] + n[0] * d];
        let proj = c.project(q);
        let ds = (proj.s - c.wrap(s)).abs();
        // The centreline is a polyline of 5 cm chords: on the inside of the tightest bends an
        // offset point's projection may move along by up to about one chord.
        prop_assert!(ds.min(c.length() - ds) < 0.05, "s {} -> {}", s, proj.s);
        prop_assert!((proj.lateral - d).abs() < 0.01, "lateral {} -> {}", d, proj.lateral);
    }

    #[test]
    fn cost_is_in_range_everywhere(x in -20.0f64..60.0, y in -20.0f64..45.0) {
        let t = gtarf();
        let map = GlobalCostMap::from_track_at(&t, 2.0);
        let v = map.value(x, y);
        prop_assert!((0.0..=1.0).contains(&v));
    }

    #[test]
    fn progress_accumulates_in_either_direction(steps in proptest::collection::vec(0.0f64..0.5, 1..400), backwards in any::<bool>()) {
        let len = 100.0;
        let sign = if backwards { -1.0 } else { 1.0 };
        let mut tr = ProgressTracker::new(len, 10.0, sign, 2.0);
        let mut s = 10.0;
        let mut total = 0.0;
        for d in &steps {
            s = (s + sign * d).rem_euclid(len);
            tr.update(s);
            total += d;
        }
        prop_assert!((tr.progress() - total).abs() < 1e-6);
    }
}

#[test]
fn arc_length_of_a_circle_is_two_pi_r() {
    let n = 32;
    let r = 12.0;
    let mut y = String::from("name: c\nwidth: 3\nfriction: 0.9\nnominal_direction: counter_clockwise\nbarrier: { height: 0.5, offset: 0.3 }\nstart: { s: 0 }\ncentreline:\n");
    for i in 0..n {
        let a = i as f64 / n as f64 * std::f64::consts::TAU;
        y.push_str(&format!("  - [{}, {}]\n", r * a.cos(), r * a.sin()));
    }
    let t = Track::from_yaml_str(&y, Path::new("c.yaml")).unwrap();
    let l = t.centreline().length();
    assert!(
        (l - std::f64::consts::TAU * r).abs() < 0.01 * r,
        "length {l}"
    );
    assert!(
        (t.centreline().curvature_at(3.0) - 1.0 / r).abs() < 0.01,
        "curvature {}",
        t.centreline().curvature_at(3.0)
    );
    assert_eq!(t.forward_direction(), Direction::CounterClockwise);
}

#[test]
fn shipped_tracks_have_the_reference_figures() {
    let g = gtarf();
    let c = g.centreline();
    assert!(
        (175.0..195.0).contains(&c.length()),
        "gtarf length {}",
        c.length()
    );
    assert!(c.min_width() > 2.9 && c.max_width() < 4.8);
    let oval = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/oval.yaml")).unwrap();
    assert!((65.0..75.0).contains(&oval.centreline().length()));
}

#[test]
fn cost_is_exact_at_known_points() {
    let t = gtarf();
    let map = GlobalCostMap::from_track(&t);
    let c = t.centreline();
    for s in [3.0, 50.0, 101.0, 150.0] {
        let p = c.point_at(s);
        let n = c.tangent_at(s);
        let half = c.width_at(s) / 2.0;
        let at = |f: f64| map.value(p[0] - n[1] * f * half, p[1] + n[0] * f * half);
        assert!(at(0.0) < 0.06, "centre {}", at(0.0));
        assert!((at(0.5) - 0.5).abs() < 0.05, "half way {}", at(0.5));
        assert!((at(1.3) - 1.0).abs() < 1e-6, "beyond the edge {}", at(1.3));
    }
}

#[test]
fn local_slice_of_a_straight_matches_its_analytic_map() {
    let t = Track::from_yaml_str(&stadium_yaml(40.0, 8.0, 4.0), Path::new("stadium.yaml")).unwrap();
    let map = GlobalCostMap::from_track(&t);
    let spec = LocalMapSpec::SMALL;
    // On the bottom straight, 1.0 m left of the centre, heading along it (+x).
    let slice = map.local_slice(&spec, [12.0, 1.0, 0.0]);
    let mut worst: f64 = 0.0;
    for r in 0..spec.rows {
        for col in 0..spec.cols {
            let (fwd, left) = spec.pixel_offset(r, col);
            assert!(fwd > 0.0 && fwd < 7.0 && left.abs() < 2.5);
            let lateral = 1.0 + left;
            let analytic = (lateral.abs() / 2.0).min(1.0);
            worst = worst.max((slice[r * spec.cols + col] as f64 - analytic).abs());
        }
    }
    assert!(worst < 0.03, "worst pixel error {worst}");
    // Row 0 is the far edge, column 0 the vehicle's left: the left columns are off the track.
    assert!(slice[0] > 0.99 && slice[spec.cols - 1] < 0.9);
}

#[test]
fn too_few_points_is_an_error_with_a_line() {
    let e = err_of("name: x\nwidth: 3\nfriction: 0.9\nnominal_direction: clockwise\nbarrier: { height: 0.5, offset: 0.3 }\nstart: { s: 0 }\ncentreline:\n  - [0, 0]\n  - [10, 0]\n  - [5, 5]\n");
    let msg = e.to_string();
    assert!(
        msg.contains("bad.yaml:7:1") && msg.contains("centreline") && msg.contains("at least 4"),
        "{msg}"
    );
}

#[test]
fn a_self_intersecting_centreline_is_an_error() {
    // A figure of eight.
    let mut y = String::from("name: x\nwidth: 3\nfriction: 0.9\nnominal_direction: clockwise\nbarrier: { height: 0.5, offset: 0.3 }\nstart: { s: 0 }\ncentreline:\n");
    for i in 0..24 {
        let a = i as f64 / 24.0 * std::f64::consts::TAU;
        y.push_str(&format!(
            "  - [{}, {}]\n",
            30.0 * a.sin(),
            15.0 * (2.0 * a).sin()
        ));
    }
    let msg = err_of(&y).to_string();
    assert!(msg.contains("crosses itself"), "{msg}");
    assert!(msg.contains("centreline["), "{msg}");
}

#[test]
fn narrow_width_and_negative_friction_are_errors_naming_their_field() {
    let base = stadium_yaml(40.0, 8.0, 4.0);
    let narrow = base.replace("width: 4", "width: 0.5");
    let msg = err_of(&narrow).to_string();
    assert!(
        msg.contains("bad.yaml:2:1") && msg.contains("`width`"),
        "{msg}"
    );
    let slippery = base.replace("friction: 0.9", "friction: -0.2");
    let msg = err_of(&slippery).to_string();
    assert!(
        msg.contains("bad.yaml:3:1") && msg.contains("`friction`") && msg.contains("positive"),
        "{msg}"
    );
}

#[test]
fn unknown_fields_and_wrong_types_are_errors_with_line_and_column() {
    let base = stadium_yaml(40.0, 8.0, 4.0);
    let msg = err_of(&base.replace("friction: 0.9", "fricton: 0.9")).to_string();
    assert!(
        msg.contains("bad.yaml:3:") && msg.contains("fricton"),
        "{msg}"
    );
    let msg = err_of(&base.replace("width: 4", "width: wide")).to_string();
    assert!(
        msg.contains("bad.yaml:2:") && msg.contains("width"),
        "{msg}"
    );
}

#[test]
fn a_missing_file_names_the_file() {
    let msg = Track::load("no/such/track.yaml").unwrap_err().to_string();
    assert!(msg.contains("no/such/track.yaml"), "{msg}");
}

#[test]
fn friction_patches_cover_their_stretch_and_may_wrap() {
    let base = stadium_yaml(40.0, 8.0, 4.0);
    let len = Track::from_yaml_str(&base, Path::new("s.yaml"))
        .unwrap()
        .centreline()
        .length();
    let with = base.replace(
        "start: { s: 5.0 }",
        &format!("start: {{ s: 5.0 }}\npatches:\n  - {{ name: mud, from_s: 10, to_s: 20, friction: 0.4 }}\n  - {{ name: gravel, from_s: {}, to_s: {}, friction: 0.6 }}", len - 3.0, len + 2.0),
    );
    let t = Track::from_yaml_str(&with, Path::new("s.yaml")).unwrap();
    assert_eq!(t.friction_at(15.0), 0.4);
    assert_eq!(t.friction_at(9.9), 0.9);
    assert_eq!(t.friction_at(20.1), 0.9);
    assert_eq!(t.friction_at(len - 1.0), 0.6, "before the line");
    assert_eq!(t.friction_at(1.0), 0.6, "wrapped past the line");
    assert_eq!(t.friction_at(3.0), 0.9);
}

#[test]
fn every_cell_of_the_cost_map_is_the_exact_cost_of_its_point() {
    // The raster skips the projection where the grid shows no segment within the widest
    // half-width: that shortcut must give what the projection gives, on a shipped track and on
    // a generated one, and it must be taken for most of the raster (off the track).
    let spec = tracks::generate::GenerateSpec {
        seed: 3,
        ..Default::default()
    };
    let tracks = [gtarf(), tracks::generate::generate(&spec).unwrap().track];
    for t in &tracks {
        let map = GlobalCostMap::from_track(t);
        let reach = t.centreline().max_width() / 2.0;
        let mut skipped = 0;
        for r in 0..map.height {
            for c in 0..map.width {
                let p = [
                    map.origin_x + c as f64 / map.px_per_m,
                    map.origin_y + r as f64 / map.px_per_m,
                ];
                let exact = tracks::track_cost(t, p) as f32;
                let cell = map.data[r * map.width + c];
                assert_eq!(cell.to_bits(), exact.to_bits(), "cell ({c}, {r})");
                skipped += t.centreline().is_farther_than(p, reach) as usize;
            }
        }
        assert!(
            skipped > map.data.len() / 2,
            "{skipped} of {}",
            map.data.len()
        );
    }
}

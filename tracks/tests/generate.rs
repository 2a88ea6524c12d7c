//! The track generator: every seed gives a valid closed track within the rules, the same one
//! every time.

use tracks::generate::{generate, longest_straight, GenerateSpec, MAX_STRAIGHT_M, MIN_RADIUS_M};

#[test]
fn a_hundred_seeds_all_give_valid_tracks_within_the_rules() {
    let mut attempts = 0;
    for seed in 1..=100 {
        let spec = GenerateSpec {
            seed,
            ..GenerateSpec::default()
        };
        let g = generate(&spec).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        attempts += g.attempts;
        let c = g.track.centreline();
        // Loaded by the validator (self-intersection, bends, overlaps) and within the rules.
        assert!(
            (c.length() - spec.length_m).abs() < 0.2 * spec.length_m,
            "seed {seed}: {:.1} m",
            c.length()
        );
        assert!(
            c.min_width() >= 2.8 - 1e-9 && c.max_width() <= 4.6 + 1e-9,
            "seed {seed}: width {:.3}..{:.3}",
            c.min_width(),
            c.max_width()
        );
        assert!(
            longest_straight(&g.track) <= MAX_STRAIGHT_M + 0.5,
            "seed {seed}"
        );
        let n = (c.length() / 0.1) as usize;
        let tightest = (0..n)
            .map(|i| 1.0 / c.curvature_at(i as f64 * 0.1).abs().max(1e-9))
            .fold(f64::INFINITY, f64::min);
        assert!(
            tightest >= 0.9 * MIN_RADIUS_M,
            "seed {seed}: radius {tightest:.2} m"
        );
        // The file written is the track loaded.
        let text = serde_yaml::to_string(&g.file).unwrap();
        let again = tracks::Track::from_yaml_str(&text, "again.yaml").unwrap();
        assert_eq!(again.centreline().length(), c.length());
    }
    assert!(attempts < 100 * 200, "{attempts} attempts for 100 seeds");
}

#[test]
fn the_same_seed_gives_the_same_track_and_another_seed_another() {
    let file = |seed| {
        let g = generate(&GenerateSpec {
            seed,
            ..GenerateSpec::default()
        })
        .unwrap();
        serde_yaml::to_string(&g.file).unwrap()
    };
    assert_eq!(file(7), file(7));
    assert_ne!(file(7), file(8));
}

#[test]
fn bad_settings_are_refused_with_the_setting_named() {
    let e = generate(&GenerateSpec {
        length_m: 10.0,
        ..GenerateSpec::default()
    })
    .err()
    .unwrap();
    assert!(e.to_string().contains("length_m"), "{e}");
    let e = generate(&GenerateSpec {
        width_m: [4.0, 3.0],
        ..GenerateSpec::default()
    })
    .err()
    .unwrap();
    assert!(e.to_string().contains("width_m"), "{e}");
}

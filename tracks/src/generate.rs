//! Generated tracks: valid closed circuits, deterministic in a seed, for testing the stack on
//! tracks it has never seen.
//!
//! A random star-shaped polygon (corners at sorted random angles and radii), some edges pushed
//! in or out at their middle (S curves, chicanes, hairpins where the push makes a corner turn
//! back), scaled to the length asked for; every corner is then rounded with a circular arc of a
//! random radius that fits its edges (hairpins down to [`MIN_RADIUS_M`], sweepers up to 14 m),
//! and the edges left between arcs are the straights. The width varies smoothly between the
//! bounds, narrowed in bends too tight for it. A candidate that breaks a rule (straight too
//! long, a bend too tight, the validator's self-intersection and overlap checks) is dropped and
//! the next attempt of the same seed is drawn, so the result depends on the seed alone.

use crate::{BarrierSpec, Direction, StartSpec, TerrainSpec, Track, TrackFile};
use std::f64::consts::{PI, TAU};

/// Tightest centreline radius a generated bend has, m.
pub const MIN_RADIUS_M: f64 = 2.5;
/// Longest straight, m.
pub const MAX_STRAIGHT_M: f64 = 35.0;
/// Attempts per seed before giving up.
const ATTEMPTS: u64 = 400;

/// What to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct GenerateSpec {
    /// The seed: the same seed gives the same track.
    pub seed: u64,
    /// Length of the centreline, m (within about 10%).
    pub length_m: f64,
    /// Narrowest and widest track, m.
    pub width_m: [f64; 2],
    /// How twisty, 0 (a rounded polygon) to 1 (many S curves and hairpins).
    pub twist: f64,
}

impl Default for GenerateSpec {
    fn default() -> Self {
        GenerateSpec {
            seed: 1,
            length_m: 150.0,
            width_m: [2.8, 4.6],
            twist: 0.6,
        }
    }
}

/// Why no track was generated.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GenerateError {
    /// A setting is out of range.
    #[error("track generator: `{field}` {message}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// No attempt gave a valid track.
    #[error("track generator: no valid track for seed {seed} in {attempts} attempts")]
    NoTrack {
        /// The seed.
        seed: u64,
        /// Attempts made.
        attempts: u64,
    },
}

/// A small counter-based random stream (SplitMix64): the same seed, the same numbers.
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A generated track: the file and the loaded track.
pub struct Generated {
    /// The track file (write it with `serde_yaml`).
    pub file: TrackFile,
    /// The track, validated.
    pub track: Track,
    /// Attempts it took.
    pub attempts: u64,
}

/// Generates the track of `spec`.
pub fn generate(spec: &GenerateSpec) -> Result<Generated, GenerateError> {
    let bad = |field: &'static str, message: String| Err(GenerateError::Setting { field, message });
    if !(spec.length_m >= 60.0 && spec.length_m <= 1000.0) {
        return bad(
            "length_m",
            format!("must be in 60..1000 m, got {}", spec.length_m),
        );
    }
    let [w0, w1] = spec.width_m;
    if !(w0 >= 1.5 && w1 >= w0 && w1 <= 8.0) {
        return bad(
            "width_m",
            format!("must be a range within 1.5..8 m, got {w0}..{w1}"),
        );
    }
    if !(0.0..=1.0).contains(&spec.twist) {
        return bad("twist", format!("must be in 0..1, got {}", spec.twist));
    }
    let [w0, w1] = spec.width_m;
    for attempt in 0..ATTEMPTS {
        let mut rng = Stream(spec.seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ attempt);
        // Hairpin fjords fail the overlap checks often: the later half of the attempts goes
        // without them, so that every seed gives a track.
        if let Some(file) = candidate(spec, &mut rng, attempt < ATTEMPTS / 2) {
            let text = serde_yaml::to_string(&file).expect("a track file serialises");
            if let Ok(track) = Track::from_yaml_str(&text, format!("generated-{}.yaml", spec.seed))
            {
                if longest_straight(&track) <= MAX_STRAIGHT_M + 0.5
                    && tightest_radius(&track) >= 0.9 * MIN_RADIUS_M
                    && track.centreline().min_width() >= w0
                    && track.centreline().max_width() <= w1
                {
                    return Ok(Generated {
                        file,
                        track,
                        attempts: attempt + 1,
                    });
                }
            }
        }
    }
    Err(GenerateError::NoTrack {
        seed: spec.seed,
        attempts: ATTEMPTS,
    })
}

/// The tightest radius of the centreline, m (sampled every 10 cm): the spline through the
/// control points may bend a little tighter than the arcs they were placed on.
pub fn tightest_radius(track: &Track) -> f64 {
    let c = track.centreline();
    let n = (c.length() / 0.1) as usize;
    (0..n)
        .map(|i| 1.0 / c.curvature_at(i as f64 * 0.1).abs().max(1e-9))
        .fold(f64::INFINITY, f64::min)
}

/// The longest stretch of the centreline with a radius above 60 m, m.
pub fn longest_straight(track: &Track) -> f64 {
    let c = track.centreline();
    let step = 0.25;
    let n = (c.length() / step) as usize;
    let (mut run, mut best) = (0.0f64, 0.0f64);
    // Twice round, so that a straight through the start counts whole.
    for i in 0..2 * n {
        if c.curvature_at((i % n) as f64 * step).abs() < 1.0 / 60.0 {
            run += step;
            best = best.max(run);
        } else {
            run = 0.0;
        }
    }
    best.min(c.length())
}

fn candidate(spec: &GenerateSpec, rng: &mut Stream, fjords: bool) -> Option<TrackFile> {
    // Corners of a star-shaped polygon, counter-clockwise.
    let n = 6 + (rng.next() % 6) as usize;
    let mut angles: Vec<f64> = (0..n)
        .map(|k| (k as f64 + rng.uniform(-0.3, 0.3)) * TAU / n as f64)
        .collect();
    angles.sort_by(f64::total_cmp);
    let mut pts: Vec<[f64; 2]> = angles
        .iter()
        .map(|a| {
            // Some corners far in: a notch whose two sides make a hairpin and an S curve.
            let r = if rng.uniform(0.0, 1.0) < 0.1 + 0.3 * spec.twist {
                rng.uniform(0.2, 0.4)
            } else {
                rng.uniform(0.6, 1.0)
            };
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    // Push some edges in or out at their middle: S curves, chicanes, hairpins.
    let mut pushed = Vec::with_capacity(2 * n);
    for i in 0..n {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        pushed.push(a);
        if rng.uniform(0.0, 1.0) < 0.35 + 0.5 * spec.twist {
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dy);
            let push = rng.uniform(-0.6, 0.3) * spec.twist.max(0.15) * len;
            let f = rng.uniform(0.35, 0.65);
            // Left normal of a counter-clockwise polygon points inwards.
            pushed.push([
                a[0] + f * dx - dy / len * push,
                a[1] + f * dy + dx / len * push,
            ]);
        }
    }
    pts = pushed;
    // Scale the polygon to about the length asked for (the arcs shorten it a little).
    let perimeter: f64 = (0..pts.len())
        .map(|i| dist(pts[i], pts[(i + 1) % pts.len()]))
        .sum();
    let scale = 1.08 * spec.length_m / perimeter;
    for p in &mut pts {
        p[0] *= scale;
        p[1] *= scale;
    }
    // Hairpins: on some long edges a fjord into the inside, in along the edge's inward
    // normal, a short edge across (its two corners round into the hairpin) and back out.
    let hairpins = (0.2 + 0.6 * spec.twist) * rng.uniform(0.0, 1.0);
    let mut with_fjords = Vec::with_capacity(pts.len() + 8);
    for i in 0..pts.len() {
        let a = pts[i];
        let b = pts[(i + 1) % pts.len()];
        with_fjords.push(a);
        let len = dist(a, b);
        let r = rng.uniform(MIN_RADIUS_M + 0.2, 4.5);
        let across = 2.4 * r;
        let depth = rng.uniform(6.0, 14.0);
        if fjords && len >= across + 6.0 && rng.uniform(0.0, 1.0) < hairpins {
            let (ux, uy) = ((b[0] - a[0]) / len, (b[1] - a[1]) / len);
            // Inward: the left normal of a counter-clockwise polygon.
            let (nx, ny) = (-uy, ux);
            let at = rng.uniform(3.0, len - across - 3.0);
            let p1 = [a[0] + at * ux, a[1] + at * uy];
            let p4 = [p1[0] + across * ux, p1[1] + across * uy];
            with_fjords.push(p1);
            with_fjords.push([p1[0] + depth * nx, p1[1] + depth * ny]);
            with_fjords.push([p4[0] + depth * nx, p4[1] + depth * ny]);
            with_fjords.push(p4);
        }
    }
    pts = with_fjords;
    let m = pts.len();
    // A signed polygon must still run counter-clockwise.
    let area: f64 = (0..m)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % m]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum();
    if area <= 0.0 {
        return None;
    }
    let [w0, w1] = spec.width_m;
    let beyond = 0.35 + 0.2;
    // Round each corner: radius within what its edges allow.
    let mut arcs = Vec::with_capacity(m);
    for i in 0..m {
        let prev = pts[(i + m - 1) % m];
        let here = pts[i];
        let next = pts[(i + 1) % m];
        let h_in = heading(prev, here);
        let h_out = heading(here, next);
        let turn = wrap(h_out - h_in);
        if turn.abs() < 1e-3 {
            return None;
        }
        let half = 0.5 * turn.abs();
        // The tangent length may take at most 45% of either edge.
        let room = 0.45 * dist(prev, here).min(dist(here, next));
        let r_max = (room / half.tan()).min(14.0);
        let r_min = MIN_RADIUS_M.max(0.5 * w0 + beyond + 0.2);
        if r_max < r_min {
            return None;
        }
        // Tight turns (hairpins) draw small radii, gentle ones sweepers.
        let r = rng.uniform(
            r_min,
            r_max
                .min(r_min + 10.0 * (1.0 - 0.6 * spec.twist))
                .max(r_min),
        );
        arcs.push((here, h_in, turn, r));
    }
    // Control points: straights every 2.5 m, arcs every 12 degrees.
    let mut centre: Vec<[f64; 2]> = Vec::new();
    let mut radius_at: Vec<f64> = Vec::new();
    for i in 0..m {
        let (corner, h_in, turn, r) = arcs[i];
        let t = r * (0.5 * turn.abs()).tan();
        let start = [corner[0] - t * h_in.cos(), corner[1] - t * h_in.sin()];
        let side = turn.signum();
        let centre_of = [
            start[0] - side * r * h_in.sin(),
            start[1] + side * r * h_in.cos(),
        ];
        let k = ((turn.abs() / (12f64).to_radians()).ceil() as usize).max(2);
        for j in 0..k {
            let h = h_in + turn * j as f64 / k as f64;
            centre.push([
                centre_of[0] + side * r * h.sin(),
                centre_of[1] - side * r * h.cos(),
            ]);
            radius_at.push(r);
        }
        // The straight to the next arc's start.
        let (next_corner, next_h_in, next_turn, next_r) = arcs[(i + 1) % m];
        let h_out = h_in + turn;
        let end = [corner[0] + t * h_out.cos(), corner[1] + t * h_out.sin()];
        let t_next = next_r * (0.5 * next_turn.abs()).tan();
        let next_start = [
            next_corner[0] - t_next * next_h_in.cos(),
            next_corner[1] - t_next * next_h_in.sin(),
        ];
        let len = dist(end, next_start);
        if len > MAX_STRAIGHT_M {
            return None;
        }
        let k = (len / 2.5).ceil() as usize;
        for j in 0..k {
            let f = j as f64 / k as f64;
            centre.push([
                end[0] + f * (next_start[0] - end[0]),
                end[1] + f * (next_start[1] - end[1]),
            ]);
            radius_at.push(f64::INFINITY);
        }
    }
    // Width: a smooth random wave between the bounds, narrowed where a bend needs it.
    let phase = rng.uniform(0.0, TAU);
    let waves = 2.0 + (rng.next() % 3) as f64;
    let count = centre.len();
    let points: Vec<Vec<f64>> = centre
        .iter()
        .zip(&radius_at)
        .enumerate()
        .map(|(i, (p, r))| {
            let u = i as f64 / count as f64;
            let wave = 0.5 + 0.5 * (waves * TAU * u + phase).sin();
            // 5 cm inside the bounds: the width between control points is a spline too.
            let (lo, hi) = (w0 + 0.05, w1 - 0.05);
            let w = (lo + (hi - lo) * wave)
                .min(2.0 * (r - beyond - 0.2))
                .max(lo);
            vec![round(p[0]), round(p[1]), round(w)]
        })
        .collect();
    // The start line on the longest straight run of control points, in its middle.
    let (mut best, mut best_at, mut run, mut run_start) = (0usize, 0usize, 0usize, 0usize);
    for i in 0..2 * count {
        if radius_at[i % count].is_infinite() {
            if run == 0 {
                run_start = i;
            }
            run += 1;
            if run > best {
                best = run;
                best_at = run_start;
            }
        } else {
            run = 0;
        }
    }
    let start_index = (best_at + best / 2) % count;
    let start_s: f64 = (0..start_index)
        .map(|i| dist(centre[i], centre[i + 1]))
        .sum();
    Some(TrackFile {
        name: format!("generated-{}", spec.seed),
        description: format!(
            "Generated by `rally track generate --seed {} --length {} --width-min {} --width-max {} --twist {}`.",
            spec.seed, spec.length_m, w0, w1, spec.twist
        ),
        centreline: points,
        width: round(0.5 * (w0 + w1)),
        friction: 0.9,
        patches: Vec::new(),
        barrier: BarrierSpec {
            height: 0.5,
            offset: 0.35,
            thickness: 0.2,
        },
        start: StartSpec { s: round(start_s) },
        nominal_direction: Direction::CounterClockwise,
        terrain: TerrainSpec {
            amplitude: 0.04,
            wavelength: 7.0,
            seed: spec.seed,
        },
        map_px_per_m: 10.0,
    })
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

fn heading(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[1] - a[1]).atan2(b[0] - a[0])
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// Centimetres: the file stays readable.
fn round(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

use rapier3d::prelude::*;
use tracks::Track;

/// Spacing of the terrain heightfield grid, metres.
const TERRAIN_CELL_M: f64 = 0.5;
/// Margin of the terrain beyond the barriers, metres.
const TERRAIN_MARGIN_M: f64 = 8.0;
/// Length of one straight barrier piece, metres.
const BARRIER_PIECE_M: f64 = 0.5;

/// Collider tag stored in `user_data`: the ground.
pub(crate) const TAG_GROUND: u128 = 1;
/// Collider tag stored in `user_data`: a barrier piece.
pub(crate) const TAG_BARRIER: u128 = 2;
/// Collider tag stored in `user_data`: the car's chassis.
pub(crate) const TAG_CHASSIS: u128 = 3;

/// The static rapier world of a track: heightfield terrain with the track's bumps and a line of
/// box barriers along both edges.
pub struct TrackWorld {
    /// The rapier world (bodies, colliders, pipelines).
    pub physics: PhysicsWorld,
}

impl TrackWorld {
    /// Builds the world for `track` with physics step `dt` seconds.
    pub fn new(track: &Track, dt: f64) -> Self {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -9.81);
        physics.integration_parameters.dt = dt as Real;

        physics.insert_collider(terrain_collider(track), None);
        for side in [-1.0, 1.0] {
            for piece in barrier_colliders(track, side) {
                physics.insert_collider(piece, None);
            }
        }
        TrackWorld { physics }
    }
}

fn terrain_collider(track: &Track) -> ColliderBuilder {
    let b = track.centreline().bounds();
    let pad = TERRAIN_MARGIN_M + track.centreline().max_width();
    let (x0, y0) = (b[0] - pad, b[1] - pad);
    let (sx, sy) = (b[2] - b[0] + 2.0 * pad, b[3] - b[1] + 2.0 * pad);
    let ncols = (sx / TERRAIN_CELL_M).ceil() as usize + 1; // along world x
    let nrows = (sy / TERRAIN_CELL_M).ceil() as usize + 1; // along world y
    let (sx, sy) = (
        (ncols - 1) as f64 * TERRAIN_CELL_M,
        (nrows - 1) as f64 * TERRAIN_CELL_M,
    );
    let (cx, cy) = (x0 + sx / 2.0, y0 + sy / 2.0);
    // parry's heightfield is y-up over x-z, centred on its origin, rows along z. Rotating it by
    // +pi/2 about x maps local y to world z and local z to world -y, so row i sits at
    // world y = cy + sy/2 - i * cell.
    let mut heights = Vec::with_capacity(nrows * ncols);
    for j in 0..ncols {
        for i in 0..nrows {
            let x = cx - sx / 2.0 + j as f64 * TERRAIN_CELL_M;
            let y = cy + sy / 2.0 - i as f64 * TERRAIN_CELL_M;
            heights.push(track.terrain().height(x, y) as Real);
        }
    }
    let heights = rapier3d::parry::utils::Array2::new(nrows, ncols, heights);
    ColliderBuilder::heightfield(heights, Vector::new(sx as Real, 1.0, sy as Real))
        .position(Pose::from_parts(
            Vector::new(cx as Real, cy as Real, 0.0),
            Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2),
        ))
        .friction(0.8)
        .user_data(TAG_GROUND)
}

/// Box pieces along one edge (`side` +1 left of the forward direction, -1 right).
fn barrier_colliders(track: &Track, side: f64) -> Vec<ColliderBuilder> {
    let spec = &track.spec().barrier;
    let c = track.centreline();
    let n = (c.length() / BARRIER_PIECE_M).ceil() as usize;
    let offset_at = |s: f64| track.barrier_distance_at(s) + spec.thickness / 2.0;
    let point = |s: f64| {
        let p = c.point_at(s);
        let t = c.tangent_at(s);
        let d = offset_at(s) * side;
        [p[0] - t[1] * d, p[1] + t[0] * d]
    };
    (0..n)
        .filter_map(|k| {
            let s0 = c.length() * k as f64 / n as f64;
            let s1 = c.length() * (k + 1) as f64 / n as f64;
            let (a, b) = (point(s0), point(s1));
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            if len < 1e-3 {
                return None; // the inside of a tight bend folds the offset curve to a point
            }
            let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            let yaw = (b[1] - a[1]).atan2(b[0] - a[0]);
            let ground = track.terrain().height(mid[0], mid[1]);
            // Pieces overlap by a thickness so the wall has no gaps on the outside of bends.
            Some(
                ColliderBuilder::cuboid(
                    (len / 2.0 + spec.thickness / 2.0) as Real,
                    (spec.thickness / 2.0) as Real,
                    (spec.height / 2.0 + 0.1) as Real,
                )
                .position(Pose::from_parts(
                    Vector::new(
                        mid[0] as Real,
                        mid[1] as Real,
                        (ground + spec.height / 2.0 - 0.1) as Real,
                    ),
                    Rotation::from_rotation_z(yaw as Real),
                ))
                .friction(0.4)
                .restitution(0.2)
                .user_data(TAG_BARRIER),
            )
        })
        .collect()
}

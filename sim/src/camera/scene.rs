//! The camera's world, built from a track file and a seed: terrain, the dirt surface, black
//! barriers along both edges and landmarks beyond them.

use msgs::{derive_seed, SplitMix64};
use serde::{Deserialize, Serialize};
use tracks::Track;

use super::mesh::{normalise, Material, Mesh};

/// Spacing of the ground grid, m.
const GROUND_CELL_M: f64 = 2.0;
/// Ground grid margin beyond the track's bounding box, m (beyond it the flat horizon plane
/// shows; the terrain's bumps are centimetres, invisible that far away).
const GROUND_MARGIN_M: f64 = 14.0;
/// Landmarks stand within this distance of the track's bounding box, m.
const LANDMARK_MARGIN_M: f64 = 30.0;
/// The ground grid sits this far below the terrain so that the track surface always wins the
/// depth test (the grid interpolates the terrain linearly between its nodes).
const GROUND_DROP_M: f64 = 0.03;
/// Station spacing of the track surface along the centreline, m.
const TRACK_STATION_M: f64 = 0.5;
/// Lateral vertices across the track surface.
const TRACK_LATERAL_VERTICES: usize = 5;
/// The track surface reaches this far past the barrier's inner face, m.
const TRACK_OVERLAP_M: f64 = 0.3;
/// Length of one barrier piece, m (as in the physics world).
const BARRIER_PIECE_M: f64 = 0.5;
/// Radius of the flat horizon disc under everything, m.
const HORIZON_PLANE_M: f64 = 1500.0;
/// Radius of the horizon disc's first ring, m (the rings' radii double out to the edge).
const HORIZON_FIRST_RING_M: f64 = 16.0;
/// Sectors of the horizon disc.
const HORIZON_SECTORS: usize = 32;

/// What the scene contains beyond the track itself.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SceneParams {
    /// Seed of the textures, the racing-line marks and the landmark layout.
    pub seed: u64,
    /// Trees, poles, a building and fences beyond the barriers.
    pub landmarks: bool,
    /// Number of trees (when landmarks are on).
    pub trees: usize,
    /// Number of poles (when landmarks are on).
    pub poles: usize,
}

impl Default for SceneParams {
    fn default() -> Self {
        SceneParams {
            seed: 0,
            landmarks: true,
            trees: 60,
            poles: 14,
        }
    }
}

/// Builds the scene of `track`.
pub fn build_scene(track: &Track, params: &SceneParams) -> Mesh {
    // Near and raised things first: the ground drawn after them fails the depth test early
    // instead of being shaded and then overdrawn.
    let mut mesh = Mesh::default();
    track_surface(track, params, &mut mesh);
    for side in [-1.0, 1.0] {
        barrier(track, side, &mut mesh);
    }
    if params.landmarks {
        landmarks(track, params, &mut mesh);
    }
    ground_grid(track, &mut mesh);
    horizon_plane(track, &mut mesh);
    mesh
}

/// The ground's baked texture covers this rectangle, [x0, y0, x1, y1], m: the ground grid.
pub fn ground_bounds(track: &Track) -> [f64; 4] {
    let (x0, y0, nx, ny) = ground_grid_layout(track);
    [
        x0,
        y0,
        x0 + (nx - 1) as f64 * GROUND_CELL_M,
        y0 + (ny - 1) as f64 * GROUND_CELL_M,
    ]
}

/// The surfaces whose albedo is baked (bake.rs), in the order the bake draws them: the ground
/// grid, then the track surface over it.
pub fn bake_scene(track: &Track, params: &SceneParams) -> Mesh {
    let mut mesh = Mesh::default();
    ground_grid(track, &mut mesh);
    track_surface(track, params, &mut mesh);
    mesh
}

/// The ground grid's first node and its node counts along x and y.
fn ground_grid_layout(track: &Track) -> (f64, f64, usize, usize) {
    let b = track.centreline().bounds();
    let pad = GROUND_MARGIN_M;
    let nx = ((b[2] - b[0] + 2.0 * pad) / GROUND_CELL_M).ceil() as usize + 1;
    let ny = ((b[3] - b[1] + 2.0 * pad) / GROUND_CELL_M).ceil() as usize + 1;
    (b[0] - pad, b[1] - pad, nx, ny)
}

fn terrain_normal(track: &Track, x: f64, y: f64) -> [f64; 3] {
    let t = track.terrain();
    let e = 0.05;
    let dx = (t.height(x + e, y) - t.height(x - e, y)) / (2.0 * e);
    let dy = (t.height(x, y + e) - t.height(x, y - e)) / (2.0 * e);
    normalise([-dx, -dy, 1.0])
}

/// A flat disc far beyond the terrain so that the ground meets the sky at the true horizon. It is
/// cut into rings whose radii double, so that the haze the shader computes per vertex
/// interpolates across it within a few per cent.
fn horizon_plane(track: &Track, mesh: &mut Mesh) {
    let b = track.centreline().bounds();
    let (cx, cy) = ((b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0);
    let z = -track.spec().terrain.amplitude.abs() - 2.0 * GROUND_DROP_M;
    let up = [0.0, 0.0, 1.0];
    let mut radii = vec![0.0];
    let mut r = HORIZON_FIRST_RING_M;
    while r < HORIZON_PLANE_M {
        radii.push(r);
        r *= 2.0;
    }
    radii.push(HORIZON_PLANE_M);
    let first = mesh.vertices.len() as u32;
    let n = HORIZON_SECTORS;
    for &r in &radii {
        for k in 0..n {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            mesh.vertex(
                [cx + r * a.cos(), cy + r * a.sin(), z],
                up,
                Material::Ground,
                [0.0; 3],
                [0.0; 4],
            );
        }
    }
    for ring in 0..radii.len() - 1 {
        for k in 0..n {
            let i = |ring: usize, k: usize| first + (ring * n + k % n) as u32;
            let (a, b1) = (i(ring, k), i(ring, k + 1));
            let (c, d) = (i(ring + 1, k + 1), i(ring + 1, k));
            mesh.triangle(a, d, c);
            mesh.triangle(a, c, b1);
        }
    }
}

/// The terrain around the track as a grid that follows the heightfield.
fn ground_grid(track: &Track, mesh: &mut Mesh) {
    let (x0, y0, nx, ny) = ground_grid_layout(track);
    let first = mesh.vertices.len() as u32;
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = (x0 + i as f64 * GROUND_CELL_M, y0 + j as f64 * GROUND_CELL_M);
            let z = track.terrain().height(x, y) - GROUND_DROP_M;
            mesh.vertex(
                [x, y, z],
                terrain_normal(track, x, y),
                Material::Ground,
                [0.0; 3],
                [0.0; 4],
            );
        }
    }
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let a = first + (j * nx + i) as u32;
            let (b1, c, d) = (a + 1, a + 1 + nx as u32, a + nx as u32);
            mesh.triangle(a, b1, c);
            mesh.triangle(a, c, d);
        }
    }
}

/// The dirt surface: a ribbon along the centreline out to just past the barriers, carrying
/// progress and lateral offset for the shader's marks and edge texture.
fn track_surface(track: &Track, params: &SceneParams, mesh: &mut Mesh) {
    let c = track.centreline();
    let stations = (c.length() / TRACK_STATION_M).ceil() as usize;
    let phase = (SplitMix64::new(derive_seed(params.seed, "camera.marks")).next_f64()
        * std::f64::consts::TAU) as f32;
    let first = mesh.vertices.len() as u32;
    let n = TRACK_LATERAL_VERTICES;
    // One more station than segments: the last repeats the first so that progress in the
    // attributes never jumps inside a triangle.
    for k in 0..=stations {
        let s = c.length() * k as f64 / stations as f64;
        let p = c.point_at(s);
        let t = c.tangent_at(s);
        let half = c.width_at(s) / 2.0;
        let reach = track.barrier_distance_at(s) + TRACK_OVERLAP_M;
        for j in 0..n {
            let d = -reach + 2.0 * reach * j as f64 / (n - 1) as f64;
            let (x, y) = (p[0] - t[1] * d, p[1] + t[0] * d);
            let z = track.terrain().height(x, y);
            mesh.vertex(
                [x, y, z],
                terrain_normal(track, x, y),
                Material::Track,
                [0.0; 3],
                [s as f32, d as f32, half as f32, phase],
            );
        }
    }
    for k in 0..stations {
        for j in 0..n - 1 {
            let a = first + (k * n + j) as u32;
            let (b, cc, d) = (a + n as u32, a + n as u32 + 1, a + 1);
            // The lateral coordinate grows to the left, so (a, b, c) runs counter-clockwise.
            mesh.triangle(a, b, cc);
            mesh.triangle(a, cc, d);
        }
    }
}

/// Black box pieces along one edge, placed as in the physics world.
fn barrier(track: &Track, side: f64, mesh: &mut Mesh) {
    let spec = &track.spec().barrier;
    let c = track.centreline();
    let n = (c.length() / BARRIER_PIECE_M).ceil() as usize;
    let point = |s: f64| {
        let p = c.point_at(s);
        let t = c.tangent_at(s);
        let d = (track.barrier_distance_at(s) + spec.thickness / 2.0) * side;
        [p[0] - t[1] * d, p[1] + t[0] * d]
    };
    for k in 0..n {
        let (a, b) = (
            point(c.length() * k as f64 / n as f64),
            point(c.length() * (k + 1) as f64 / n as f64),
        );
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if len < 1e-3 {
            continue;
        }
        let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        let ground = track.terrain().height(mid[0], mid[1]) - 0.05;
        mesh.upright_box(
            [mid[0], mid[1], ground],
            [len / 2.0 + spec.thickness / 2.0, spec.thickness / 2.0],
            spec.height + 0.05,
            (b[1] - a[1]).atan2(b[0] - a[0]),
            Material::Barrier,
            [0.02, 0.02, 0.022],
            false,
        );
    }
}

/// Draws a point at least `clearance` metres beyond the barriers, inside the ground grid.
fn landmark_spot(track: &Track, rng: &mut SplitMix64, clearance: f64) -> Option<[f64; 2]> {
    let b = track.centreline().bounds();
    let pad = LANDMARK_MARGIN_M;
    for _ in 0..200 {
        let x = b[0] - pad + rng.next_f64() * (b[2] - b[0] + 2.0 * pad);
        let y = b[1] - pad + rng.next_f64() * (b[3] - b[1] + 2.0 * pad);
        let proj = track.centreline().project([x, y]);
        if proj.lateral.abs() > track.barrier_distance_at(proj.s) + clearance {
            return Some([x, y]);
        }
    }
    None
}

fn landmarks(track: &Track, params: &SceneParams, mesh: &mut Mesh) {
    let mut rng = SplitMix64::new(derive_seed(params.seed, "camera.landmarks"));
    let ground = |p: [f64; 2]| track.terrain().height(p[0], p[1]) - GROUND_DROP_M;
    for _ in 0..params.trees {
        let h = 3.0 + 5.0 * rng.next_f64();
        let r = h * (0.22 + 0.1 * rng.next_f64());
        // Foliage never overhangs the barriers.
        let Some(p) = landmark_spot(track, &mut rng, 1.0 + r) else {
            continue;
        };
        let g = 0.6 + 0.4 * rng.next_f64() as f32;
        let trunk = 0.25 * h;
        mesh.upright_box(
            [p[0], p[1], ground(p)],
            [0.12, 0.12],
            trunk,
            0.0,
            Material::Plain,
            [0.12, 0.07, 0.03],
            true,
        );
        mesh.cone(
            [p[0], p[1], ground(p) + trunk],
            r,
            h - trunk,
            9,
            Material::Plain,
            [0.03 * g, 0.12 * g, 0.03 * g],
        );
    }
    for k in 0..params.poles {
        let Some(p) = landmark_spot(track, &mut rng, 1.0) else {
            continue;
        };
        let colour = if k % 2 == 0 {
            [0.7, 0.7, 0.7]
        } else {
            [0.6, 0.05, 0.03]
        };
        mesh.upright_box(
            [p[0], p[1], ground(p)],
            [0.06, 0.06],
            3.0 + 2.0 * rng.next_f64(),
            0.0,
            Material::Plain,
            colour,
            true,
        );
    }
    // A building: pale walls and a dark red roof.
    if let Some(p) = landmark_spot(track, &mut rng, 6.0) {
        let yaw = rng.next_f64() * std::f64::consts::PI;
        let half = [3.0 + 2.0 * rng.next_f64(), 2.0 + rng.next_f64()];
        let base = [p[0], p[1], ground(p)];
        mesh.upright_box(
            base,
            half,
            2.8,
            yaw,
            Material::Plain,
            [0.55, 0.5, 0.42],
            true,
        );
        mesh.gable_roof(base, half, 2.8, 1.4, yaw, [0.25, 0.05, 0.03]);
    }
    // Fences: posts and two rails along a straight run parallel to the nearest track tangent.
    for _ in 0..3 {
        let Some(p) = landmark_spot(track, &mut rng, 3.0) else {
            continue;
        };
        let proj = track.centreline().project(p);
        let t = track.centreline().tangent_at(proj.s);
        let yaw = t[1].atan2(t[0]);
        let length = 8.0 + 8.0 * rng.next_f64();
        let posts = (length / 2.0) as usize + 1;
        for k in 0..posts {
            let u = -length / 2.0 + 2.0 * k as f64;
            let q = [p[0] + t[0] * u, p[1] + t[1] * u];
            mesh.upright_box(
                [q[0], q[1], ground(q)],
                [0.05, 0.05],
                1.1,
                yaw,
                Material::Plain,
                [0.3, 0.2, 0.1],
                true,
            );
        }
        for z in [0.45, 0.95] {
            mesh.upright_box(
                [p[0], p[1], ground(p) + z],
                [length / 2.0, 0.03],
                0.08,
                yaw,
                Material::Plain,
                [0.35, 0.24, 0.12],
                true,
            );
        }
    }
}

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
/// Finest station spacing of the track surface and the barriers along the centreline, m.
const TRACK_STATION_M: f64 = 0.5;
/// The track surface's stations are thinned where the surface stays this close (m) to the terrain
/// and its edges to their curve between the stations kept: on a software rasteriser a frame's
/// time goes with its triangle count, most of them far away and smaller than a pixel.
const TRACK_SURFACE_TOLERANCE_M: f64 = 0.005;
/// Most stations of the finest spacing one track-surface segment may span.
const TRACK_SURFACE_MAX_SPAN: usize = 4;
/// A barrier piece of the picture spans several physics pieces where its straight face stays
/// this close (m) to their centres and the terrain under it this close to its height at the
/// piece's middle.
const BARRIER_TOLERANCE_M: f64 = 0.01;
/// Longest barrier piece of the picture, m.
const BARRIER_MAX_PIECE_M: f64 = 3.0;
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
    // The ground grid covers the disc inside its rectangle from every view above the ground:
    // triangles wholly inside it are never seen and are left out.
    let g = ground_bounds(track);
    let hidden = |mesh: &Mesh, t: [u32; 3]| {
        t.iter().all(|&v| {
            let p = mesh.vertices[v as usize].position;
            let (x, y) = (p[0] as f64, p[1] as f64);
            x > g[0] && x < g[2] && y > g[1] && y < g[3]
        })
    };
    for ring in 0..radii.len() - 1 {
        for k in 0..n {
            let i = |ring: usize, k: usize| first + (ring * n + k % n) as u32;
            let (a, b1) = (i(ring, k), i(ring, k + 1));
            let (c, d) = (i(ring + 1, k + 1), i(ring + 1, k));
            for t in [[a, d, c], [a, c, b1]] {
                if !hidden(mesh, t) {
                    mesh.triangle(t[0], t[1], t[2]);
                }
            }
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
    let fine = (c.length() / TRACK_STATION_M).ceil() as usize;
    let phase = (SplitMix64::new(derive_seed(params.seed, "camera.marks")).next_f64()
        * std::f64::consts::TAU) as f32;
    let n = TRACK_LATERAL_VERTICES;
    // The surface's vertices at fine station k: world position and attributes' d.
    let row = |k: usize| -> Vec<([f64; 3], f64)> {
        let s = c.length() * k as f64 / fine as f64;
        let p = c.point_at(s);
        let t = c.tangent_at(s);
        let reach = track.barrier_distance_at(s) + TRACK_OVERLAP_M;
        (0..n)
            .map(|j| {
                let d = -reach + 2.0 * reach * j as f64 / (n - 1) as f64;
                let (x, y) = (p[0] - t[1] * d, p[1] + t[0] * d);
                ([x, y, track.terrain().height(x, y)], d)
            })
            .collect()
    };
    let rows: Vec<Vec<([f64; 3], f64)>> = (0..=fine).map(row).collect();
    // Whether the segment from fine station a to b stays within the tolerance of the surface
    // the fine stations between them describe.
    let fits = |a: usize, b: usize| {
        let (ra, rb) = (&rows[a], &rows[b]);
        (a + 1..b).all(|k| {
            let f = (k - a) as f64 / (b - a) as f64;
            rows[k].iter().enumerate().all(|(j, (q, _))| {
                let lerp = |i: usize| ra[j].0[i] + f * (rb[j].0[i] - ra[j].0[i]);
                let (x, y) = (lerp(0), lerp(1));
                let off = (x - q[0]).hypot(y - q[1]);
                let dz = (lerp(2) - track.terrain().height(x, y)).abs();
                off <= TRACK_SURFACE_TOLERANCE_M * 4.0 && dz <= TRACK_SURFACE_TOLERANCE_M
            })
        })
    };
    // The stations kept, greedily the farthest that fits; the last repeats the first so that
    // progress in the attributes never jumps inside a triangle.
    let mut kept = vec![0];
    while *kept.last().unwrap() < fine {
        let a = *kept.last().unwrap();
        let mut b = a + 1;
        while b < fine && b - a < TRACK_SURFACE_MAX_SPAN && fits(a, b + 1) {
            b += 1;
        }
        kept.push(b);
    }
    let first = mesh.vertices.len() as u32;
    for &k in &kept {
        let s = c.length() * k as f64 / fine as f64;
        let half = c.width_at(s) / 2.0;
        for &(p, d) in &rows[k] {
            mesh.vertex(
                p,
                terrain_normal(track, p[0], p[1]),
                Material::Track,
                [0.0; 3],
                [s as f32, d as f32, half as f32, phase],
            );
        }
    }
    for k in 0..kept.len() - 1 {
        for j in 0..n - 1 {
            let a = first + (k * n + j) as u32;
            let (b, cc, d) = (a + n as u32, a + n as u32 + 1, a + 1);
            // The lateral coordinate grows to the left, so (a, b, c) runs counter-clockwise.
            mesh.triangle(a, b, cc);
            mesh.triangle(a, cc, d);
        }
    }
}

/// Black box pieces along one edge, placed as in the physics world: where the edge runs straight
/// and the ground flat, several of the physics world's pieces make one piece of the picture.
fn barrier(track: &Track, side: f64, mesh: &mut Mesh) {
    let spec = &track.spec().barrier;
    let c = track.centreline();
    let n = (c.length() / BARRIER_PIECE_M).ceil() as usize;
    // The physics pieces' stations: piece k runs from station k to station k + 1.
    let stations: Vec<[f64; 2]> = (0..=n)
        .map(|k| {
            let s = c.length() * k as f64 / n as f64;
            let p = c.point_at(s);
            let t = c.tangent_at(s);
            let d = (track.barrier_distance_at(s) + spec.thickness / 2.0) * side;
            [p[0] - t[1] * d, p[1] + t[0] * d]
        })
        .collect();
    let point = |k: usize| stations[k];
    let height = |p: [f64; 2]| track.terrain().height(p[0], p[1]);
    // Whether one piece from station a to b stands where the physics pieces between them do.
    let fits = |a: usize, b: usize| {
        let (pa, pb) = (point(a), point(b));
        let len = (pb[0] - pa[0]).hypot(pb[1] - pa[1]);
        if len > BARRIER_MAX_PIECE_M {
            return false;
        }
        let mid = height([(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0]);
        (a..=b).all(|k| {
            let q = point(k);
            let off = ((pb[0] - pa[0]) * (q[1] - pa[1]) - (pb[1] - pa[1]) * (q[0] - pa[0])).abs()
                / len.max(1e-9);
            off <= BARRIER_TOLERANCE_M && (height(q) - mid).abs() <= BARRIER_TOLERANCE_M
        })
    };
    let mut k = 0;
    while k < n {
        let mut end = k + 1;
        while end < n && fits(k, end + 1) {
            end += 1;
        }
        let (a, b) = (point(k), point(end));
        k = end;
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if len < 1e-3 {
            continue;
        }
        let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        let ground = height(mid) - 0.05;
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
            let (base, half, colour) = (
                [p[0], p[1], ground(p) + z],
                [length / 2.0, 0.03],
                [0.35, 0.24, 0.12],
            );
            mesh.upright_box(base, half, 0.08, yaw, Material::Plain, colour, true);
            // The rail's underside, which a camera lower than the rail sees.
            mesh.underside(base, half, yaw, Material::Plain, colour);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gtarf() -> Track {
        Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../tracks/gtarf.yaml")).unwrap()
    }

    #[test]
    fn the_thinned_track_surface_stays_on_the_terrain_and_is_thinner() {
        let track = gtarf();
        let mut mesh = Mesh::default();
        track_surface(&track, &SceneParams::default(), &mut mesh);
        let fine = (track.centreline().length() / TRACK_STATION_M).ceil() as usize + 1;
        let kept = mesh.vertices.len() / TRACK_LATERAL_VERTICES;
        assert!(kept < fine * 3 / 4, "{kept} of {fine} stations kept");
        // Every triangle's centroid lies within the tolerance of the terrain under it.
        for t in mesh.indices.chunks_exact(3) {
            let p = |i: u32| mesh.vertices[i as usize].position;
            let c: Vec<f64> = (0..3)
                .map(|k| (p(t[0])[k] + p(t[1])[k] + p(t[2])[k]) as f64 / 3.0)
                .collect();
            let dz = (c[2] - track.terrain().height(c[0], c[1])).abs();
            assert!(
                dz <= 2.0 * TRACK_SURFACE_TOLERANCE_M,
                "{dz} m off the terrain"
            );
        }
    }

    #[test]
    fn the_picture_s_barrier_pieces_stand_where_the_physics_pieces_do() {
        let track = gtarf();
        let spec = &track.spec().barrier;
        let c = track.centreline();
        let n = (c.length() / BARRIER_PIECE_M).ceil() as usize;
        let mut mesh = Mesh::default();
        barrier(&track, 1.0, &mut mesh);
        // Each piece is three quads (two sides and the top): 6 triangles, 12 vertices.
        let pieces = mesh.vertices.len() / 12;
        assert!(pieces < n * 3 / 4, "{pieces} pieces for {n} physics pieces");
        // The centre of every physics piece (the middle of its two stations) lies inside some
        // piece of the picture, within the tolerance of its middle plane.
        let station = |k: usize| {
            let s = c.length() * k as f64 / n as f64;
            let (p, t) = (c.point_at(s), c.tangent_at(s));
            let d = track.barrier_distance_at(s) + spec.thickness / 2.0;
            [p[0] - t[1] * d, p[1] + t[0] * d]
        };
        let centres: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let (a, b) = (station(k), station(k + 1));
                [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
            })
            .collect();
        let tops: Vec<[[f32; 3]; 4]> = (0..pieces)
            .map(|k| {
                let v = |i: usize| mesh.vertices[12 * k + 8 + i].position;
                [v(0), v(1), v(2), v(3)]
            })
            .collect();
        for q in &centres {
            let inside = tops.iter().any(|r| {
                // The top quad's corners: (-a,-b), (a,-b), (a,b), (-a,b) in the piece's frame.
                let (o, ex, ey) = (r[0], r[1], r[3]);
                let u = [(ex[0] - o[0]) as f64, (ex[1] - o[1]) as f64];
                let v = [(ey[0] - o[0]) as f64, (ey[1] - o[1]) as f64];
                let w = [q[0] - o[0] as f64, q[1] - o[1] as f64];
                let fu = (w[0] * u[0] + w[1] * u[1]) / (u[0] * u[0] + u[1] * u[1]);
                let (lv, dv) = (
                    (v[0] * v[0] + v[1] * v[1]).sqrt(),
                    (w[0] * v[0] + w[1] * v[1]),
                );
                let off = (dv / lv - lv / 2.0).abs();
                (0.0..=1.0).contains(&fu) && off <= BARRIER_TOLERANCE_M + 1e-4
            });
            assert!(inside, "no piece of the picture stands at {q:?}");
        }
    }

    #[test]
    fn every_triangle_faces_where_its_normal_points_so_back_face_culling_hides_none_in_view() {
        let track = gtarf();
        let mesh = build_scene(&track, &SceneParams::default());
        let (mut checked, total) = (0, mesh.indices.len() / 3);
        for t in mesh.indices.chunks_exact(3) {
            let v = |i: u32| mesh.vertices[i as usize];
            let p = |i: u32| v(i).position.map(f64::from);
            let wound = crate::camera::mesh::normal_of(p(t[0]), p(t[1]), p(t[2]));
            if wound == [0.0; 3] {
                continue;
            }
            for &i in t {
                let n = v(i).normal.map(f64::from);
                let dot = wound[0] * n[0] + wound[1] * n[1] + wound[2] * n[2];
                assert!(dot > 0.0, "a triangle wound against its normal: {t:?}");
            }
            checked += 1;
        }
        // Only triangles of no area (none in today's scene) go unchecked.
        assert!(
            checked * 100 >= total * 99,
            "{checked} of {total} triangles checked"
        );
    }

    #[test]
    fn a_cone_is_closed_underneath() {
        let mut mesh = Mesh::default();
        mesh.cone([0.0, 0.0, 1.0], 1.0, 3.0, 9, Material::Plain, [0.1; 3]);
        let down: Vec<_> = mesh
            .indices
            .chunks_exact(3)
            .filter(|t| {
                let p = |i: u32| mesh.vertices[i as usize].position.map(f64::from);
                crate::camera::mesh::normal_of(p(t[0]), p(t[1]), p(t[2]))[2] < -0.999
            })
            .collect();
        // A fan over the nine-sided rim: seven triangles, wound to face down.
        assert_eq!(down.len(), 7);
    }

    #[test]
    fn the_horizon_disc_leaves_out_only_what_the_ground_grid_covers() {
        let track = gtarf();
        let g = ground_bounds(&track);
        let mut mesh = Mesh::default();
        horizon_plane(&track, &mut mesh);
        let full = 2 * HORIZON_SECTORS * (mesh.vertices.len() / HORIZON_SECTORS - 1);
        let drawn = mesh.indices.len() / 3;
        assert!(drawn < full, "{drawn} of {full}");
        for t in mesh.indices.chunks_exact(3) {
            let outside = t.iter().any(|&i| {
                let p = mesh.vertices[i as usize].position;
                let (x, y) = (p[0] as f64, p[1] as f64);
                !(x > g[0] && x < g[2] && y > g[1] && y < g[3])
            });
            assert!(outside, "a triangle wholly under the ground grid is drawn");
        }
    }
}

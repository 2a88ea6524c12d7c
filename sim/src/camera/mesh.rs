//! Triangle meshes of the camera's scene: the vertex layout the shader reads and the builders of
//! boxes, cones and prisms that the scene is made of.

use bytemuck::{Pod, Zeroable};

/// How the fragment shader colours a surface (the `material` vertex field).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Material {
    /// The vertex albedo with a faint grain (landmarks).
    Plain = 0,
    /// Grass with patches of bare soil (everything outside the track).
    Ground = 1,
    /// The dirt track: colour variation, loose dirt at the edges, tyre marks (attributes: track
    /// progress, lateral offset, half-width, racing-line phase).
    Track = 2,
    /// Black barrier rubber.
    Barrier = 3,
}

/// One vertex as the shader reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct Vertex {
    /// World position, m.
    pub position: [f32; 3],
    /// Material code ([`Material`] as f32, so one vertex buffer holds every surface).
    pub material: f32,
    /// Unit normal in the world frame.
    pub normal: [f32; 3],
    /// Padding to 16 bytes.
    pub _pad: f32,
    /// Linear RGB albedo; alpha unused.
    pub albedo: [f32; 4],
    /// Material attributes (see [`Material::Track`]).
    pub attr: [f32; 4],
}

/// An indexed triangle list being assembled.
#[derive(Debug, Default, Clone)]
pub struct Mesh {
    /// The vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle indices, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Adds one vertex and returns its index.
    pub fn vertex(
        &mut self,
        p: [f64; 3],
        n: [f64; 3],
        material: Material,
        albedo: [f32; 3],
        attr: [f32; 4],
    ) -> u32 {
        self.vertices.push(Vertex {
            position: [p[0] as f32, p[1] as f32, p[2] as f32],
            material: material as u32 as f32,
            normal: [n[0] as f32, n[1] as f32, n[2] as f32],
            _pad: 0.0,
            albedo: [albedo[0], albedo[1], albedo[2], 1.0],
            attr,
        });
        (self.vertices.len() - 1) as u32
    }

    /// Adds a triangle.
    pub fn triangle(&mut self, a: u32, b: u32, c: u32) {
        self.indices.extend_from_slice(&[a, b, c]);
    }

    /// Adds a flat quad with corners counter-clockwise seen from the side its normal points to.
    pub fn quad(&mut self, corners: [[f64; 3]; 4], material: Material, albedo: [f32; 3]) {
        let n = normal_of(corners[0], corners[1], corners[2]);
        let i: Vec<u32> = corners
            .iter()
            .map(|&c| self.vertex(c, n, material, albedo, [0.0; 4]))
            .collect();
        self.triangle(i[0], i[1], i[2]);
        self.triangle(i[0], i[2], i[3]);
    }

    /// Adds an upright box: centre of its base `base`, half extents along its own x and y, height
    /// `h`, rotated by `yaw` about z. No bottom face, and no end faces (across its x axis) when
    /// `ends` is false, for pieces of a continuous wall whose ends are never seen.
    #[allow(clippy::too_many_arguments)]
    pub fn upright_box(
        &mut self,
        base: [f64; 3],
        half: [f64; 2],
        h: f64,
        yaw: f64,
        material: Material,
        albedo: [f32; 3],
        ends: bool,
    ) {
        let at = placer(base, yaw);
        let (a, b) = (half[0], half[1]);
        let ring = [(-a, -b), (a, -b), (a, b), (-a, b)];
        for k in 0..4 {
            if !ends && k % 2 == 1 {
                continue;
            }
            let (u0, v0) = ring[k];
            let (u1, v1) = ring[(k + 1) % 4];
            self.quad(
                [
                    at(u0, v0, 0.0),
                    at(u1, v1, 0.0),
                    at(u1, v1, h),
                    at(u0, v0, h),
                ],
                material,
                albedo,
            );
        }
        self.quad(
            [at(-a, -b, h), at(a, -b, h), at(a, b, h), at(-a, b, h)],
            material,
            albedo,
        );
    }

    /// Adds the bottom face of an upright box (as [`Mesh::upright_box`] places it), facing down:
    /// for a box off the ground that a lower camera sees from below.
    pub fn underside(
        &mut self,
        base: [f64; 3],
        half: [f64; 2],
        yaw: f64,
        material: Material,
        albedo: [f32; 3],
    ) {
        let at = placer(base, yaw);
        let (a, b) = (half[0], half[1]);
        self.quad(
            [
                at(-a, -b, 0.0),
                at(-a, b, 0.0),
                at(a, b, 0.0),
                at(a, -b, 0.0),
            ],
            material,
            albedo,
        );
    }

    /// Adds a cone standing on `base` with `radius` and height `h`, `sides` facets, smooth
    /// normals (foliage of a conifer), closed underneath.
    pub fn cone(
        &mut self,
        base: [f64; 3],
        radius: f64,
        h: f64,
        sides: usize,
        material: Material,
        albedo: [f32; 3],
    ) {
        let apex = [base[0], base[1], base[2] + h];
        let slope = radius / h;
        for k in 0..sides {
            let a0 = std::f64::consts::TAU * k as f64 / sides as f64;
            let a1 = std::f64::consts::TAU * (k + 1) as f64 / sides as f64;
            let am = (a0 + a1) / 2.0;
            let rim = |a: f64| {
                [
                    base[0] + radius * a.cos(),
                    base[1] + radius * a.sin(),
                    base[2],
                ]
            };
            let nrm = |a: f64| normalise([a.cos(), a.sin(), slope]);
            let i0 = self.vertex(rim(a0), nrm(a0), material, albedo, [0.0; 4]);
            let i1 = self.vertex(rim(a1), nrm(a1), material, albedo, [0.0; 4]);
            let i2 = self.vertex(apex, nrm(am), material, albedo, [0.0; 4]);
            self.triangle(i0, i1, i2);
        }
        // Its base, facing down: the renderer culls back faces, so without it a cone seen from
        // below (a tree from a camera under its foliage) would show the sky through it.
        let down = [0.0, 0.0, -1.0];
        let rim: Vec<u32> = (0..sides)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / sides as f64;
                let p = [
                    base[0] + radius * a.cos(),
                    base[1] + radius * a.sin(),
                    base[2],
                ];
                self.vertex(p, down, material, albedo, [0.0; 4])
            })
            .collect();
        for k in 1..sides.saturating_sub(1) {
            // Clockwise seen from above is counter-clockwise seen from below.
            self.triangle(rim[0], rim[k + 1], rim[k]);
        }
    }

    /// Adds a gable roof over a box of half extents `half` whose top is at `base.z + wall_h`,
    /// ridge along the box's x axis, ridge height `roof_h` above the walls.
    pub fn gable_roof(
        &mut self,
        base: [f64; 3],
        half: [f64; 2],
        wall_h: f64,
        roof_h: f64,
        yaw: f64,
        albedo: [f32; 3],
    ) {
        let at = placer(base, yaw);
        let (a, b, h0, h1) = (half[0], half[1], wall_h, wall_h + roof_h);
        let m = Material::Plain;
        self.quad(
            [
                at(-a, -b, h0),
                at(a, -b, h0),
                at(a, 0.0, h1),
                at(-a, 0.0, h1),
            ],
            m,
            albedo,
        );
        self.quad(
            [at(a, b, h0), at(-a, b, h0), at(-a, 0.0, h1), at(a, 0.0, h1)],
            m,
            albedo,
        );
        for (u, sign) in [(-a, -1.0), (a, 1.0)] {
            let (p0, p1) = if sign > 0.0 {
                (at(u, -b, h0), at(u, b, h0))
            } else {
                (at(u, b, h0), at(u, -b, h0))
            };
            let p2 = at(u, 0.0, h1);
            let n = normal_of(p0, p1, p2);
            let i0 = self.vertex(p0, n, m, albedo, [0.0; 4]);
            let i1 = self.vertex(p1, n, m, albedo, [0.0; 4]);
            let i2 = self.vertex(p2, n, m, albedo, [0.0; 4]);
            self.triangle(i0, i1, i2);
        }
    }
}

/// Maps (u, v, z) in a frame at `base` turned by `yaw` about z to the world.
fn placer(base: [f64; 3], yaw: f64) -> impl Fn(f64, f64, f64) -> [f64; 3] {
    let (s, c) = yaw.sin_cos();
    move |u, v, z| {
        [
            base[0] + c * u - s * v,
            base[1] + s * u + c * v,
            base[2] + z,
        ]
    }
}

/// Unit normal of the triangle (a, b, c), counter-clockwise.
pub fn normal_of(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    normalise([
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ])
}

/// `v` scaled to unit length (zero stays zero).
pub fn normalise(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if n > 0.0 {
        [v[0] / n, v[1] / n, v[2] / n]
    } else {
        v
    }
}

/// Triangles of a mesh grouped into chunks with bounding boxes, so that the renderer draws only
/// the chunks in view.
#[derive(Debug, Clone, PartialEq)]
pub struct Chunk {
    /// First index in the mesh's index buffer.
    pub first: u32,
    /// Number of indices.
    pub count: u32,
    /// Bounding box minimum corner.
    pub min: [f32; 3],
    /// Bounding box maximum corner.
    pub max: [f32; 3],
}

/// Reorders the mesh's triangles into square chunks of `cell` metres by their centroid (large
/// triangles into one chunk of their own) and returns the chunks.
pub fn chunk(mesh: &mut Mesh, cell: f32) -> Vec<Chunk> {
    use std::collections::BTreeMap;
    let mut groups: BTreeMap<(i32, i32), Vec<[u32; 3]>> = BTreeMap::new();
    for t in mesh.indices.chunks_exact(3) {
        let p = |i: u32| mesh.vertices[i as usize].position;
        let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
        let extent = (0..2)
            .map(|k| a[k].max(b[k]).max(c[k]) - a[k].min(b[k]).min(c[k]))
            .fold(0.0f32, f32::max);
        let key = if extent > cell {
            (i32::MAX, i32::MAX)
        } else {
            (
                ((a[0] + b[0] + c[0]) / 3.0 / cell).floor() as i32,
                ((a[1] + b[1] + c[1]) / 3.0 / cell).floor() as i32,
            )
        };
        groups.entry(key).or_default().push([t[0], t[1], t[2]]);
    }
    let mut indices = Vec::with_capacity(mesh.indices.len());
    let mut chunks = Vec::with_capacity(groups.len());
    for tris in groups.values() {
        let first = indices.len() as u32;
        let (mut min, mut max) = ([f32::MAX; 3], [f32::MIN; 3]);
        for t in tris {
            for &i in t {
                let p = mesh.vertices[i as usize].position;
                for k in 0..3 {
                    min[k] = min[k].min(p[k]);
                    max[k] = max[k].max(p[k]);
                }
            }
            indices.extend_from_slice(t);
        }
        chunks.push(Chunk {
            first,
            count: indices.len() as u32 - first,
            min,
            max,
        });
    }
    mesh.indices = indices;
    chunks
}

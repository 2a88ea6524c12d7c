// The rally camera's scene shader: procedural dirt, grass, black barriers, landmarks and a sky,
// lit by the sun and an ambient sky term, then exposed and white-balanced. Output is linear RGB
// into an sRGB target.
//
// The ground's albedo (dirt, tyre marks, loose edges, verge, grass) does not change during a run:
// `fs_bake` draws it once, top down, into a mipmapped texture (bake.rs), and `fs_scene` reads
// that texture and adds only the finest grain.

struct Frame {
    view_proj: mat4x4<f32>,
    cam_pos: vec4<f32>,
    // xyz: camera right in the world; w: tan of half the horizontal field of view.
    cam_right: vec4<f32>,
    // xyz: camera up; w: tan of half the vertical field of view.
    cam_up: vec4<f32>,
    cam_fwd: vec4<f32>,
    // xyz: unit direction towards the sun; w: sun intensity.
    sun_dir: vec4<f32>,
    sun_colour: vec4<f32>,
    // rgb: ambient sky light; w: haze distance, m.
    ambient: vec4<f32>,
    // rgb: exposure times white-balance gains.
    gain: vec4<f32>,
    // rgb: the colour of haze (the sky at the horizon).
    haze: vec4<f32>,
    // x, y: texture offset of the seed.
    seed: vec4<f32>,
    // The baked ground: x0, y1 (world x of its left edge, y of its top edge), 1 / width,
    // 1 / height, m.
    bake: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var noise_tex: texture_2d<f32>;
@group(0) @binding(2) var noise_smp: sampler;
@group(0) @binding(3) var ground_tex: texture_2d<f32>;
@group(0) @binding(4) var ground_smp: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) material: f32,
    @location(2) normal: vec3<f32>,
    @location(3) albedo: vec4<f32>,
    @location(4) attr: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) @interpolate(flat) material: u32,
    @location(2) attr: vec4<f32>,
    // Light reaching the surface (ambient plus the sun's diffuse term), times the vertex albedo
    // on surfaces that have one (barriers, landmarks), its specular highlight and the haze
    // towards the horizon colour. They vary slowly over a surface, so they are computed per
    // vertex: per pixel, their square roots, exponentials and powers were a third of a frame's
    // time on a software rasteriser, and each value passed to the pixels costs that rasteriser
    // set-up per triangle and interpolation per pixel. (The horizon plane is cut into rings so
    // that its haze interpolates well.)
    @location(3) light: vec3<f32>,
    @location(4) spec: f32,
    @location(5) haze: f32,
};

// Whether surfaces of material `m` carry their own albedo in the vertices (landmarks and
// barriers) rather than reading the baked ground (the ground and the track).
fn has_own_albedo(m: u32) -> bool {
    return m == 0u || m == 3u;
}

@vertex
fn vs_scene(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.material = u32(v.material + 0.5);
    out.attr = v.attr;
    let n = normalize(v.normal);
    let l = frame.sun_dir.xyz;
    let diffuse = max(dot(n, l), 0.0) * frame.sun_dir.w;
    out.light = (frame.ambient.rgb + frame.sun_colour.rgb * diffuse)
        * select(vec3<f32>(1.0), v.albedo.rgb, has_own_albedo(out.material));
    let to_cam = frame.cam_pos.xyz - v.position;
    let dist = length(to_cam);
    var shine = 0.0;
    if (out.material == 3u) {
        shine = 0.25;
    }
    let half_vec = normalize(l + to_cam / max(dist, 1e-3));
    out.spec = shine * pow(max(dot(n, half_vec), 0.0), 24.0) * frame.sun_dir.w;
    out.haze = 1.0 - exp(-dist / frame.ambient.w);
    return out;
}

// Value noise from a tiled texture of random lattice values (bilinear filtering interpolates
// them): one texture read instead of four hashes. Channel r is used for single reads.
fn value_noise(p: vec2<f32>) -> f32 {
    return textureSampleLevel(noise_tex, noise_smp, p * (1.0 / 256.0), 0.0).r;
}

// Three octaves of value noise in [0, 1].
fn fbm(p: vec2<f32>) -> f32 {
    let a = textureSampleLevel(noise_tex, noise_smp, p * (1.0 / 256.0), 0.0).g;
    let b = textureSampleLevel(noise_tex, noise_smp, (p * 2.03 + 17.1) * (1.0 / 256.0), 0.0).b;
    let c = textureSampleLevel(noise_tex, noise_smp, (p * 4.11 + 3.7) * (1.0 / 256.0), 0.0).a;
    return 0.5 * a + 0.3 * b + 0.2 * c;
}

fn ground_albedo(w: vec2<f32>) -> vec3<f32> {
    let grass = mix(vec3<f32>(0.045, 0.09, 0.02), vec3<f32>(0.09, 0.15, 0.035), fbm(w * 0.9));
    let soil = mix(vec3<f32>(0.12, 0.085, 0.05), vec3<f32>(0.18, 0.13, 0.08), value_noise(w * 3.0));
    let patchy = smoothstep(0.55, 0.7, fbm(w * 0.12 + 40.0));
    return mix(grass, soil, patchy) * (0.85 + 0.3 * value_noise(w * 11.0));
}

fn track_albedo(w: vec2<f32>, attr: vec4<f32>) -> vec3<f32> {
    let s = attr.x;
    let d = attr.y;
    let half = attr.z;
    let phase = attr.w;
    // Packed dirt with large-scale colour variation and fine grain.
    var dirt = mix(vec3<f32>(0.20, 0.13, 0.075), vec3<f32>(0.30, 0.21, 0.13), fbm(w * 0.35));
    // The finest grain (`grain`) is left to the frame's shader: baked, it would blur.
    dirt = dirt * (0.82 + 0.36 * value_noise(w * 9.0));
    // Tyre marks: two darker bands (one car's wheel tracks) along a racing line that wanders
    // across the track, faded where they were driven over.
    let line = 0.45 * half * sin(s * 0.11 + phase) * cos(s * 0.037 + 1.3 * phase);
    let fade = 0.5 + 0.5 * value_noise(vec2<f32>(s * 0.2, phase));
    for (var k = -1; k <= 1; k = k + 2) {
        let e = abs(d - line - f32(k) * 0.2);
        let mark = (1.0 - smoothstep(0.03, 0.08, e)) * fade;
        dirt = dirt * (1.0 - 0.25 * mark);
    }
    // Loose, lighter dirt near the edges, then grass growing up to the barriers.
    let edge = abs(d) - half;
    let loose = smoothstep(-0.5, 0.0, edge + 0.1 * value_noise(w * 2.0));
    dirt = mix(dirt, vec3<f32>(0.33, 0.25, 0.16) * (0.8 + 0.4 * value_noise(w * 13.0)), 0.6 * loose);
    if (edge < -0.1) {
        return dirt;
    }
    let verge = smoothstep(0.05, 0.3, edge + 0.15 * (value_noise(w * 1.7) - 0.5));
    return mix(dirt, ground_albedo(w), verge);
}

// The grain of a surface of material `m` at `w` (world x, y plus the seed) and height `z`, a
// factor about 1: the dirt's finest grain on the track, the rubber's on the barriers, a faint one
// on landmarks (the ground takes none; its read is wasted). One noise read for every material,
// its coordinate and depth chosen by `select`: a software rasteriser runs every case of a
// branch on material for any pixel block that holds more than one material, so a read in each
// case cost up to three reads a pixel.
fn grain(m: u32, w: vec2<f32>, z: f32) -> f32 {
    let barrier = m == 3u;
    let q = select(select(w * 5.0 + z, vec2<f32>(w.x + w.y, z) * 6.0, barrier), w * 31.0, m == 2u);
    let n = value_noise(q);
    return select(0.9 + 0.2 * n, 0.8 + 0.4 * n, barrier);
}

// The bake: the ground's albedo seen from above, into the baked texture (linear RGB into sRGB).
@fragment
fn fs_bake(v: VertexOut) -> @location(0) vec4<f32> {
    let w = v.world.xy + frame.seed.xy;
    if (v.material == 2u) {
        return vec4<f32>(track_albedo(w, v.attr), 1.0);
    }
    return vec4<f32>(ground_albedo(w), 1.0);
}

fn sky(dir: vec3<f32>) -> vec3<f32> {
    let up = clamp(dir.z, -0.2, 1.0);
    let horizon = frame.haze.rgb;
    let zenith = vec3<f32>(0.12, 0.27, 0.62);
    var c = mix(horizon, zenith, pow(max(up, 0.0), 0.6));
    // Light clouds from noise over the direction projected on a plane overhead.
    if (up > 0.0) {
        let q = dir.xy / (up + 0.08) * 3.0 + frame.seed.xy;
        let cloud = smoothstep(0.5, 0.8, fbm(q));
        c = mix(c, vec3<f32>(0.85, 0.86, 0.88), cloud * 0.8);
    }
    let sun = max(dot(dir, frame.sun_dir.xyz), 0.0);
    c = c + frame.sun_colour.rgb * (pow(sun, 800.0) * 8.0 + pow(sun, 12.0) * 0.25) * frame.sun_dir.w;
    return c;
}

@fragment
fn fs_scene(v: VertexOut) -> @location(0) vec4<f32> {
    let w = v.world.xy + frame.seed.xy;
    // Texture coordinates of the baked ground.
    let uv = vec2<f32>((v.world.x - frame.bake.x) * frame.bake.z,
        (frame.bake.y - v.world.y) * frame.bake.w);
    // Read once, here in uniform control flow (a mipmapped read needs it). The ground is seen at
    // grazing angles, where one mip level for both directions blurs along the view: the bias
    // keeps the distant tyre marks about as sharp as the procedural shading had them.
    let ground = textureSampleBias(ground_tex, ground_smp, uv, -1.0).rgb;
    // The ground is the baked albedo; the track, the baked albedo times its grain; barriers
    // and landmarks, their grain (their own albedo is in the light).
    let m = v.material;
    let g = select(grain(m, w, v.world.z), 1.0, m == 1u);
    let albedo = select(ground, vec3<f32>(1.0), has_own_albedo(m)) * g;
    let c = mix(albedo * v.light + frame.sun_colour.rgb * v.spec, frame.haze.rgb, v.haze);
    return vec4<f32>(clamp(c * frame.gain.rgb, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}

struct SkyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

// One triangle that covers the screen at the far plane.
@vertex
fn vs_sky(@builtin(vertex_index) i: u32) -> SkyOut {
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    var out: SkyOut;
    out.clip = vec4<f32>(x, y, 1.0, 1.0);
    out.ndc = vec2<f32>(x, y);
    return out;
}

@fragment
fn fs_sky(v: SkyOut) -> @location(0) vec4<f32> {
    let dir = normalize(frame.cam_fwd.xyz
        + frame.cam_right.xyz * (v.ndc.x * frame.cam_right.w)
        + frame.cam_up.xyz * (v.ndc.y * frame.cam_up.w));
    return vec4<f32>(clamp(sky(dir) * frame.gain.rgb, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}

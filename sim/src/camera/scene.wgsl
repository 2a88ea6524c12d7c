// The rally camera's scene shader: procedural dirt, grass, black barriers, landmarks and a sky,
// lit by the sun and an ambient sky term, then exposed and white-balanced. Output is linear RGB
// into an sRGB target.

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
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var noise_tex: texture_2d<f32>;
@group(0) @binding(2) var noise_smp: sampler;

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
    @location(2) normal: vec3<f32>,
    @location(3) albedo: vec3<f32>,
    @location(4) attr: vec4<f32>,
};

@vertex
fn vs_scene(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.material = u32(v.material + 0.5);
    out.normal = v.normal;
    out.albedo = v.albedo.rgb;
    out.attr = v.attr;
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
    dirt = dirt * (0.82 + 0.36 * value_noise(w * 9.0)) * (0.9 + 0.2 * value_noise(w * 31.0));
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
    var albedo = v.albedo;
    var shine = 0.0;
    switch v.material {
        case 1u: { albedo = ground_albedo(w); }
        case 2u: { albedo = track_albedo(w, v.attr); }
        case 3u: {
            albedo = albedo * (0.8 + 0.4 * value_noise(vec2<f32>(w.x + w.y, v.world.z) * 6.0));
            shine = 0.25;
        }
        default: { albedo = albedo * (0.9 + 0.2 * value_noise(w * 5.0 + v.world.z)); }
    }
    let n = normalize(v.normal);
    let l = frame.sun_dir.xyz;
    let diffuse = max(dot(n, l), 0.0) * frame.sun_dir.w;
    let view = normalize(frame.cam_pos.xyz - v.world);
    let half_vec = normalize(l + view);
    let spec = shine * pow(max(dot(n, half_vec), 0.0), 24.0) * frame.sun_dir.w;
    var c = albedo * (frame.ambient.rgb + frame.sun_colour.rgb * diffuse) + frame.sun_colour.rgb * spec;
    // Haze towards the horizon colour with distance.
    let dist = length(frame.cam_pos.xyz - v.world);
    let haze = 1.0 - exp(-dist / frame.ambient.w);
    c = mix(c, frame.haze.rgb, haze);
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

// Hearth's one render pipeline: per-vertex shading exactly as render/lighting.rs computes it,
// written to colour (sRGB bytes), view depth (metres, as the bits of an f32 in a u32 target:
// GLES cannot render to R32Float) and instance id targets.

struct Globals {
    view_proj: mat4x4<f32>,
    view: mat4x4<f32>,
    light_count: vec4<u32>,
    light_position: array<vec4<f32>, 8>,
    light_colour: array<vec4<f32>, 8>,
};

@group(0) @binding(0) var<uniform> g: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) shade: f32,
    @location(3) glow: f32,
    @location(4) m0: vec4<f32>,
    @location(5) m1: vec4<f32>,
    @location(6) m2: vec4<f32>,
    @location(7) m3: vec4<f32>,
    @location(8) n0: vec4<f32>,
    @location(9) n1: vec4<f32>,
    @location(10) n2: vec4<f32>,
    @location(11) albedo_glow: vec4<f32>,
    @location(12) instance: u32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec3<f32>,
    @location(1) view_z: f32,
    @location(2) @interpolate(flat) instance: u32,
};

const AMBIENT: f32 = 0.42;
const KEY_DIRECTION: vec3<f32> = vec3<f32>(0.28, -0.92, 0.27);
const KEY_INTENSITY: f32 = 0.5;
const FALLOFF_M: f32 = 2.0;
const GLOW: f32 = 1.5;

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let model = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    let world = (model * vec4<f32>(v.position, 1.0)).xyz;
    let nm = mat3x3<f32>(v.n0.xyz, v.n1.xyz, v.n2.xyz);
    let n = normalize(nm * v.normal);
    let albedo = v.albedo_glow.xyz * v.shade;
    var light = vec3<f32>(AMBIENT + max(dot(-normalize(KEY_DIRECTION), n), 0.0) * KEY_INTENSITY);
    for (var i = 0u; i < g.light_count.x; i = i + 1u) {
        let d = g.light_position[i].xyz - world;
        let dist2 = dot(d, d);
        let lambert = max(dot(d / max(sqrt(dist2), 1e-4), n), 0.0);
        light = light + g.light_colour[i].xyz * (lambert / (1.0 + dist2 / (FALLOFF_M * FALLOFF_M)));
    }
    var out: VertexOut;
    out.clip = g.view_proj * vec4<f32>(world, 1.0);
    out.colour = albedo * light + albedo * (v.albedo_glow.w * v.glow * GLOW);
    out.view_z = (g.view * vec4<f32>(world, 1.0)).z;
    out.instance = v.instance;
    return out;
}

struct FragmentOut {
    @location(0) colour: vec4<f32>,
    @location(1) depth: u32,
    @location(2) instance: u32,
};

@fragment
fn fs_main(in: VertexOut) -> FragmentOut {
    var out: FragmentOut;
    out.colour = vec4<f32>(pow(clamp(in.colour, vec3<f32>(0.0), vec3<f32>(1.0)), vec3<f32>(1.0 / 2.2)), 1.0);
    out.depth = bitcast<u32>(in.view_z);
    out.instance = in.instance;
    return out;
}

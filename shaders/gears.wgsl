// The gear pass: every body of the planetary stage as flat-shaded triangles in its own
// frame (metres), moved by a per-body rigid transform. Mirrors `render::pass::Globals`
// and `render::scene::Vertex` (keep the layouts in step).

struct Globals {
    // Centre of the view (m) in xy, clip units per metre in zw.
    view: vec4<f32>,
    // x: line-of-action opacity (0 hides it).
    options: vec4<f32>,
    // Per body: translation (m) in xy, cos and sin of its rotation in zw.
    bodies: array<vec4<f32>, 16>,
    // Per body: premultiplied RGBA.
    colors: array<vec4<f32>, 16>,
    // Per tooth slot (4 per vec4): 0 out of contact, 1 + share of the mesh stiffness in it.
    lights: array<vec4<f32>, 256>,
};

@group(0) @binding(0) var<uniform> g: Globals;

const FLAG_BROKEN: u32 = 1u;
const FLAG_SHADE: u32 = 2u;
const FLAG_LINE_OF_ACTION: u32 = 4u;

struct VertexIn {
    @location(0) pos_m: vec2<f32>,
    @location(1) body: u32,
    @location(2) slot: u32,
    @location(3) flags: u32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let b = g.bodies[v.body];
    let p = vec2<f32>(b.z * v.pos_m.x - b.w * v.pos_m.y, b.w * v.pos_m.x + b.z * v.pos_m.y) + b.xy;
    var out: VertexOut;
    out.clip = vec4<f32>((p - g.view.xy) * g.view.zw, 0.0, 1.0);

    var color = g.colors[v.body];
    if (v.flags & FLAG_SHADE) != 0u {
        color = vec4<f32>(color.rgb * 0.6, color.a);
    }
    if (v.flags & FLAG_BROKEN) != 0u {
        color = vec4<f32>(0.86, 0.12, 0.12, 1.0);
    }
    let light = g.lights[v.slot / 4u][v.slot % 4u];
    if v.slot > 0u && light > 0.5 {
        // In contact: from dark slate (carries nothing) to bright amber (all of the mesh),
        // keeping a third of the body's own hue so that meshing teeth stay apart.
        let share = clamp(light - 1.0, 0.0, 1.0);
        let lit = mix(vec3<f32>(0.12, 0.12, 0.16), vec3<f32>(1.0, 0.82, 0.1), share);
        color = vec4<f32>(mix(color.rgb, lit, 0.7), 1.0);
    }
    if (v.flags & FLAG_LINE_OF_ACTION) != 0u {
        color = color * g.options.x;
    }
    out.color = color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}

// The clipmap terrain: static grids displaced by the level textures, lit as
// `render` lights (Lambert with the unattenuated sun and terrain shadows),
// written to colour (alpha: distance), normal and reversed-Z depth targets.
// Positions are computed relative to each level's centre and then to the
// eye (the CPU gives centre − eye in f64), so f32 keeps centimetres next
// to the camera anywhere on the planet.

// SIZE, HALF, RATIO and PI come from clipmap::gpu::clipmap_wgsl.
// A level blends into the next coarser one over these cells from its
// centre (Chebyshev), to reach it exactly at its edge: no cracks.
const MORPH_START: f32 = 96.0;
const MORPH_END: f32 = 120.0;

struct Level {
    // Lattice centre (x, y); kept (1/0); the next finer level kept (1/0).
    centre: vec4<i32>,
    // The centre's plane point x, y (m), spacing (m), |R up + x e + y n| (m).
    plane: vec4<f32>,
    // Unit direction of the centre.
    centre_dir: vec4<f32>,
    // The centre's datum point − the eye (m).
    centre_from_eye: vec4<f32>,
}

struct Frame {
    // Projection × view rotation: eye-relative positions to clip space.
    view_projection: mat4x4<f32>,
    // The plane's axes; east.w: the datum radius (m).
    east: vec4<f32>,
    north: vec4<f32>,
    up: vec4<f32>,
    // The eye, planet frame (m): the global grid only.
    eye: vec4<f32>,
    // Unit direction to the sun; w: 1 for albedo shading.
    sun: vec4<f32>,
    // Solar irradiance on the terrain, W m⁻² nm⁻¹ per channel.
    sun_irradiance: vec4<f32>,
    // Level count, coarsest kept level (−1: none).
    counts: vec4<i32>,
    levels: array<Level, 10>,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var level_a: texture_2d_array<f32>;
@group(0) @binding(2) var level_b: texture_2d_array<f32>;
@group(0) @binding(3) var global_a: texture_2d<f32>;
@group(0) @binding(4) var global_b: texture_2d<f32>;

struct Sample {
    // Height (m), albedo.
    a: vec4<f32>,
    // Unit normal, lit fraction.
    b: vec4<f32>,
}

// clipmap::slot: the slot of lattice coordinate g in a toroidal level.
fn wrap(g: i32) -> i32 {
    return ((g % SIZE) + SIZE) % SIZE;
}

// No Rust twin: one sample of level k at lattice point g, as GpuClipmap
// uploaded the level's samples (at their clipmap::slot).
fn level_sample(k: i32, g: vec2<i32>) -> Sample {
    let at = vec2<i32>(wrap(g.x), wrap(g.y));
    return Sample(textureLoad(level_a, at, k, 0), textureLoad(level_b, at, k, 0));
}

// p − C (m) for the point `cells` (lattice steps) from level `lv`'s centre C
// at height h (m): p = (R + h) q / |q| with q = R up + x e + y n, rewritten
// so that no term cancels: with L = |q|, Lc = |q_c| and
// κ = L² − Lc² = dx (2 xc + dx) + dy (2 yc + dy),
// p − C = (Lc h / L − R κ / (L (L + Lc))) u_c + (R + h) / L (dx e + dy n).
fn level_offset(lv: Level, cells: vec2<f32>, h: f32) -> vec3<f32> {
    let r = frame.east.w;
    let d = cells * lv.plane.z;
    let x = lv.plane.x + d.x;
    let y = lv.plane.y + d.y;
    let l = sqrt(r * r + x * x + y * y);
    let lc = lv.plane.w;
    let kappa = d.x * (2.0 * lv.plane.x + d.x) + d.y * (2.0 * lv.plane.y + d.y);
    let radial = lc * h / l - r * kappa / (l * (l + lc));
    return radial * lv.centre_dir.xyz + ((r + h) / l) * (d.x * frame.east.xyz + d.y * frame.north.xyz);
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) albedo: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) lit: f32,
    // The point − the eye (m).
    @location(3) relative: vec3<f32>,
    // Lattice steps from the level's centre (levels) or the unit direction
    // (global grid).
    @location(4) where_: vec3<f32>,
    @location(5) @interpolate(flat) level: i32,
}

@vertex
fn vs_level(@builtin(vertex_index) vi: u32, @builtin(instance_index) k: u32) -> VertexOut {
    let ki = i32(k);
    let lv = frame.levels[ki];
    let cells = vec2<i32>(i32(vi) % SIZE - HALF, i32(vi) / SIZE - HALF);
    let g = lv.centre.xy + cells;
    let s = level_sample(ki, g);
    var relative = level_offset(lv, vec2<f32>(cells), s.a.x) + lv.centre_from_eye.xyz;
    var a = s.a;
    var b = s.b;
    let reach = f32(max(abs(cells.x), abs(cells.y)));
    if ki + 1 < frame.counts.x && frame.levels[ki + 1].centre.z == 1 && reach > MORPH_START {
        // The coarser level's surface under this vertex, bilinear over its
        // cell (exact along its grid lines, where this level ends).
        let w = clamp((reach - MORPH_START) / (MORPH_END - MORPH_START), 0.0, 1.0);
        let cv = frame.levels[ki + 1];
        let f = vec2<f32>(g - RATIO * cv.centre.xy) / f32(RATIO);
        let i0 = floor(f);
        let t = f - i0;
        var pc = vec3<f32>(0.0);
        var ac = vec4<f32>(0.0);
        var bc = vec4<f32>(0.0);
        for (var c = 0; c < 4; c++) {
            let o = vec2<f32>(f32(c & 1), f32(c >> 1u));
            let weight = mix(1.0 - t.x, t.x, o.x) * mix(1.0 - t.y, t.y, o.y);
            let corner = i0 + o;
            let sc = level_sample(ki + 1, cv.centre.xy + vec2<i32>(corner));
            pc += weight * (level_offset(cv, corner, sc.a.x) + cv.centre_from_eye.xyz);
            ac += weight * sc.a;
            bc += weight * sc.b;
        }
        relative = mix(relative, pc, w);
        a = mix(a, ac, w);
        b = mix(b, bc, w);
    }
    return VertexOut(
        frame.view_projection * vec4<f32>(relative, 1.0),
        a.yzw,
        b.xyz,
        b.w,
        relative,
        vec3<f32>(vec2<f32>(cells), 0.0),
        ki,
    );
}

@vertex
fn vs_global(@builtin(vertex_index) vi: u32) -> VertexOut {
    let w = i32(textureDimensions(global_a).x);
    let h = i32(textureDimensions(global_a).y);
    let i = i32(vi) % (w + 1);
    let j = i32(vi) / (w + 1);
    let at = vec2<i32>(i % w, j);
    let a = textureLoad(global_a, at, 0);
    let b = textureLoad(global_b, at, 0);
    let lat = (0.5 - f32(j) / f32(h - 1)) * PI;
    let lon = 2.0 * PI * f32(i) / f32(w);
    let dir = vec3<f32>(cos(lat) * cos(lon), cos(lat) * sin(lon), sin(lat));
    let relative = dir * (frame.east.w + a.x) - frame.eye.xyz;
    return VertexOut(frame.view_projection * vec4<f32>(relative, 1.0), a.yzw, b.xyz, b.w, relative, dir, -1);
}

struct FragmentOut {
    // rgb: colour (radiance or albedo), a: distance to the camera (m).
    @location(0) color: vec4<f32>,
    // xyz: unit normal; w: the lit fraction, the sun's visibility past the
    // terrain for the pass (`RenderedFrame::sun_visibility`).
    @location(1) normal: vec4<f32>,
}

// Radiance leaving the terrain toward the camera: Lambert under the
// unattenuated sun, E_sun ρ/π max(n·s, 0) × lit fraction (or the albedo).
// The colour of raymarch::render's `Shading` match, per pixel.
fn terrain_radiance(albedo: vec3<f32>, normal: vec3<f32>, lit: f32) -> vec3<f32> {
    if frame.sun.w > 0.5 {
        return albedo;
    }
    let c = max(dot(normal, frame.sun.xyz), 0.0);
    return albedo * frame.sun_irradiance.xyz * (c * clamp(lit, 0.0, 1.0) / PI);
}

// The G-buffer of one fragment: raymarch::render's colour, distance, normal
// and lit fraction per pixel.
fn fragment(in: VertexOut) -> FragmentOut {
    let n = normalize(in.normal);
    let visible = clamp(in.lit, 0.0, 1.0);
    return FragmentOut(vec4<f32>(terrain_radiance(in.albedo, n, in.lit), length(in.relative)), vec4<f32>(n, visible));
}

@fragment
fn fs_level(in: VertexOut) -> FragmentOut {
    let lv = frame.levels[in.level];
    if lv.centre.w == 1 {
        // The finer level draws its window (its edges on this level's grid
        // lines); this level draws only around it.
        let finer = frame.levels[in.level - 1];
        let off = vec2<f32>(finer.centre.xy / RATIO - lv.centre.xy);
        let d = abs(in.where_.xy - off);
        if max(d.x, d.y) < f32(HALF / RATIO) {
            discard;
        }
    }
    return fragment(in);
}

@fragment
fn fs_global(in: VertexOut) -> FragmentOut {
    let k = frame.counts.y;
    if k >= 0 {
        // Inside the coarsest level (less one cell of overlap) it draws.
        let lv = frame.levels[k];
        let dir = normalize(in.where_);
        let c = dot(dir, frame.up.xyz);
        if c > 0.3 {
            let r = frame.east.w;
            let p = vec2<f32>(dot(dir, frame.east.xyz), dot(dir, frame.north.xyz)) * (r / c);
            let d = abs(p - lv.plane.xy) / lv.plane.z;
            if max(d.x, d.y) < f32(HALF - 1) {
                discard;
            }
        }
    }
    return fragment(in);
}

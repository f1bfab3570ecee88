// The atmosphere post-process (Collienne et al., section 5): a full-screen
// triangle; per pixel the steps of aresky_composite::pixel::composite.
// Prepended: shaders/atmosphere/.

struct Frame {
    // NDC (x, y, depth, 1) → homogeneous offset from the camera in the
    // planet frame, renderer units (camera-relative: no large translation).
    ndc_to_planet: mat4x4<f32>,
    // World → planet rotation, for normals.
    world_to_planet: mat4x4<f32>,
    // Camera in the planet frame, m; w: metres per renderer unit.
    camera: vec4<f32>,
    // Unit sun direction in the planet frame; w: cos(sun angular radius).
    sun_direction: vec4<f32>,
    // Factor on everything the atmosphere adds (solar irradiance relative
    // to the tables'), and on the output.
    solar_scale: f32,
    exposure: f32,
    // Depth of the far plane: 1 (standard) or 0 (reversed-Z).
    far_depth: f32,
    // A SURFACE_* code (SurfaceMode as u32): lit colour (the paper's), or
    // albedo + normals (G-buffer).
    surface_mode: u32,
    // Factor on the tables' sun-disc radiance (0: no disc); the disc's
    // radiance does not change with distance, its size does.
    sun_disc_scale: f32,
}

@group(1) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(1) var color_texture: texture_2d<f32>;
@group(1) @binding(2) var depth_texture: texture_depth_2d;
@group(1) @binding(3) var normal_texture: texture_2d<f32>;

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
}

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> VertexOutput {
    // One triangle covering the screen.
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i & 2u) * 2 - 1);
    return VertexOutput(vec4<f32>(x, y, 0.0, 1.0));
}

fn is_far(depth: f32) -> bool {
    if frame.far_depth == 1.0 {
        return depth >= 1.0;
    }
    return depth <= 0.0;
}

// Unprojector::ray_direction: from the far plane, which is at infinity for
// an infinite reversed-Z projection (then the homogeneous vector is the
// direction, its sign taken from a point in front of the camera).
fn ray_direction(ndc: vec2<f32>) -> vec3<f32> {
    let h = frame.ndc_to_planet * vec4<f32>(ndc, frame.far_depth, 1.0);
    if abs(h.w) <= 1e-7 * length(h.xyz) {
        let mid = frame.ndc_to_planet * vec4<f32>(ndc, 0.5, 1.0);
        let forward = mid.xyz / mid.w;
        return normalize(select(h.xyz, -h.xyz, dot(h.xyz, forward) < 0.0));
    }
    return normalize(h.xyz / h.w);
}

// Radiance (before exposure) of one pixel; aresky_composite::pixel.
fn composite_pixel(pixel: vec2<u32>, ndc: vec2<f32>) -> vec3<f32> {
    let cam = frame.camera.xyz;
    let sun = frame.sun_direction.xyz;
    let scale = frame.solar_scale;
    let view = ray_direction(ndc);
    let depth = textureLoad(depth_texture, pixel, 0);
    if is_far(depth) {
        let cam_r = length(cam);
        let mu = dot(view, cam) / cam_r;
        let t = distance_to_bottom_boundary(cam_r, mu);
        if ray_intersects_ground(cam_r, mu) && t > 0.0 {
            // Nothing drawn where the planet is: an analytic ground sphere
            // with the atmosphere's albedo.
            let g = cam + view * t;
            let seg = sky_radiance_to_point(cam, g, sun);
            let e = sun_and_sky_irradiance(g, g, sun);
            return scale * (seg.radiance + seg.transmittance * atmosphere.ground_albedo.xyz / PI * (e.sun + e.sky));
        }
        let sky = sky_radiance(cam, view, sun);
        var disc = vec3<f32>(0.0);
        if frame.sun_disc_scale > 0.0 && dot(view, sun) > frame.sun_direction.w {
            disc = sky.transmittance * atmosphere.solar_radiance.xyz * frame.sun_disc_scale;
        }
        return scale * sky.radiance + disc;
    }
    let o = frame.ndc_to_planet * vec4<f32>(ndc, depth, 1.0);
    let point = cam + o.xyz / o.w * frame.camera.w;
    let seg = sky_radiance_to_point(cam, point, sun);
    let colour = textureLoad(color_texture, pixel, 0).rgb;
    var surface: vec3<f32>;
    if frame.surface_mode == SURFACE_LIT_COLOR {
        // The renderer lit the surface with the unattenuated sun.
        let r = length(point);
        surface = colour * transmittance_to_sun(r, dot(point, sun) / r);
    } else {
        let texel = textureLoad(normal_texture, pixel, 0);
        var normal = (frame.world_to_planet * vec4<f32>(texel.xyz, 0.0)).xyz;
        if !(length(normal) > 0.0) {
            normal = point;
        }
        // Alpha: the sun's visibility past the terrain (1: fully lit, as an
        // RGB-only format reads); the skylight is never shadowed.
        let visible = clamp(texel.w, 0.0, 1.0);
        let e = sun_and_sky_irradiance(point, normal, sun);
        surface = scale * colour / PI * (e.sun * visible + e.sky);
    }
    return scale * seg.radiance + seg.transmittance * surface;
}

@fragment
fn fs_composite(in: VertexOutput) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(depth_texture));
    let pixel = vec2<u32>(in.position.xy);
    let ndc = vec2<f32>(2.0 * in.position.x / size.x - 1.0, 1.0 - 2.0 * in.position.y / size.y);
    return vec4<f32>(composite_pixel(pixel, ndc) * frame.exposure, 1.0);
}

// Bind group 1: one step's uniform, inputs and outputs (the layout of
// precompute::step_layout; a step's unused bindings hold placeholders).
// Group 0 is the atmosphere's (atmosphere/bindings.wgsl).

@group(1) @binding(0) var<uniform> pc: Precompute;
@group(1) @binding(1) var out_2d: texture_storage_2d<rgba32float, write>;
@group(1) @binding(2) var out_3d_a: texture_storage_3d<rgba32float, write>;
@group(1) @binding(3) var out_3d_b: texture_storage_3d<rgba32float, write>;
@group(1) @binding(4) var in_3d_a: texture_3d<f32>;
@group(1) @binding(5) var in_3d_b: texture_3d<f32>;
@group(1) @binding(6) var in_2d: texture_2d<f32>;
// Phase kernels B_km (PhaseKernels::data); for the order-1 irradiance,
// its phase weights (irradiance::order_one_phase_weights).
@group(1) @binding(7) var<storage, read> kernels: array<vec4<f32>>;
// Scattering density F_R, F_M: 6 floats per texel (Table4DInterleaved<6>).
@group(1) @binding(8) var<storage, read_write> density: array<f32>;
@group(1) @binding(9) var in_2d_b: texture_2d<f32>;
// The incoming field's cosine series per (r, μs, polar cell, mode), rgb:
// written by compute_density_field, read by compute_scattering_density.
@group(1) @binding(10) var<storage, read_write> field_modes: array<vec4<f32>>;

//! The twin harness (Bruneton's discipline: each function written once per
//! language and tested against its other self): one WGSL function of
//! `shaders/atmosphere/`, called from a compute shader over a grid of
//! inputs on the GPU, its results read back for the test to compare with
//! the Rust function of the same name.
//!
//! A twin is a WGSL body `fn twin(x: vec4<f32>) -> vec4<f32> { … }` that
//! maps one input row to one output row. [`run_twin`] puts it after the
//! atmosphere's functions with their bind group (group 0) bound, so those
//! that read the tables or the atmosphere's constants work as in the pass;
//! [`run_twin_in`] after any other shader's functions (the display's) that
//! bind nothing the twin uses; [`run_precompute_twin`] after the
//! precomputation's, with one step's constants (group 1) bound as well.

use crate::tables::GpuAtmosphere;
use crate::transfer::map_read;
use crate::Result;
use wgpu::util::DeviceExt;

/// The compute shader around a twin body, after `functions`, with its
/// rows in bind group `io`.
fn shader(functions: &str, body: &str, io: usize) -> String {
    format!(
        "{functions}\n\
         @group({io}) @binding(0) var<storage, read> twin_in: array<vec4<f32>>;\n\
         @group({io}) @binding(1) var<storage, read_write> twin_out: array<vec4<f32>>;\n\
         fn twin(x: vec4<f32>) -> vec4<f32> {{\n{body}\n}}\n\
         @compute @workgroup_size(64, 1, 1)\n\
         fn twin_main(@builtin(global_invocation_id) id: vec3<u32>) {{\n\
             if id.x < arrayLength(&twin_in) {{ twin_out[id.x] = twin(twin_in[id.x]); }}\n\
         }}\n"
    )
}

/// Runs the twin `body` of an atmosphere function over `inputs` on
/// `atmosphere`'s device; one output row per input row.
pub fn run_twin(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    atmosphere: &GpuAtmosphere,
    body: &str,
    inputs: &[[f32; 4]],
) -> Result<Vec<[f32; 4]>> {
    let group = (atmosphere.bind_group_layout(), atmosphere.bind_group());
    run(
        device,
        queue,
        &GpuAtmosphere::wgsl(),
        &[group],
        body,
        inputs,
    )
}

/// Runs the twin `body` after the WGSL `functions` (a shader whose
/// bindings the twin does not use: group 0 is left empty).
pub fn run_twin_in(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    functions: &str,
    body: &str,
    inputs: &[[f32; 4]],
) -> Result<Vec<[f32; 4]>> {
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("aresky twin, nothing bound"),
        entries: &[],
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("aresky twin, nothing bound"),
        layout: &layout,
        entries: &[],
    });
    run(device, queue, functions, &[(&layout, &group)], body, inputs)
}

/// Runs the twin `body` of a precomputation function (`shaders/precompute/`)
/// over `inputs`, with `atmosphere`'s tables in group 0 and, in group 1,
/// the constants a step of order `order` reads (the densities, extinction,
/// the scattering quadrature with `settings`' rule and the texels' μs).
pub fn run_precompute_twin(
    precomputer: &crate::GpuPrecomputer,
    atmosphere: &GpuAtmosphere,
    settings: &aresky_atmosphere::precompute::PrecomputeSettings,
    order: u32,
    body: &str,
    inputs: &[[f32; 4]],
) -> Result<Vec<[f32; 4]>> {
    let (device, queue) = precomputer.device_queue();
    let groups = precomputer.twin_groups(atmosphere, settings, order)?;
    let [g0, g1] = &groups;
    run(
        device,
        queue,
        &crate::precompute::precompute_wgsl(),
        &[(g0.0, &g0.1), (g1.0, &g1.1)],
        body,
        inputs,
    )
}

fn run(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    functions: &str,
    bound: &[(&wgpu::BindGroupLayout, &wgpu::BindGroup)],
    body: &str,
    inputs: &[[f32; 4]],
) -> Result<Vec<[f32; 4]>> {
    let n = inputs.len().max(1);
    let io_group = bound.len();
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("aresky twin"),
        source: wgpu::ShaderSource::Wgsl(shader(functions, body, io_group).into()),
    });
    let storage = |binding: u32, read_only: bool| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let io_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("aresky twin io"),
        entries: &[storage(0, true), storage(1, false)],
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("aresky twin"),
        bind_group_layouts: &bound
            .iter()
            .map(|(l, _)| Some(*l))
            .chain([Some(&io_layout)])
            .collect::<Vec<_>>(),
        immediate_size: 0,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("aresky twin"),
        layout: Some(&layout),
        module: &module,
        entry_point: Some("twin_main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let mut rows = inputs.to_vec();
    rows.resize(n, [0.0; 4]);
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("aresky twin in"),
        contents: bytemuck::cast_slice(&rows),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let bytes = (n * 16) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("aresky twin out"),
        size: bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let read = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("aresky twin read"),
        size: bytes,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let io = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("aresky twin io"),
        layout: &io_layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: output.as_entire_binding(),
            },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        for (i, (_, g)) in bound.iter().enumerate() {
            pass.set_bind_group(i as u32, *g, &[]);
        }
        pass.set_bind_group(io_group as u32, &io, &[]);
        pass.dispatch_workgroups((n as u32).div_ceil(64), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &read, 0, bytes);
    queue.submit([encoder.finish()]);
    let out: Vec<[f32; 4]> = bytemuck::cast_slice(&map_read(device, &read)?).to_vec();
    Ok(out[..inputs.len()].to_vec())
}

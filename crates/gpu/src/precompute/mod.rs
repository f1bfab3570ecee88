//! The precomputation on the GPU (`shaders/precompute/`), step for step
//! the CPU's (`aresky_atmosphere::precompute`): the same quadratures along
//! rays (pieces cut at the same altitude levels, the same Gauss–Legendre
//! rules), the same Fourier-in-azimuth scattering density with the phase
//! kernels (computed once on the CPU, cached: they do not depend on the
//! amount of gas or dust), the same δ-M scaled chain for orders ≥ 2.
//!
//! The chain of orders is the CPU's own (`order_chain::compute_orders`,
//! with `chain::GpuChain` as its backend): the same δ-M branch, the same
//! convergence test and tail. Differences: f32 geometry, and at most 128
//! polar cells × 128 azimuths for the density and 4 layers per density
//! profile.

mod chain;
mod spectral;
mod uniforms;

use crate::medium::MediumUniform;
use crate::tables::{
    irradiance_texture_size, scattering_texture_size, table_texture, GpuAtmosphere,
};
use crate::timing::GpuTimer;
use crate::{Error, Result};
use aresky_atmosphere::params::file::validate_parameters;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::medium::check_same_geometry;
use aresky_atmosphere::precompute::order_chain::compute_orders;
use aresky_atmosphere::precompute::path::ExtinctionEnvelope;
use aresky_atmosphere::precompute::phase_convolution::MIE_SHAPE_POINTS;
use aresky_atmosphere::precompute::scattering_density::PhaseKernels;
use aresky_atmosphere::precompute::{KernelKey, PrecomputeSettings, Progress, Stage};
use std::sync::{Arc, Mutex};
use uniforms::{PrecomputeUniform, MAX_MODES, MAX_POLAR};
use wgpu::util::DeviceExt;

struct Pipelines {
    optical_depth: wgpu::ComputePipeline,
    single: wgpu::ComputePipeline,
    density_field: wgpu::ComputePipeline,
    density: wgpu::ComputePipeline,
    irradiance: wgpu::ComputePipeline,
    multiple: wgpu::ComputePipeline,
    accumulate_scattering: wgpu::ComputePipeline,
    accumulate_mie_quotient: wgpu::ComputePipeline,
    accumulate_irradiance: wgpu::ComputePipeline,
    delta_m_single: wgpu::ComputePipeline,
    table_total: wgpu::ComputePipeline,
}

/// Placeholders for bindings a step does not use (distinct textures for
/// sampled and storage use, so no two uses of one texture conflict).
struct Dummies {
    sampled_2d: wgpu::Texture,
    sampled_3d: wgpu::Texture,
    storage_2d: wgpu::Texture,
    storage_3d_a: wgpu::Texture,
    storage_3d_b: wgpu::Texture,
    kernels: wgpu::Buffer,
    density: wgpu::Buffer,
    field: wgpu::Buffer,
}

/// The resources of one dispatch's group 1; `None` binds a placeholder.
#[derive(Default)]
struct Step<'a> {
    uniform: Option<&'a wgpu::Buffer>,
    out_2d: Option<&'a wgpu::Texture>,
    out_3d_a: Option<&'a wgpu::Texture>,
    out_3d_b: Option<&'a wgpu::Texture>,
    in_3d_a: Option<&'a wgpu::Texture>,
    in_3d_b: Option<&'a wgpu::Texture>,
    in_2d: Option<&'a wgpu::Texture>,
    in_2d_b: Option<&'a wgpu::Texture>,
    kernels: Option<&'a wgpu::Buffer>,
    density: Option<&'a wgpu::Buffer>,
    /// The density's incoming field (cosine series).
    field: Option<&'a wgpu::Buffer>,
}

/// Compiled pipelines and cached phase kernels; one per device.
pub struct GpuPrecomputer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipelines: Pipelines,
    atmosphere_layout: wgpu::BindGroupLayout,
    step_layout: wgpu::BindGroupLayout,
    dummies: Dummies,
    sampler: wgpu::Sampler,
    /// The phase kernels of the last atmospheres, most recent last: one
    /// per spectral group, so a change of τ reuses every group's.
    kernels: Mutex<Vec<(KernelKey, Arc<wgpu::Buffer>)>>,
}

/// Phase kernels kept: a 15-wavelength atmosphere has 5 groups, one
/// kernel each (of the atmosphere its orders ≥ 2 run in); room for two.
const KEPT_KERNELS: usize = 10;

fn texture(device: &wgpu::Device, label: &str, size: [u32; 3]) -> wgpu::Texture {
    table_texture(device, label, size, wgpu::TextureDimension::D2)
}

fn texture_3d(device: &wgpu::Device, label: &str, size: [u32; 3]) -> wgpu::Texture {
    table_texture(device, label, size, wgpu::TextureDimension::D3)
}

fn step_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let c = wgpu::ShaderStages::COMPUTE;
    let storage_tex = |binding, view_dimension| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: c,
        ty: wgpu::BindingType::StorageTexture {
            access: wgpu::StorageTextureAccess::WriteOnly,
            format: wgpu::TextureFormat::Rgba32Float,
            view_dimension,
        },
        count: None,
    };
    let tex = |binding, view_dimension| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: c,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension,
            multisampled: false,
        },
        count: None,
    };
    let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: c,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    use wgpu::TextureViewDimension::{D2, D3};
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("aresky precompute step"),
        entries: &[
            buffer(0, wgpu::BufferBindingType::Uniform),
            storage_tex(1, D2),
            storage_tex(2, D3),
            storage_tex(3, D3),
            tex(4, D3),
            tex(5, D3),
            tex(6, D2),
            buffer(7, wgpu::BufferBindingType::Storage { read_only: true }),
            buffer(8, wgpu::BufferBindingType::Storage { read_only: false }),
            tex(9, D2),
            buffer(10, wgpu::BufferBindingType::Storage { read_only: false }),
        ],
    })
}

/// Bytes of the scattering density's incoming field: a vec4 per (r, μs,
/// polar cell, azimuthal mode).
fn field_bytes(
    r: &aresky_atmosphere::tables::TableResolution,
    q: &aresky_atmosphere::precompute::scattering_density::DensityQuadrature,
) -> u64 {
    (16 * r.scattering_r * r.scattering_mu_s * q.polar * (q.azimuth / 2)) as u64
}

/// The constants of the steps' uniform arrays.
fn precompute_prelude() -> aresky_frame::gpu::prelude::Prelude {
    uniforms::array_sizes()
}

fn workgroups(n: u32, size: u32) -> u32 {
    n.div_ceil(size)
}

/// The precomputation's shader: the atmosphere's functions, the
/// constants of the quadrature and of the uniforms' arrays, the steps.
pub fn precompute_wgsl() -> String {
    format!(
        "{}\n{}",
        GpuAtmosphere::wgsl(),
        precompute_prelude().then(&crate::shaders::join(crate::shaders::PRECOMPUTE))
    )
}

impl GpuPrecomputer {
    /// Compiles the precomputation's pipelines for `device`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let source = precompute_wgsl();
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("aresky precompute"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let atmosphere_layout = crate::tables::atmosphere_layout(device);
        let step_layout = step_layout(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("aresky precompute"),
            bind_group_layouts: &[Some(&atmosphere_layout), Some(&step_layout)],
            immediate_size: 0,
        });
        let pipeline = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let pipelines = Pipelines {
            optical_depth: pipeline("compute_optical_depth_table"),
            single: pipeline("compute_single_scattering"),
            density_field: pipeline("compute_density_field"),
            density: pipeline("compute_scattering_density"),
            irradiance: pipeline("compute_indirect_irradiance"),
            multiple: pipeline("compute_multiple_scattering"),
            accumulate_scattering: pipeline("accumulate_scattering"),
            accumulate_mie_quotient: pipeline("accumulate_mie_quotient"),
            accumulate_irradiance: pipeline("accumulate_irradiance"),
            delta_m_single: pipeline("delta_m_single"),
            table_total: pipeline("table_total"),
        };
        let small = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("aresky placeholder"),
                size: 64,
                usage,
                mapped_at_creation: false,
            })
        };
        let dummies = Dummies {
            sampled_2d: texture(device, "aresky placeholder", [1, 1, 1]),
            sampled_3d: texture_3d(device, "aresky placeholder", [1, 1, 1]),
            storage_2d: texture(device, "aresky placeholder", [1, 1, 1]),
            storage_3d_a: texture_3d(device, "aresky placeholder", [1, 1, 1]),
            storage_3d_b: texture_3d(device, "aresky placeholder", [1, 1, 1]),
            kernels: small(wgpu::BufferUsages::STORAGE),
            density: small(wgpu::BufferUsages::STORAGE),
            field: small(wgpu::BufferUsages::STORAGE),
        };
        GpuPrecomputer {
            device: device.clone(),
            queue: queue.clone(),
            pipelines,
            atmosphere_layout,
            step_layout,
            dummies,
            sampler: crate::tables::table_sampler(device),
            kernels: Mutex::new(Vec::new()),
        }
    }

    /// Group 0 for a step: the atmosphere's constants and phase table, the
    /// `medium` its rays are walked through (`crate::medium`), and its
    /// optical depth if `with_optical_depth` (not while writing it).
    fn atmosphere_group(
        &self,
        a: &GpuAtmosphere,
        medium: &wgpu::Buffer,
        with_optical_depth: bool,
    ) -> wgpu::BindGroup {
        self.atmosphere_group_with(a, medium, with_optical_depth, false)
    }

    /// With `with_scattering`, the atmosphere's own scattering tables are
    /// bound too (steps that read them and write others).
    fn atmosphere_group_with(
        &self,
        a: &GpuAtmosphere,
        medium: &wgpu::Buffer,
        with_optical_depth: bool,
        with_scattering: bool,
    ) -> wgpu::BindGroup {
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let depth = if with_optical_depth {
            &a.optical_depth
        } else {
            &self.dummies.sampled_2d
        };
        let (s3, m3) = if with_scattering {
            (view(&a.scattering), view(&a.single_mie_scattering))
        } else {
            (
                view(&self.dummies.sampled_3d),
                view(&self.dummies.sampled_3d),
            )
        };
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("aresky precompute atmosphere"),
            layout: &self.atmosphere_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: a.uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view(depth)),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&view(&self.dummies.sampled_2d)),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&s3),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(&m3),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: a.phase.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 7,
                    resource: medium.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 8,
                    resource: wgpu::BindingResource::TextureView(&view(&self.dummies.sampled_3d)),
                },
                wgpu::BindGroupEntry {
                    binding: 9,
                    resource: a.mie_quotient_shape_buffer.as_entire_binding(),
                },
            ],
        })
    }

    fn step_group(&self, s: &Step) -> wgpu::BindGroup {
        let d = &self.dummies;
        let view = |t: Option<&wgpu::Texture>, dummy: &wgpu::Texture| {
            t.unwrap_or(dummy).create_view(&Default::default())
        };
        let views = [
            view(s.out_2d, &d.storage_2d),
            view(s.out_3d_a, &d.storage_3d_a),
            view(s.out_3d_b, &d.storage_3d_b),
            view(s.in_3d_a, &d.sampled_3d),
            view(s.in_3d_b, &d.sampled_3d),
            view(s.in_2d, &d.sampled_2d),
        ];
        let in_2d_b = view(s.in_2d_b, &d.sampled_2d);
        let tv = |binding, v| wgpu::BindGroupEntry {
            binding,
            resource: wgpu::BindingResource::TextureView(v),
        };
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("aresky precompute step"),
            layout: &self.step_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: s
                        .uniform
                        .expect("every step has constants")
                        .as_entire_binding(),
                },
                tv(1, &views[0]),
                tv(2, &views[1]),
                tv(3, &views[2]),
                tv(4, &views[3]),
                tv(5, &views[4]),
                tv(6, &views[5]),
                wgpu::BindGroupEntry {
                    binding: 7,
                    resource: s.kernels.unwrap_or(&d.kernels).as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 8,
                    resource: s.density.unwrap_or(&d.density).as_entire_binding(),
                },
                tv(9, &in_2d_b),
                wgpu::BindGroupEntry {
                    binding: 10,
                    resource: s.field.unwrap_or(&d.field).as_entire_binding(),
                },
            ],
        })
    }

    fn dispatch(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pipeline: &wgpu::ComputePipeline,
        atmosphere: &wgpu::BindGroup,
        step: &Step,
        groups: [u32; 3],
    ) {
        let group = self.step_group(step);
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, atmosphere, &[]);
        pass.set_bind_group(1, &group, &[]);
        pass.dispatch_workgroups(groups[0], groups[1], groups[2]);
    }

    fn uniform(&self, u: &PrecomputeUniform) -> wgpu::Buffer {
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("aresky precompute constants"),
                contents: &aresky_frame::gpu::layout::uniform_bytes(u),
                usage: wgpu::BufferUsages::UNIFORM,
            })
    }

    fn kernels(
        &self,
        chain: &AtmosphereParameters,
        settings: &PrecomputeSettings,
    ) -> Arc<wgpu::Buffer> {
        let key = KernelKey::new(chain, settings);
        let mut kept = self.kernels.lock().expect("kernel cache lock");
        if let Some(i) = kept.iter().position(|(k, _)| *k == key) {
            let entry = kept.remove(i);
            let buffer = entry.1.clone();
            kept.push(entry);
            return buffer;
        }
        let kernels =
            PhaseKernels::compute(chain, &settings.density, settings.resolution.scattering_mu);
        // The kernels, then their Mie shape (the shaders' mie_shape_at).
        let mut data = kernels.data().to_vec();
        data.extend(kernels.mie_shape_data());
        let buffer = Arc::new(
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("aresky phase kernels"),
                    contents: bytemuck::cast_slice(&data),
                    usage: wgpu::BufferUsages::STORAGE,
                }),
        );
        if kept.len() >= KEPT_KERNELS {
            kept.remove(0);
        }
        kept.push((key, buffer.clone()));
        buffer
    }

    pub(crate) fn device_queue(&self) -> (&wgpu::Device, &wgpu::Queue) {
        (&self.device, &self.queue)
    }

    /// The bind groups a twin of a precomputation function reads
    /// (`twin::run_precompute_twin`): `atmosphere`'s whole group 0, and a
    /// step of order `order` of `atmosphere.params` alone in group 1 (its
    /// rays cut by its own extinction), with its phase kernels and no
    /// textures of its own.
    pub(crate) fn twin_groups(
        &self,
        atmosphere: &GpuAtmosphere,
        settings: &PrecomputeSettings,
        order: u32,
    ) -> Result<[(&wgpu::BindGroupLayout, wgpu::BindGroup); 2]> {
        let params = &atmosphere.params;
        self.check(params, settings)?;
        let quad = aresky_atmosphere::precompute::quadrature::RayQuadrature::new(
            params,
            settings.scattering_gauss_order,
        );
        let envelope = aresky_atmosphere::precompute::path::ExtinctionEnvelope::of(&[params]);
        let medium = MediumUniform::new(params, &quad, &envelope)?.buffer(&self.device);
        let u = self.uniform(&PrecomputeUniform::new(params, settings, order));
        let kernels = self.kernels(params, settings);
        let step = self.step_group(&Step {
            uniform: Some(&u),
            kernels: Some(&kernels),
            ..Default::default()
        });
        Ok([
            (
                &self.atmosphere_layout,
                self.atmosphere_group_with(atmosphere, &medium, true, true),
            ),
            (&self.step_layout, step),
        ])
    }

    fn check(&self, params: &AtmosphereParameters, settings: &PrecomputeSettings) -> Result<()> {
        validate_parameters(params).map_err(|e| Error::input("atmosphere", e.to_string()))?;
        settings
            .validate()
            .map_err(|e| Error::input("precompute settings", e.to_string()))?;
        // The tables' textures first: what every use of them needs.
        crate::tables::check_texture_limits(&self.device, &settings.resolution)?;
        let q = &settings.density;
        if q.polar > MAX_POLAR || q.azimuth / 2 > MAX_MODES {
            return Err(Error::input(
                "density quadrature",
                format!(
                    "{} polar cells × {} azimuths; the GPU takes at most {MAX_POLAR} × {}",
                    q.polar,
                    q.azimuth,
                    2 * MAX_MODES
                ),
            ));
        }
        // The scattering density is one storage buffer of 24 bytes a
        // texel (a 128 MiB binding on many devices); its incoming field and
        // the phase kernels are two more.
        let limits = self.device.limits();
        let max = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        let r = &settings.resolution;
        let buffers = [
            ("scattering density", 24 * r.scattering_texels() as u64),
            ("density field", field_bytes(r, q)),
            (
                "phase kernels",
                (16 * (r.scattering_mu * q.polar * (q.azimuth / 2) + MIE_SHAPE_POINTS)) as u64,
            ),
        ];
        for (what, bytes) in buffers {
            if bytes > max {
                return Err(Error::input(
                    "--resolution",
                    format!(
                        "{}×{}×{}×{}: the GPU's {what} needs a {} MiB storage buffer; this GPU binds at most {} MiB",
                        r.scattering_r,
                        r.scattering_mu,
                        r.scattering_mu_s,
                        r.scattering_nu,
                        bytes >> 20,
                        max >> 20
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Computes the table set of `params` on the GPU: the order chain of
    /// the CPU (`order_chain::compute_orders`) on the GPU backend. With
    /// `settings.order_tolerance`, each order's total is read back for the
    /// convergence test; otherwise the work is submitted, not waited for.
    pub fn precompute(
        &self,
        params: &AtmosphereParameters,
        settings: &PrecomputeSettings,
    ) -> Result<GpuAtmosphere> {
        self.precompute_timed(params, settings, None)
    }

    /// [`Self::precompute`] with GPU timestamps around all of it (the
    /// timer must support timestamps inside encoders).
    pub fn precompute_timed(
        &self,
        params: &AtmosphereParameters,
        settings: &PrecomputeSettings,
        timer: Option<&GpuTimer>,
    ) -> Result<GpuAtmosphere> {
        let groups = std::slice::from_ref(params);
        let mut tables = self.precompute_groups(groups, settings, timer, &|_: Stage| {})?;
        Ok(tables.pop().expect("one group"))
    }

    /// The tables of an atmosphere's wavelength groups (the same geometry
    /// and density profiles: `spectral::SpectralAtmosphere`'s groups), in
    /// group order: one run of the CPU's order chain on the GPU backend,
    /// as `aresky_atmosphere::precompute::precompute_groups` runs it on
    /// the CPU, with the same convergence test over all groups at once.
    /// `progress` is told each stage and may cancel there.
    ///
    /// A chain holds every group's textures at once; past
    /// [`CHAIN_BUDGET_BYTES`] of them the groups are split into several
    /// chains, one after another (each with its own convergence test under
    /// `--orders auto`, ending within the tolerance of the converged sum).
    pub fn precompute_groups(
        &self,
        groups: &[AtmosphereParameters],
        settings: &PrecomputeSettings,
        timer: Option<&GpuTimer>,
        progress: &dyn Progress,
    ) -> Result<Vec<GpuAtmosphere>> {
        self.precompute_groups_within(groups, settings, timer, progress, CHAIN_BUDGET_BYTES)
    }

    /// [`Self::precompute_groups`] with chains of at most `budget_bytes`
    /// of textures (at least one group each); the timer times the first.
    pub fn precompute_groups_within(
        &self,
        groups: &[AtmosphereParameters],
        settings: &PrecomputeSettings,
        timer: Option<&GpuTimer>,
        progress: &dyn Progress,
        budget_bytes: u64,
    ) -> Result<Vec<GpuAtmosphere>> {
        for p in groups {
            self.check(p, settings)?;
        }
        check_same_geometry(groups)?;
        // Every chain cuts its rays as one chain of all groups would.
        let envelope = ExtinctionEnvelope::of(&groups.iter().collect::<Vec<_>>());
        let per_chain = (budget_bytes / chain_bytes_per_group(&settings.resolution)).max(1);
        let mut out = Vec::with_capacity(groups.len());
        for (i, chunk) in groups.chunks(per_chain as usize).enumerate() {
            let timer = timer.filter(|_| i == 0);
            out.extend(self.precompute_chain(chunk, envelope, settings, timer, progress)?);
        }
        Ok(out)
    }

    /// One run of the order chain over `groups`.
    fn precompute_chain(
        &self,
        groups: &[AtmosphereParameters],
        envelope: ExtinctionEnvelope,
        settings: &PrecomputeSettings,
        timer: Option<&GpuTimer>,
        progress: &dyn Progress,
    ) -> Result<Vec<GpuAtmosphere>> {
        let mut backend = chain::GpuChain::new(self, settings, groups.len(), envelope, timer);
        let c = compute_orders(&mut backend, &groups.to_vec(), settings, progress)?;
        let encoder = &mut backend.encoder;
        let mut out = Vec::with_capacity(groups.len());
        let mut quotients = c.mie_quotient.as_ref().map(|(q, k)| q.iter().zip(k));
        for ((medium, scattering), irradiance) in
            c.medium.into_iter().zip(&c.scattering).zip(&c.irradiance)
        {
            let mut a = medium.atmosphere;
            if let Some((quotient, shape)) = quotients.as_mut().and_then(Iterator::next) {
                encoder.copy_texture_to_texture(
                    quotient.as_image_copy(),
                    a.mie_quotient.as_image_copy(),
                    a.mie_quotient.size(),
                );
                a.mie_quotient_shape = Some(shape.clone());
            }
            encoder.copy_texture_to_texture(
                scattering.as_image_copy(),
                a.scattering.as_image_copy(),
                a.scattering.size(),
            );
            encoder.copy_texture_to_texture(
                irradiance.as_image_copy(),
                a.irradiance.as_image_copy(),
                a.irradiance.size(),
            );
            a.order_contributions = c.order_contributions.clone();
            a.extrapolated_tail = c.extrapolated_tail;
            out.push(a);
        }
        if let Some(t) = timer {
            t.write(encoder, 1);
            t.resolve(encoder);
        }
        backend.submit();
        Ok(out)
    }
}

/// The most bytes of textures and buffers one order chain holds on the
/// GPU (2 GiB): at the default tables (350 MB a group) 6 wavelength groups,
/// 18 wavelengths.
pub const CHAIN_BUDGET_BYTES: u64 = 2 << 30;

/// What one wavelength group holds on the GPU at a chain's peak, bytes:
/// about twelve rgba32f scattering textures (the atmosphere's three and its
/// δ-M twin's, the sum, its spare, the order in flight, the previous one's
/// and the Mie quotient's sum and step) and the density (24 bytes a texel); the 2D
/// tables are small.
fn chain_bytes_per_group(r: &aresky_atmosphere::tables::TableResolution) -> u64 {
    r.scattering_texels() as u64 * (12 * 16 + 24)
}

/// 8 × 8 workgroups over the irradiance texture.
fn irradiance_groups(res: &aresky_atmosphere::tables::TableResolution) -> [u32; 3] {
    let [x, y, _] = irradiance_texture_size(res);
    [workgroups(x, 8), workgroups(y, 8), 1]
}

/// 8 × 8 × 1 workgroups over the scattering texture.
fn scattering_groups(res: &aresky_atmosphere::tables::TableResolution) -> [u32; 3] {
    let [x, y, z] = scattering_texture_size(res);
    [workgroups(x, 8), workgroups(y, 8), z]
}

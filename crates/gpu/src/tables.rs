//! The table set in wgpu textures, with the atmosphere's constants in a
//! uniform buffer: bind group 0 of every atmosphere shader
//! (`shaders/atmosphere/`).

use crate::transfer::{read_texture_rgba32f, to_rgba};
use crate::Result;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::physics::phase::PhaseFunction;
use aresky_atmosphere::precompute::phase_convolution::PhaseConvolution;
use aresky_atmosphere::tables::{MieQuotient, Table2D, Table4D, TableResolution, TableSet};
use aresky_frame::gpu::layout::{uniform_bytes, ShaderType, Vec4f, Vec4u};
use wgpu::util::DeviceExt;

/// The aerosol phase function a shader evaluates (`Atmosphere::mie_phase_model`;
/// `PHASE_*` in the WGSL).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseCode {
    None = 0,
    CornetteShanks = 1,
    HenyeyGreenstein = 2,
    Tabulated = 3,
    TwoTermHenyeyGreenstein = 4,
}

impl PhaseCode {
    const ALL: [(&'static str, PhaseCode); 5] = [
        ("NONE", PhaseCode::None),
        ("CORNETTE_SHANKS", PhaseCode::CornetteShanks),
        ("HENYEY_GREENSTEIN", PhaseCode::HenyeyGreenstein),
        ("TABULATED", PhaseCode::Tabulated),
        (
            "TWO_TERM_HENYEY_GREENSTEIN",
            PhaseCode::TwoTermHenyeyGreenstein,
        ),
    ];

    /// The code of `params`' aerosol phase function and its parameters per
    /// channel: (g or g₁, g₂, α), 0 where it has none.
    fn of(params: &AtmosphereParameters) -> (Self, [glam::DVec3; 3]) {
        use glam::DVec3;
        let z = DVec3::ZERO;
        match params.mie.as_ref().map(|m| &m.phase) {
            None => (PhaseCode::None, [z; 3]),
            Some(PhaseFunction::CornetteShanks { g }) => (PhaseCode::CornetteShanks, [*g, z, z]),
            Some(PhaseFunction::HenyeyGreenstein { g }) => {
                (PhaseCode::HenyeyGreenstein, [*g, z, z])
            }
            Some(PhaseFunction::TwoTermHenyeyGreenstein { g1, g2, alpha }) => {
                (PhaseCode::TwoTermHenyeyGreenstein, [*g1, *g2, *alpha])
            }
            Some(PhaseFunction::Tabulated(_)) => (PhaseCode::Tabulated, [z; 3]),
        }
    }
}

/// The constants of `shaders/atmosphere/`, from their Rust twins.
pub fn atmosphere_prelude() -> aresky_frame::gpu::prelude::Prelude {
    use aresky_atmosphere::evaluate::{sky, LOG_FLOOR};
    use aresky_atmosphere::tables::{grid, parameterization};
    let codes = PhaseCode::ALL.map(|(n, c)| (n, c as u32));
    crate::medium::with_medium_constants(aresky_frame::gpu::prelude::Prelude::new())
        .f32("PI", std::f64::consts::PI)
        .f32("LOG_FLOOR", LOG_FLOOR)
        .f32("HORIZON_BAND_MU", sky::HORIZON_BAND_MU)
        .f32("LIFT_MARGIN_M", sky::LIFT_MARGIN_M)
        .f32("MAX_LIFT_FRACTION", sky::MAX_LIFT_FRACTION)
        .f32("IRRADIANCE_MU_S_MIN", parameterization::IRRADIANCE_MU_S_MIN)
        .f32("SHADOW_WEIGHT_MU_S", grid::SHADOW_WEIGHT_MU_S)
        .f32("MU_S_ANGLE_WEIGHT", parameterization::MU_S_ANGLE_WEIGHT)
        .codes("PHASE", &codes)
}

/// The WGSL `Atmosphere` struct.
#[derive(Debug, Clone, Copy, ShaderType)]
pub(crate) struct AtmosphereUniform {
    solar_irradiance: Vec4f,
    solar_radiance: Vec4f,
    ground_albedo: Vec4f,
    mie_phase_g: Vec4f,
    /// The two-term phase function's second asymmetry parameter and the
    /// first lobe's weight.
    mie_phase_g2: Vec4f,
    mie_phase_alpha: Vec4f,
    bottom_radius: f32,
    top_radius: f32,
    mu_s_min: f32,
    sun_angular_radius: f32,
    mie_phase_model: u32,
    phase_points: u32,
    /// 1 where the scattering textures hold multiple scattering alone
    /// (`TableSet::multiple_scattering`) and the shaders integrate single
    /// scattering per ray.
    single_integrated: u32,
    /// Angles of the Mie quotient's shape the pass reads, 0 where it reads
    /// no `TableSet::mie_quotient` (classic tables, or none).
    mie_quotient_points: u32,
    scattering_dims: Vec4u,
    table_dims: Vec4u,
}

fn v4(v: glam::DVec3) -> Vec4f {
    Vec4f([v.x as f32, v.y as f32, v.z as f32, 0.0])
}

impl AtmosphereUniform {
    fn new(
        p: &AtmosphereParameters,
        res: &TableResolution,
        phase_points: u32,
        single_integrated: bool,
        mie_quotient_points: u32,
    ) -> Self {
        let (model, [g, g2, alpha]) = PhaseCode::of(p);
        AtmosphereUniform {
            solar_irradiance: v4(p.solar_irradiance),
            solar_radiance: v4(p.solar_radiance()),
            ground_albedo: v4(p.ground_albedo),
            mie_phase_g: v4(g),
            mie_phase_g2: v4(g2),
            mie_phase_alpha: v4(alpha),
            bottom_radius: p.bottom_radius_m as f32,
            top_radius: p.top_radius_m as f32,
            mu_s_min: p.mu_s_min() as f32,
            sun_angular_radius: p.sun_angular_radius_rad as f32,
            mie_phase_model: model as u32,
            phase_points,
            single_integrated: single_integrated as u32,
            mie_quotient_points,
            scattering_dims: Vec4u([
                res.scattering_r as u32,
                res.scattering_mu as u32,
                res.scattering_mu_s as u32,
                res.scattering_nu as u32,
            ]),
            table_dims: Vec4u([
                res.transmittance_mu as u32,
                res.transmittance_r as u32,
                res.irradiance_mu_s as u32,
                res.irradiance_r as u32,
            ]),
        }
    }
}

/// ln p of the tabulated phase function (one vec4 per point), or one unused
/// entry.
fn phase_table(p: &AtmosphereParameters) -> Vec<[f32; 4]> {
    match p.mie.as_ref().map(|m| &m.phase) {
        Some(PhaseFunction::Tabulated(t)) => t
            .ln_values()
            .iter()
            .map(|v| [v[0] as f32, v[1] as f32, v[2] as f32, 0.0])
            .collect(),
        _ => vec![[0.0; 4]],
    }
}

/// An atmosphere on the GPU: its parameters, its five tables and the bind
/// group the shaders read them through.
pub struct GpuAtmosphere {
    pub params: AtmosphereParameters,
    pub resolution: TableResolution,
    pub optical_depth: wgpu::Texture,
    pub irradiance: wgpu::Texture,
    pub scattering: wgpu::Texture,
    pub single_mie_scattering: wgpu::Texture,
    /// How the orders converged (`TableSet::order_contributions`); empty
    /// where the GPU ran a fixed number of orders.
    pub order_contributions: Vec<f64>,
    /// `TableSet::extrapolated_tail`.
    pub extrapolated_tail: f64,
    /// Whether `scattering` and `single_mie_scattering` hold multiple
    /// scattering alone (`TableSet::multiple_scattering`) and the shaders
    /// integrate single scattering along each ray, as the CPU's
    /// `AtmosphereModel` does where its tables have that pair.
    pub single_integrated: bool,
    /// The Mie part of orders ≥ 2 ÷ its shape (`TableSet::mie_quotient`): the
    /// pass reads it where it integrates single scattering; the
    /// precomputation leaves it here for [`Self::read_tables`].
    pub mie_quotient: wgpu::Texture,
    /// Its shape, where the texture holds one.
    pub mie_quotient_shape: Option<PhaseConvolution>,
    /// The constants (WGSL `Atmosphere`), the phase table and the Mie
    /// quotient's shape the pass reads (one unused entry where it reads
    /// none); bound in `bind_group`.
    pub(crate) uniform: wgpu::Buffer,
    pub(crate) phase: wgpu::Buffer,
    pub(crate) mie_quotient_shape_buffer: wgpu::Buffer,
    pub(crate) layout: wgpu::BindGroupLayout,
    pub(crate) bind_group: wgpu::BindGroup,
}

const TABLE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// The 4D scattering table's 3D texture: (μs · ν, μ, r), ν fastest.
pub(crate) fn scattering_texture_size(r: &TableResolution) -> [u32; 3] {
    [
        (r.scattering_mu_s * r.scattering_nu) as u32,
        r.scattering_mu as u32,
        r.scattering_r as u32,
    ]
}

/// The optical-depth (transmittance) table's texture: (μ, r).
pub(crate) fn transmittance_texture_size(r: &TableResolution) -> [u32; 3] {
    [r.transmittance_mu as u32, r.transmittance_r as u32, 1]
}

/// The irradiance table's texture: (μs, r).
pub(crate) fn irradiance_texture_size(r: &TableResolution) -> [u32; 3] {
    [r.irradiance_mu_s as u32, r.irradiance_r as u32, 1]
}

/// Refuses a resolution whose textures this device cannot hold (wgpu
/// would fail validation with a panic): the scattering table's 3D texture
/// is (μs · ν) × μ × r texels.
pub(crate) fn check_texture_limits(device: &wgpu::Device, r: &TableResolution) -> Result<()> {
    let limits = device.limits();
    let too_big = |what: &str, size: [u32; 3], max: u32| -> Result<()> {
        match size.iter().any(|&n| n > max) {
            true => Err(crate::Error::input(
                "table resolution",
                format!(
                    "the {what} table needs a {} × {} × {} texture; this GPU takes at most {max} texels a side",
                    size[0], size[1], size[2]
                ),
            )),
            false => Ok(()),
        }
    };
    too_big(
        "scattering (μs · ν × μ × r)",
        scattering_texture_size(r),
        limits.max_texture_dimension_3d,
    )?;
    too_big(
        "transmittance",
        transmittance_texture_size(r),
        limits.max_texture_dimension_2d,
    )?;
    too_big(
        "irradiance",
        irradiance_texture_size(r),
        limits.max_texture_dimension_2d,
    )?;
    // The scattering table is read back (the GPU's precomputation) through
    // one buffer of 16 bytes a texel, rows padded to 256 bytes.
    let bytes = aresky_frame::gpu::transfer::readback_bytes(scattering_texture_size(r), 16);
    if bytes > limits.max_buffer_size {
        return Err(crate::Error::input(
            "table resolution",
            format!(
                "the scattering table's read-back needs a {} MiB buffer; this GPU's buffers are at most {} MiB",
                bytes >> 20,
                limits.max_buffer_size >> 20
            ),
        ));
    }
    Ok(())
}

/// An rgba32float table texture, sampled and written by shaders and
/// copied both ways.
pub(crate) fn table_texture(
    device: &wgpu::Device,
    label: &str,
    size: [u32; 3],
    dimension: wgpu::TextureDimension,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: size[2],
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension,
        format: TABLE_FORMAT,
        usage: wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::STORAGE_BINDING
            | wgpu::TextureUsages::COPY_DST
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// Whether the device filters rgba32float textures in hardware; the pass
/// then reads the scattering tables with bilinear samples in (μ, ν)
/// instead of four texel loads per sample.
pub fn hardware_filtering(device: &wgpu::Device) -> bool {
    device
        .features()
        .contains(wgpu::Features::FLOAT32_FILTERABLE)
}

/// Layout of bind group 0 (the atmosphere), as `shaders/atmosphere/bindings.wgsl` declares it.
pub(crate) fn atmosphere_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let vis = wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT;
    let filtering = hardware_filtering(device);
    let texture = |binding, dim, filterable| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: vis,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable },
            view_dimension: dim,
            multisampled: false,
        },
        count: None,
    };
    let tex = |binding, dim| texture(binding, dim, false);
    let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: vis,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let uniform = |binding| buffer(binding, wgpu::BufferBindingType::Uniform);
    let storage = |binding| {
        buffer(
            binding,
            wgpu::BufferBindingType::Storage { read_only: true },
        )
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("aresky atmosphere"),
        entries: &[
            uniform(0),
            tex(1, wgpu::TextureViewDimension::D2),
            tex(2, wgpu::TextureViewDimension::D2),
            texture(3, wgpu::TextureViewDimension::D3, filtering),
            texture(4, wgpu::TextureViewDimension::D3, filtering),
            storage(5),
            wgpu::BindGroupLayoutEntry {
                binding: 6,
                visibility: vis,
                ty: wgpu::BindingType::Sampler(if filtering {
                    wgpu::SamplerBindingType::Filtering
                } else {
                    wgpu::SamplerBindingType::NonFiltering
                }),
                count: None,
            },
            uniform(7),
            texture(8, wgpu::TextureViewDimension::D3, filtering),
            storage(9),
        ],
    })
}

/// The sampler of binding 6: bilinear where the device filters rgba32float,
/// nearest otherwise (then unused: the shaders load texels).
pub(crate) fn table_sampler(device: &wgpu::Device) -> wgpu::Sampler {
    let filter = if hardware_filtering(device) {
        wgpu::FilterMode::Linear
    } else {
        wgpu::FilterMode::Nearest
    };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("aresky tables"),
        mag_filter: filter,
        min_filter: filter,
        ..Default::default()
    })
}

impl GpuAtmosphere {
    /// Empty classic tables of `resolution` for the atmosphere `params` (to
    /// be filled by [`Self::write_tables`] or the GPU precomputation).
    pub fn new(
        device: &wgpu::Device,
        params: &AtmosphereParameters,
        resolution: &TableResolution,
    ) -> Result<Self> {
        Self::with_single(device, params, resolution, false, None)
    }

    /// [`Self::new`], for tables of multiple scattering alone where
    /// `single_integrated` (then single scattering is integrated per ray),
    /// read with the Mie part apart where `quotient_shape` gives its shape.
    fn with_single(
        device: &wgpu::Device,
        params: &AtmosphereParameters,
        resolution: &TableResolution,
        single_integrated: bool,
        quotient_shape: Option<&PhaseConvolution>,
    ) -> Result<Self> {
        resolution
            .validate()
            .map_err(|e| crate::Error::input("table resolution", e.to_string()))?;
        check_texture_limits(device, resolution)?;
        let r = resolution;
        use wgpu::TextureDimension::{D2, D3};
        let optical_depth = table_texture(
            device,
            "aresky optical depth",
            transmittance_texture_size(r),
            D2,
        );
        let irradiance = table_texture(device, "aresky irradiance", irradiance_texture_size(r), D2);
        let size4 = scattering_texture_size(r);
        let scattering = table_texture(device, "aresky scattering", size4, D3);
        let single_mie_scattering =
            table_texture(device, "aresky single Mie scattering", size4, D3);
        let mie_quotient = table_texture(device, "aresky Mie ÷ shape", size4, D3);
        // The pass reads it apart only beside the pair of multiple
        // scattering alone (the classic scattering table holds it whole).
        let read_apart = quotient_shape.filter(|_| single_integrated);
        let shape_data: Vec<[f32; 4]> = match read_apart {
            Some(k) => k
                .values()
                .iter()
                .map(|v| [v.x as f32, v.y as f32, v.z as f32, 0.0])
                .collect(),
            None => vec![[0.0; 4]],
        };
        let mie_quotient_shape_buffer =
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("aresky Mie quotient's shape"),
                contents: bytemuck::cast_slice(&shape_data),
                usage: wgpu::BufferUsages::STORAGE,
            });
        let phase_data = phase_table(params);
        let phase = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("aresky phase table"),
            contents: bytemuck::cast_slice(&phase_data),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let uniform_data = AtmosphereUniform::new(
            params,
            resolution,
            phase_data.len() as u32,
            single_integrated,
            read_apart.map_or(0, |k| k.values().len() as u32),
        );
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("aresky atmosphere constants"),
            contents: &uniform_bytes(&uniform_data),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        // The medium the evaluation integrates through; the bind group keeps it.
        let medium = crate::medium::evaluation_medium(params)?.buffer(device);
        let layout = atmosphere_layout(device);
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("aresky atmosphere"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view(&optical_depth)),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&view(&irradiance)),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&view(&scattering)),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(&view(&single_mie_scattering)),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: phase.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: wgpu::BindingResource::Sampler(&table_sampler(device)),
                },
                wgpu::BindGroupEntry {
                    binding: 7,
                    resource: medium.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 8,
                    resource: wgpu::BindingResource::TextureView(&view(&mie_quotient)),
                },
                wgpu::BindGroupEntry {
                    binding: 9,
                    resource: mie_quotient_shape_buffer.as_entire_binding(),
                },
            ],
        });
        Ok(GpuAtmosphere {
            params: params.clone(),
            resolution: *resolution,
            optical_depth,
            irradiance,
            scattering,
            single_mie_scattering,
            order_contributions: Vec::new(),
            extrapolated_tail: 0.0,
            single_integrated,
            mie_quotient,
            mie_quotient_shape: quotient_shape.cloned(),
            uniform,
            phase,
            mie_quotient_shape_buffer,
            layout,
            bind_group,
        })
    }

    /// Uploads a CPU-precomputed model: where it integrates single
    /// scattering (`AtmosphereModel::integrates_single_scattering`), its
    /// tables of multiple scattering alone, and the shaders integrate single
    /// scattering as the CPU does; else the classic tables (5–10× less work
    /// per pixel, 20–60 % wrong in twilight: `AtmosphereModel::classic`).
    pub fn upload(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        model: &AtmosphereModel,
    ) -> Result<Self> {
        let integrated = model.integrates_single_scattering();
        let shape = model.tables.mie_quotient.as_ref().map(|t| &t.shape);
        let mut a = Self::with_single(
            device,
            &model.params,
            &model.tables.resolution,
            integrated,
            shape,
        )?;
        a.write_tables(queue, &model.tables)?;
        a.order_contributions = model.tables.order_contributions.clone();
        a.extrapolated_tail = model.tables.extrapolated_tail;
        Ok(a)
    }

    /// Copies a table set (of this resolution) into the textures: its
    /// classic scattering pair, or its pair of multiple scattering alone
    /// where this atmosphere integrates single scattering (and `tables`
    /// has that pair).
    pub fn write_tables(&self, queue: &wgpu::Queue, tables: &TableSet) -> Result<()> {
        let write = |texture: &wgpu::Texture, data: &[f32]| {
            let size = texture.size();
            queue.write_texture(
                texture.as_image_copy(),
                bytemuck::cast_slice(&to_rgba(data)),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(size.width * 16),
                    rows_per_image: Some(size.height),
                },
                size,
            );
        };
        let (rayleigh, mie) = match (&tables.multiple_scattering, self.single_integrated) {
            (_, false) => (&tables.scattering, &tables.single_mie_scattering),
            (Some(m), true) => (&m.rayleigh, &m.mie),
            (None, true) => {
                return Err(crate::Error::input(
                    "tables",
                    "have no table of multiple scattering alone, which this atmosphere integrating single scattering reads",
                ))
            }
        };
        write(&self.optical_depth, &tables.optical_depth.data);
        write(&self.irradiance, &tables.irradiance.data);
        write(&self.scattering, &rayleigh.data);
        write(&self.single_mie_scattering, &mie.data);
        if let (Some(two), Some(_)) = (&tables.mie_quotient, &self.mie_quotient_shape) {
            write(&self.mie_quotient, &two.quotient.data);
        }
        Ok(())
    }

    /// Reads the four classic tables back, with the order statistics (an
    /// error where the textures hold multiple scattering alone: the
    /// classic pair is not on the GPU then).
    pub fn read_tables(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<TableSet> {
        if self.single_integrated {
            return Err(crate::Error::input(
                "tables",
                "hold multiple scattering alone (single scattering is integrated per ray); the classic tables are not on the GPU",
            ));
        }
        let rgb = |t: &wgpu::Texture| -> Result<Vec<f32>> {
            Ok(read_texture_rgba32f(device, queue, t)?
                .iter()
                .flat_map(|v| [v[0], v[1], v[2]])
                .collect())
        };
        let r = &self.resolution;
        let dims4 = [
            r.scattering_r,
            r.scattering_mu,
            r.scattering_mu_s,
            r.scattering_nu,
        ];
        Ok(TableSet {
            resolution: *r,
            optical_depth: Table2D {
                width: r.transmittance_mu,
                height: r.transmittance_r,
                data: rgb(&self.optical_depth)?,
            },
            irradiance: Table2D {
                width: r.irradiance_mu_s,
                height: r.irradiance_r,
                data: rgb(&self.irradiance)?,
            },
            scattering: Table4D {
                dims: dims4,
                data: rgb(&self.scattering)?,
            },
            single_mie_scattering: Table4D {
                dims: dims4,
                data: rgb(&self.single_mie_scattering)?,
            },
            // The pass reads the classic tables (`precompute::multiple`
            // derives the table of multiple scattering on the CPU).
            multiple_scattering: None,
            mie_quotient: match &self.mie_quotient_shape {
                Some(shape) => Some(MieQuotient {
                    quotient: Table4D {
                        dims: dims4,
                        data: rgb(&self.mie_quotient)?,
                    },
                    shape: shape.clone(),
                }),
                None => None,
            },
            order_contributions: self.order_contributions.clone(),
            extrapolated_tail: self.extrapolated_tail,
        })
    }

    /// WGSL of the evaluation functions (`shaders/atmosphere/` after
    /// [`atmosphere_prelude`]), to prepend to a shader that uses them with
    /// this bind group as group 0.
    pub fn wgsl() -> String {
        atmosphere_prelude().then(&crate::shaders::join(crate::shaders::ATMOSPHERE))
    }

    /// The bind group layout of group 0.
    pub fn bind_group_layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    /// Bind group 0 for shaders that use [`Self::wgsl`].
    pub fn bind_group(&self) -> &wgpu::BindGroup {
        &self.bind_group
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The uniform's Rust layout is the shader's (naga's reflection).
    #[test]
    fn atmosphere_uniform_matches_the_shader() {
        let rust = aresky_frame::layout_of!(AtmosphereUniform {
            solar_irradiance,
            solar_radiance,
            ground_albedo,
            mie_phase_g,
            mie_phase_g2,
            mie_phase_alpha,
            bottom_radius,
            top_radius,
            mu_s_min,
            sun_angular_radius,
            mie_phase_model,
            phase_points,
            single_integrated,
            mie_quotient_points,
            scattering_dims,
            table_dims,
        });
        // Bound by every atmosphere shader: the pass's source holds it.
        let source = format!(
            "{}\n@group(0) @binding(15) var<uniform> u: Atmosphere;",
            GpuAtmosphere::wgsl()
        );
        aresky_frame::gpu::reflect::check_layout(&rust, &source, "Atmosphere");
    }
}

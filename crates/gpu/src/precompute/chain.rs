//! The GPU backend of the order chain
//! (`aresky_atmosphere::precompute::order_chain`): each step records its
//! dispatches into one command encoder; only [`OrderBackend::total`] (the
//! convergence test, with a tolerance) submits and waits, to read one sum
//! per table row back.
//!
//! Its parameters are the CPU chain's: the wavelength groups of one
//! atmosphere (one group for an RGB atmosphere), every step dispatched once
//! per group. So a spectral atmosphere is one chain on either device, with
//! the same convergence test over all groups at once.

use super::uniforms::PrecomputeUniform;
use super::{field_bytes, irradiance_groups, scattering_groups, texture, texture_3d, workgroups};
use super::{GpuPrecomputer, Step};
use crate::medium::MediumUniform;
use crate::tables::{irradiance_texture_size, scattering_texture_size, GpuAtmosphere};
use crate::timing::GpuTimer;
use crate::{Error, Result};
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::delta_scaling::kept_fraction;
use aresky_atmosphere::precompute::irradiance::order_one_phase_weights;
use aresky_atmosphere::precompute::order_chain::{Ground, OrderBackend, OrderRadiance, Source};
use aresky_atmosphere::precompute::path::ExtinctionEnvelope;
use aresky_atmosphere::precompute::quadrature::RayQuadrature;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::tables::parameterization::IrradianceGrid;
use glam::DVec3;
use std::sync::Arc;
use wgpu::util::DeviceExt;

/// An atmosphere's tables on the GPU, the medium its scattering
/// integrals walk (its quadrature, the chain's envelope) and its group 0
/// (constants, optical depth, phase, that medium).
pub(super) struct GpuMedium {
    pub(super) atmosphere: GpuAtmosphere,
    medium: wgpu::Buffer,
    group: wgpu::BindGroup,
}

/// Single scattering: the medium's own `scattering` (Rayleigh) and
/// `single_mie_scattering` textures (which the δ-M single scattering also
/// reads through the exact group 0, and overwrites).
pub(super) struct GpuSingle {
    rayleigh: wgpu::Texture,
    mie: wgpu::Texture,
}

/// One group's scattering density (`ScatteringDensity::table`'s layout),
/// the order it is of and the kernels whose Mie shape its order-2 Mie part
/// is divided by (the multiple-scattering step divides each order's Mie
/// radiance by it, and multiplies order 2's density back).
pub(super) struct GpuDensity {
    buffer: wgpu::Buffer,
    order: u32,
    kernels: Arc<wgpu::Buffer>,
}

pub(super) struct GpuChain<'a> {
    gpu: &'a GpuPrecomputer,
    settings: &'a PrecomputeSettings,
    /// What the scattering integrals cut their rays by: every wavelength
    /// group's, as the CPU's chain of all groups at once.
    envelope: ExtinctionEnvelope,
    /// How many wavelength groups the chain runs.
    groups: usize,
    pub(super) encoder: wgpu::CommandEncoder,
    /// Group 0 and constants of the first medium (the atmosphere), for the
    /// steps that need only the table sizes.
    first: Option<(wgpu::BindGroup, PrecomputeUniform)>,
    /// Targets the accumulations swap with their sums (one per group).
    spare_scattering: Vec<wgpu::Texture>,
    spare_irradiance: Vec<wgpu::Texture>,
}

impl<'a> GpuChain<'a> {
    pub(super) fn new(
        gpu: &'a GpuPrecomputer,
        settings: &'a PrecomputeSettings,
        groups: usize,
        envelope: ExtinctionEnvelope,
        timer: Option<&GpuTimer>,
    ) -> Self {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        if let Some(t) = timer {
            t.write(&mut encoder, 0);
        }
        GpuChain {
            gpu,
            settings,
            envelope,
            groups,
            encoder,
            first: None,
            spare_scattering: Vec::new(),
            spare_irradiance: Vec::new(),
        }
    }

    fn constants(&self, m: &GpuMedium, order: u32) -> PrecomputeUniform {
        PrecomputeUniform::new(&m.atmosphere.params, self.settings, order)
    }

    fn uniform(&self, m: &GpuMedium, order: u32) -> Result<wgpu::Buffer> {
        Ok(self.gpu.uniform(&self.constants(m, order)))
    }

    /// `params`' medium walked with a rule of `gauss_order` points, cut
    /// by the chain's envelope.
    fn medium_buffer(
        &self,
        params: &AtmosphereParameters,
        gauss_order: usize,
    ) -> Result<wgpu::Buffer> {
        let quad = RayQuadrature::new(params, gauss_order);
        Ok(MediumUniform::new(params, &quad, &self.envelope)?.buffer(&self.gpu.device))
    }

    /// Order 2 reads single-scattering tables, order 3 a radiance.
    fn order_of(source: Source<'_, Self>) -> u32 {
        match source {
            Source::Single(_) => 2,
            Source::Multiple(_) => 3,
        }
    }

    /// The textures a step of group `g` reads `source` from (in_3d_a,
    /// in_3d_b).
    fn inputs<'t>(
        gpu: &'t GpuPrecomputer,
        source: Source<'t, Self>,
        g: usize,
    ) -> (&'t wgpu::Texture, &'t wgpu::Texture) {
        match source {
            Source::Single(s) => (&s[g].rayleigh, &s[g].mie),
            Source::Multiple(t) => (&t[g], &gpu.dummies.sampled_3d),
        }
    }

    /// Group `g`'s three factors of `scale` (three per group, or three
    /// for all).
    fn scale_of(scale: &[f32], g: usize) -> [f32; 3] {
        let s = if scale.len() == 3 {
            scale
        } else {
            &scale[3 * g..3 * g + 3]
        };
        [s[0], s[1], s[2]]
    }

    fn dispatch(
        &mut self,
        pipeline: &wgpu::ComputePipeline,
        group: &wgpu::BindGroup,
        step: &Step,
        groups: [u32; 3],
    ) {
        self.gpu
            .dispatch(&mut self.encoder, pipeline, group, step, groups);
    }

    /// The first medium's group and constants of `order` with factor
    /// `scale`: for the steps that need only the table sizes.
    fn sizes_step(&self, order: u32, scale: [f32; 3]) -> Result<(wgpu::BindGroup, wgpu::Buffer)> {
        let (group, u) = self
            .first
            .as_ref()
            .ok_or_else(|| Error::Device("the order chain has no medium yet".into()))?;
        let u = u.with_order(order).with_scale(scale);
        Ok((group.clone(), self.gpu.uniform(&u)))
    }

    fn scattering_size(&self) -> [u32; 3] {
        scattering_texture_size(&self.settings.resolution)
    }

    fn irradiance_size(&self) -> [u32; 3] {
        irradiance_texture_size(&self.settings.resolution)
    }

    /// Submits what is recorded and starts a new encoder.
    pub(super) fn submit(&mut self) {
        let next = self.gpu.device.create_command_encoder(&Default::default());
        let done = std::mem::replace(&mut self.encoder, next);
        self.gpu.queue.submit([done.finish()]);
    }
}

/// The steps for one wavelength group (the trait's steps run them for
/// each).
impl GpuChain<'_> {
    fn medium_one(&mut self, params: &AtmosphereParameters) -> Result<GpuMedium> {
        let gpu = self.gpu;
        let res = &self.settings.resolution;
        let atmosphere = GpuAtmosphere::new(&gpu.device, params, res)?;
        let t_medium = self.medium_buffer(params, self.settings.transmittance_gauss_order)?;
        let t_uniform = gpu.uniform(&PrecomputeUniform::new(params, self.settings, 1));
        self.dispatch(
            &gpu.pipelines.optical_depth,
            &gpu.atmosphere_group(&atmosphere, &t_medium, false),
            &Step {
                uniform: Some(&t_uniform),
                out_2d: Some(&atmosphere.optical_depth),
                ..Default::default()
            },
            [
                workgroups(res.transmittance_mu as u32, 8),
                workgroups(res.transmittance_r as u32, 8),
                1,
            ],
        );
        let medium = self.medium_buffer(params, self.settings.scattering_gauss_order)?;
        let m = GpuMedium {
            group: gpu.atmosphere_group(&atmosphere, &medium, true),
            medium,
            atmosphere,
        };
        if self.first.is_none() {
            self.first = Some((m.group.clone(), self.constants(&m, 3)));
        }
        Ok(m)
    }

    fn single_scattering_one(&mut self, m: &GpuMedium) -> Result<GpuSingle> {
        let u = self.uniform(m, 1)?;
        let a = &m.atmosphere;
        self.dispatch(
            &self.gpu.pipelines.single,
            &m.group,
            &Step {
                uniform: Some(&u),
                out_3d_a: Some(&a.scattering),
                out_3d_b: Some(&a.single_mie_scattering),
                ..Default::default()
            },
            scattering_groups(&self.settings.resolution),
        );
        Ok(GpuSingle {
            rayleigh: a.scattering.clone(),
            mie: a.single_mie_scattering.clone(),
        })
    }

    fn delta_m_single_one(
        &mut self,
        (exact, exact_single): (&GpuMedium, GpuSingle),
        (chain, chain_single): (&GpuMedium, &GpuSingle),
    ) -> Result<GpuSingle> {
        let gpu = self.gpu;
        let kept = kept_fraction(&exact.atmosphere.params, &chain.atmosphere.params);
        let cap = kept * chain.atmosphere.params.mie_phase(1.0);
        let constants = [kept, cap].map(|v| [v.x as f32, v.y as f32, v.z as f32, 0.0]);
        let constants = gpu
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("aresky δ-M kept fraction and cap"),
                contents: bytemuck::cast_slice(&constants),
                usage: wgpu::BufferUsages::STORAGE,
            });
        let mie = texture_3d(&gpu.device, "aresky δ-M single Mie", self.scattering_size());
        let u = self.uniform(exact, 3)?;
        // The exact group, with its single tables bound (S, p).
        let exact_group = gpu.atmosphere_group_with(&exact.atmosphere, &exact.medium, true, true);
        self.dispatch(
            &gpu.pipelines.delta_m_single,
            &exact_group,
            &Step {
                uniform: Some(&u),
                in_3d_b: Some(&chain_single.mie),
                out_3d_a: Some(&mie),
                kernels: Some(&constants),
                ..Default::default()
            },
            scattering_groups(&self.settings.resolution),
        );
        // Into the medium's own texture: the final tables are its.
        self.encoder.copy_texture_to_texture(
            mie.as_image_copy(),
            exact_single.mie.as_image_copy(),
            mie.size(),
        );
        Ok(GpuSingle {
            rayleigh: chain_single.rayleigh.clone(),
            mie: exact_single.mie,
        })
    }

    fn scattering_density_one(
        &mut self,
        (m, g): (&GpuMedium, usize),
        kernels: &Arc<wgpu::Buffer>,
        source: Source<'_, Self>,
        ground: Ground<'_, Self>,
    ) -> Result<GpuDensity> {
        let gpu = self.gpu;
        let order = Self::order_of(source);
        // The shader takes direct sunlight on the ground exactly at order 2.
        let ground = match (ground, order) {
            (Ground::Direct, 2) => None,
            (Ground::Table(t), 3) => Some(&t[g]),
            _ => {
                return Err(Error::Device(
                    "the GPU's density reads single scattering with direct ground light only"
                        .into(),
                ))
            }
        };
        let res = &self.settings.resolution;
        let density = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("aresky scattering density"),
            size: (24 * res.scattering_texels()) as u64,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let q = &self.settings.density;
        let field = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("aresky density field"),
            size: field_bytes(res, q),
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let u = self.uniform(m, order)?;
        let (a, b) = Self::inputs(gpu, source, g);
        self.dispatch(
            &gpu.pipelines.density_field,
            &m.group,
            &Step {
                uniform: Some(&u),
                in_3d_a: Some(a),
                in_3d_b: Some(b),
                in_2d: ground,
                field: Some(&field),
                ..Default::default()
            },
            [
                (q.polar as u32).div_ceil(64),
                res.scattering_mu_s as u32,
                res.scattering_r as u32,
            ],
        );
        self.dispatch(
            &gpu.pipelines.density,
            &m.group,
            &Step {
                uniform: Some(&u),
                kernels: Some(kernels),
                density: Some(&density),
                field: Some(&field),
                ..Default::default()
            },
            [res.scattering_mu_s as u32, res.scattering_r as u32, 1],
        );
        Ok(GpuDensity {
            buffer: density,
            order,
            kernels: kernels.clone(),
        })
    }

    fn indirect_irradiance_one(
        &mut self,
        (m, g): (&GpuMedium, usize),
        source: Source<'_, Self>,
    ) -> Result<wgpu::Texture> {
        let gpu = self.gpu;
        let res = &self.settings.resolution;
        let order = Self::order_of(source);
        // Order 1 integrates the phase over each cell with weights
        // computed once on the CPU (the CPU kernel's own).
        let weights = (order == 2).then(|| {
            let p = &m.atmosphere.params;
            let w = order_one_phase_weights(
                p,
                &IrradianceGrid { shell: p.shell() },
                res.irradiance_mu_s,
                self.settings.irradiance_polar,
                self.settings.irradiance_azimuth,
            );
            gpu.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("aresky irradiance phase weights"),
                    contents: bytemuck::cast_slice(&w),
                    usage: wgpu::BufferUsages::STORAGE,
                })
        });
        let out = texture(
            &gpu.device,
            "aresky delta irradiance",
            self.irradiance_size(),
        );
        let u = self.uniform(m, order)?;
        let (a, b) = Self::inputs(gpu, source, g);
        self.dispatch(
            &gpu.pipelines.irradiance,
            &m.group,
            &Step {
                uniform: Some(&u),
                in_3d_a: Some(a),
                in_3d_b: Some(b),
                out_2d: Some(&out),
                kernels: weights.as_ref(),
                ..Default::default()
            },
            irradiance_groups(res),
        );
        Ok(out)
    }

    fn multiple_scattering_one(
        &mut self,
        m: &GpuMedium,
        density: &GpuDensity,
    ) -> Result<(wgpu::Texture, wgpu::Texture)> {
        let gpu = self.gpu;
        let out = texture_3d(&gpu.device, "aresky delta multiple", self.scattering_size());
        // The Mie part's radiance ÷ p ⊛ p, apart. The density's order:
        // order 2's holds its Mie part ÷ p ⊛ p already.
        let quotient = texture_3d(&gpu.device, "aresky Mie ÷ shape", self.scattering_size());
        let u = self.uniform(m, density.order)?;
        self.dispatch(
            &gpu.pipelines.multiple,
            &m.group,
            &Step {
                uniform: Some(&u),
                kernels: Some(&density.kernels),
                density: Some(&density.buffer),
                out_3d_a: Some(&out),
                out_3d_b: Some(&quotient),
                ..Default::default()
            },
            scattering_groups(&self.settings.resolution),
        );
        Ok((out, quotient))
    }

    fn scattering_sum_one(&mut self, single: &GpuSingle) -> Result<wgpu::Texture> {
        let sum = texture_3d(
            &self.gpu.device,
            "aresky scattering sum",
            self.scattering_size(),
        );
        self.encoder.copy_texture_to_texture(
            single.rayleigh.as_image_copy(),
            sum.as_image_copy(),
            sum.size(),
        );
        Ok(sum)
    }

    fn irradiance_sum_one(&mut self) -> Result<wgpu::Texture> {
        // wgpu zero-initialises textures.
        Ok(texture(
            &self.gpu.device,
            "aresky irradiance sum",
            self.irradiance_size(),
        ))
    }

    /// sum ← `pipeline`(sum, scale · delta) on the scattering grid (the
    /// accumulations of scattering tables), into a spare it swaps with.
    fn accumulate_3d_one(
        &mut self,
        pipeline: &wgpu::ComputePipeline,
        sum: &mut wgpu::Texture,
        delta: &wgpu::Texture,
        scale: [f32; 3],
    ) -> Result<()> {
        let (group, u) = self.sizes_step(3, scale)?;
        let out = match self.spare_scattering.pop() {
            Some(t) => t,
            None => texture_3d(
                &self.gpu.device,
                "aresky scattering sum",
                self.scattering_size(),
            ),
        };
        self.dispatch(
            pipeline,
            &group,
            &Step {
                uniform: Some(&u),
                in_3d_a: Some(sum),
                in_3d_b: Some(delta),
                out_3d_a: Some(&out),
                ..Default::default()
            },
            scattering_groups(&self.settings.resolution),
        );
        self.spare_scattering.push(std::mem::replace(sum, out));
        Ok(())
    }

    /// [`Self::accumulate_3d_one`] for every group (`scale` as
    /// `OrderBackend::accumulate_scattering` takes it).
    fn accumulate_3d(
        &mut self,
        pipeline: &wgpu::ComputePipeline,
        sum: &mut [wgpu::Texture],
        delta: &[wgpu::Texture],
        scale: &[f32],
    ) -> Result<()> {
        for (g, (s, d)) in sum.iter_mut().zip(delta).enumerate() {
            self.accumulate_3d_one(pipeline, s, d, Self::scale_of(scale, g))?;
        }
        Ok(())
    }

    fn accumulate_irradiance_one(
        &mut self,
        sum: &mut wgpu::Texture,
        e: &wgpu::Texture,
        scale: [f32; 3],
    ) -> Result<()> {
        let (group, u) = self.sizes_step(3, scale)?;
        let out = match self.spare_irradiance.pop() {
            Some(t) => t,
            None => texture(
                &self.gpu.device,
                "aresky irradiance sum",
                self.irradiance_size(),
            ),
        };
        self.dispatch(
            &self.gpu.pipelines.accumulate_irradiance,
            &group,
            &Step {
                uniform: Some(&u),
                in_2d: Some(sum),
                in_2d_b: Some(e),
                out_2d: Some(&out),
                ..Default::default()
            },
            irradiance_groups(&self.settings.resolution),
        );
        self.spare_irradiance.push(std::mem::replace(sum, out));
        Ok(())
    }
}

impl OrderBackend for GpuChain<'_> {
    type Error = Error;
    type Params = Vec<AtmosphereParameters>;
    type Medium = Vec<GpuMedium>;
    type Single = Vec<GpuSingle>;
    type Radiance = Vec<wgpu::Texture>;
    type Irradiance = Vec<wgpu::Texture>;
    type Density = Vec<GpuDensity>;
    type Kernels = Vec<Arc<wgpu::Buffer>>;
    const CHEAP_TOTALS: bool = false;

    fn medium(&mut self, groups: &Vec<AtmosphereParameters>) -> Result<Vec<GpuMedium>> {
        groups.iter().map(|p| self.medium_one(p)).collect()
    }

    fn single_scattering(&mut self, m: &Vec<GpuMedium>) -> Result<Vec<GpuSingle>> {
        m.iter().map(|m| self.single_scattering_one(m)).collect()
    }

    fn phase_kernels(&mut self, chain: &Vec<GpuMedium>) -> Result<Vec<Arc<wgpu::Buffer>>> {
        Ok(chain
            .iter()
            .map(|m| self.gpu.kernels(&m.atmosphere.params, self.settings))
            .collect())
    }

    fn delta_m_single(
        &mut self,
        (exact, exact_single): (&Vec<GpuMedium>, Vec<GpuSingle>),
        (chain, chain_single): (&Vec<GpuMedium>, &Vec<GpuSingle>),
    ) -> Result<Vec<GpuSingle>> {
        exact_single
            .into_iter()
            .enumerate()
            .map(|(g, s)| self.delta_m_single_one((&exact[g], s), (&chain[g], &chain_single[g])))
            .collect()
    }

    fn scattering_density(
        &mut self,
        m: &Vec<GpuMedium>,
        kernels: &Vec<Arc<wgpu::Buffer>>,
        source: Source<'_, Self>,
        ground: Ground<'_, Self>,
    ) -> Result<Vec<GpuDensity>> {
        m.iter()
            .enumerate()
            .map(|(g, medium)| {
                self.scattering_density_one((medium, g), &kernels[g], source, ground)
            })
            .collect()
    }

    fn indirect_irradiance(
        &mut self,
        m: &Vec<GpuMedium>,
        source: Source<'_, Self>,
    ) -> Result<Vec<wgpu::Texture>> {
        m.iter()
            .enumerate()
            .map(|(g, medium)| self.indirect_irradiance_one((medium, g), source))
            .collect()
    }

    fn multiple_scattering(
        &mut self,
        m: &Vec<GpuMedium>,
        density: &Vec<GpuDensity>,
    ) -> Result<OrderRadiance<Vec<wgpu::Texture>>> {
        let (whole, quotients): (Vec<_>, Vec<_>) = m
            .iter()
            .zip(density)
            .map(|(medium, d)| self.multiple_scattering_one(medium, d))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .unzip();
        Ok(OrderRadiance {
            whole,
            mie_quotient: quotients,
        })
    }

    /// Each group's sums recorded, then one submission and one wait for
    /// all of them.
    fn total(&mut self, t: Source<'_, Self>) -> Result<Vec<DVec3>> {
        let gpu = self.gpu;
        let res = &self.settings.resolution;
        let groups = match t {
            Source::Single(s) => s.len(),
            Source::Multiple(r) => r.len(),
        };
        // Three channels per (r, μ) row.
        let rows = 3 * (res.scattering_mu * res.scattering_r) as u64;
        let storage = |usage| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("aresky table total"),
                size: 4 * rows,
                usage,
                mapped_at_creation: false,
            })
        };
        let (group, u) = self.sizes_step(Self::order_of(t), [1.0; 3])?;
        let mut reads = Vec::with_capacity(groups);
        for g in 0..groups {
            let sums = storage(wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
            let read = storage(wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
            let (a, b) = Self::inputs(gpu, t, g);
            self.dispatch(
                &gpu.pipelines.table_total,
                &group,
                &Step {
                    uniform: Some(&u),
                    in_3d_a: Some(a),
                    in_3d_b: Some(b),
                    density: Some(&sums),
                    ..Default::default()
                },
                [
                    workgroups(res.scattering_mu as u32, 8),
                    workgroups(res.scattering_r as u32, 8),
                    1,
                ],
            );
            self.encoder
                .copy_buffer_to_buffer(&sums, 0, &read, 0, 4 * rows);
            reads.push(read);
        }
        self.submit();
        reads
            .iter()
            .map(|read| {
                let bytes = crate::transfer::map_read(&gpu.device, read)?;
                let values: &[f32] = bytemuck::cast_slice(&bytes);
                let mut sum = DVec3::ZERO;
                for row in values.chunks_exact(3) {
                    sum += DVec3::new(row[0] as f64, row[1] as f64, row[2] as f64);
                }
                Ok(sum)
            })
            .collect()
    }

    fn scattering_sum(&mut self, single: &Vec<GpuSingle>) -> Result<Vec<wgpu::Texture>> {
        single.iter().map(|s| self.scattering_sum_one(s)).collect()
    }

    fn irradiance_sum(&mut self) -> Result<Vec<wgpu::Texture>> {
        let groups = self.groups;
        (0..groups).map(|_| self.irradiance_sum_one()).collect()
    }

    fn accumulate_scattering(
        &mut self,
        sum: &mut Vec<wgpu::Texture>,
        delta: &Vec<wgpu::Texture>,
        scale: &[f32],
    ) -> Result<()> {
        let pipeline = &self.gpu.pipelines.accumulate_scattering;
        self.accumulate_3d(pipeline, sum, delta, scale)
    }

    fn accumulate_mie_quotient(
        &mut self,
        sum: &mut Vec<wgpu::Texture>,
        delta: &Vec<wgpu::Texture>,
        scale: &[f32],
    ) -> Result<()> {
        let pipeline = &self.gpu.pipelines.accumulate_mie_quotient;
        self.accumulate_3d(pipeline, sum, delta, scale)
    }

    fn accumulate_irradiance(
        &mut self,
        sum: &mut Vec<wgpu::Texture>,
        e: &Vec<wgpu::Texture>,
        scale: &[f32],
    ) -> Result<()> {
        for (g, (s, d)) in sum.iter_mut().zip(e).enumerate() {
            self.accumulate_irradiance_one(s, d, Self::scale_of(scale, g))?;
        }
        Ok(())
    }
}

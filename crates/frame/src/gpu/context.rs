//! A wgpu device for the atmosphere: Vulkan (wgpu's GL backend on llvmpipe
//! silently drops writes to 3D storage textures), or the renderer's own
//! device when the pass is plugged into an existing program.

use crate::{Error, Result};

/// A device and queue, with what the atmosphere learned about the adapter.
pub struct GpuContext {
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter_info: wgpu::AdapterInfo,
    /// Whether GPU timestamps can be queried (benchmarks).
    pub timestamps: bool,
}

impl GpuContext {
    /// The first Vulkan adapter (a discrete GPU if there is one), with
    /// timestamp queries when the adapter has them.
    pub fn new() -> Result<Self> {
        let instance = vulkan_instance(wgpu::InstanceDescriptor::new_without_display_handle());
        Self::from_instance(&instance, None)
    }

    /// A context whose adapter can present to `surface` (a window's),
    /// created from `instance`.
    pub fn for_surface(instance: &wgpu::Instance, surface: &wgpu::Surface<'_>) -> Result<Self> {
        Self::from_instance(instance, Some(surface))
    }

    fn from_instance(
        instance: &wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self> {
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: surface,
            ..Default::default()
        }))
        .map_err(|e| Error::NoAdapter(e.to_string()))?;
        let wanted = wgpu::Features::TIMESTAMP_QUERY
            | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS
            | wgpu::Features::FLOAT32_FILTERABLE;
        let features = adapter.features() & wanted;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("aresky"),
            required_features: features,
            // The adapter's own limits (wgpu's defaults cap a frame at
            // 8192 px and a binding at 128 MiB on any GPU); each size is
            // checked against them before its texture or buffer is made.
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| Error::Device(e.to_string()))?;
        Ok(GpuContext {
            adapter: adapter.clone(),
            device,
            queue,
            adapter_info: adapter.get_info(),
            timestamps: features.contains(wgpu::Features::TIMESTAMP_QUERY),
        })
    }

    /// Whether the adapter is a CPU driver (lavapipe, llvmpipe): slower
    /// than the CPU paths, so `auto` choices pass it over.
    pub fn is_cpu_driver(&self) -> bool {
        self.adapter_info.device_type == wgpu::DeviceType::Cpu
    }

    /// A one-line description of the adapter ("NVIDIA H100 (Vulkan, …)").
    pub fn describe(&self) -> String {
        let i = &self.adapter_info;
        format!(
            "{} ({:?}, {:?}, driver {})",
            i.name, i.backend, i.device_type, i.driver_info
        )
    }

    /// Refuses a frame of `width` × `height` pixels that this device cannot
    /// hold: its targets' side (`max_texture_dimension_2d`) or the read-back
    /// buffer of an rgba32float target (rows padded to 256 bytes,
    /// `max_buffer_size`). The error names the limit.
    pub fn check_frame_size(&self, width: usize, height: usize) -> Result<()> {
        let limits = self.device.limits();
        let max_side = limits.max_texture_dimension_2d as usize;
        for (flag, v) in [("--width", width), ("--height", height)] {
            if v > max_side {
                return Err(Error::input(
                    format!("{flag} {v}"),
                    format!("this GPU's textures are at most {max_side} pixels a side"),
                ));
            }
        }
        let bytes = super::transfer::readback_bytes([width as u32, height as u32, 1], 16);
        if bytes > limits.max_buffer_size {
            return Err(Error::input(
                format!("--width {width} --height {height}"),
                format!(
                    "a frame's read-back needs a {} MiB buffer; this GPU's buffers are at most {} MiB",
                    bytes >> 20,
                    limits.max_buffer_size >> 20
                ),
            ));
        }
        Ok(())
    }

    /// Waits until the device is idle.
    pub fn wait(&self) -> Result<()> {
        wait(&self.device)
    }
}

/// A Vulkan-only instance (`desc`'s other settings kept): wgpu's GL
/// backend on llvmpipe drops 3D storage-texture writes.
pub fn vulkan_instance(desc: wgpu::InstanceDescriptor) -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN,
        ..desc
    })
}

/// Waits until `device` is idle.
pub fn wait(device: &wgpu::Device) -> Result<()> {
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map(|_| ())
        .map_err(|e| Error::Device(e.to_string()))
}

/// For tests: a context, or `None` with the reason printed when there is no
/// adapter — unless `ARESKY_REQUIRE_GPU=1`, where a missing adapter panics
/// (CI runs the GPU tests on lavapipe and must not skip them).
pub fn test_context() -> Option<GpuContext> {
    match GpuContext::new() {
        Ok(c) => Some(c),
        Err(e) => {
            if std::env::var("ARESKY_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("ARESKY_REQUIRE_GPU=1 but no GPU adapter: {e}");
            }
            eprintln!("skipping GPU test: {e}");
            None
        }
    }
}

//! A buffer the GPU copies results into and the CPU reads without waiting:
//! a frame loop copies into it while it is free, asks for it after the
//! submission, and picks the bytes up on a later frame once the GPU is done
//! — so reading GPU times or an exposure meter never stalls the loop.

use crate::gpu::transfer::map_read;
use crate::{Error, Result};
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;

const FREE: u8 = 0;
const PENDING: u8 = 1;
const MAPPED: u8 = 2;
const FAILED: u8 = 3;

/// A MAP_READ | COPY_DST buffer with its mapping state.
pub struct Readback {
    buffer: wgpu::Buffer,
    state: Arc<AtomicU8>,
}

impl Readback {
    pub fn new(device: &wgpu::Device, size_bytes: u64, label: &str) -> Self {
        Readback {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size_bytes,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            }),
            state: Arc::new(AtomicU8::new(FREE)),
        }
    }

    /// The buffer, to copy into while [`Readback::is_free`].
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Whether a copy may be recorded into it (no read is under way).
    pub fn is_free(&self) -> bool {
        self.state.load(Ordering::Acquire) == FREE
    }

    /// Asks for the contents once the submitted copy is done; call after the
    /// submission that copies into it.
    pub fn request(&self) {
        if self
            .state
            .compare_exchange(FREE, PENDING, Ordering::AcqRel, Ordering::Acquire)
            .is_err()
        {
            return;
        }
        let state = self.state.clone();
        self.buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                state.store(if r.is_ok() { MAPPED } else { FAILED }, Ordering::Release);
            });
    }

    /// The contents if the GPU has finished (polls without blocking), and
    /// the buffer free again; `None` while the read is under way or none was
    /// asked for.
    pub fn try_take(&self, device: &wgpu::Device) -> Result<Option<Vec<u8>>> {
        if self.state.load(Ordering::Acquire) == PENDING {
            device
                .poll(wgpu::PollType::Poll)
                .map_err(|e| Error::Device(e.to_string()))?;
        }
        match self.state.load(Ordering::Acquire) {
            MAPPED => {
                let bytes = self
                    .buffer
                    .slice(..)
                    .get_mapped_range()
                    .map_err(|e| Error::Device(e.to_string()))?
                    .to_vec();
                self.buffer.unmap();
                self.state.store(FREE, Ordering::Release);
                Ok(Some(bytes))
            }
            FAILED => {
                self.state.store(FREE, Ordering::Release);
                Err(Error::Device("a GPU read-back failed to map".into()))
            }
            _ => Ok(None),
        }
    }

    /// The contents of the last submitted copy, waited for (a free buffer
    /// only: benchmarks and scripts).
    pub fn take_now(&self, device: &wgpu::Device) -> Result<Vec<u8>> {
        map_read(device, &self.buffer)
    }
}

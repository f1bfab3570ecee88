//! The wgpu side of the frame: the device, transfers and timestamps.

pub mod context;
pub mod display;
pub mod timing;
pub mod transfer;

pub use context::{test_context, GpuContext};

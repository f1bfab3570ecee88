//! The wgpu side of the frame: the device, transfers, read-backs that do not
//! wait, and timestamps.

pub mod context;
pub mod display;
pub mod layout;
pub mod prelude;
pub mod readback;
pub mod reflect;
pub mod timing;
pub mod transfer;

pub use context::{test_context, GpuContext};

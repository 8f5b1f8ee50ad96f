//! Device creation, shader composition and the structs shared with WGSL.

pub mod context;
pub mod layout;
pub mod readback;
pub mod shader;

pub use context::Gpu;

//! Duality: a physically based wavefront GPU renderer on wgpu.
//!
//! Host side: glTF loading ([`scene`]), BVH build ([`bvh`]), film output ([`film`]), plots ([`plot`]).
//! Device side: WGSL stages in `shaders/`, driven by [`render`].

pub mod bvh;
pub mod cli;
pub mod converge;
pub mod film;
pub mod gpu;
pub mod metrics;
pub mod plot;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod viewer;

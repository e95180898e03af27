//! The gear view's rendering: [`scene`] tessellates a gear set and turns a
//! [`crate::dynamics::Pose`] into body transforms and tooth lights (plain data, tested
//! without a GPU); [`pass`] draws it with wgpu inside an egui paint callback; [`adapter`]
//! probes the adapter and picks its MSAA.

pub mod adapter;
pub mod pass;
pub mod scene;

pub use adapter::{AdapterChoice, AdapterSwitch, Msaa};
pub use pass::{GearPaint, GearPipeline, Globals, SHADER_WGSL, View};
pub use scene::{Frame, Scene};

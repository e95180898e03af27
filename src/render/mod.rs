//! The gear view's rendering: [`scene`] tessellates a gear set and turns a
//! [`crate::dynamics::Pose`] into body transforms and tooth lights (plain data, tested
//! without a GPU); [`pass`] draws it with wgpu inside an egui paint callback.

pub mod pass;
pub mod scene;

pub use pass::{GearPaint, GearPipeline, Globals, SHADER_WGSL, View};
pub use scene::{Frame, Scene};

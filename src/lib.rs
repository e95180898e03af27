//! gearscope: the planetary gear model of Yang, Jiang & Han (2017) with a broken planet
//! tooth, simulated and analysed.
//!
//! Data flows one way: [`gearset`] → [`mesh`] and [`dynamics`] (the stepper streams
//! [`dynamics::Sample`]s) → [`signal`] analysis → outputs. None of these modules
//! depends on a GUI; the desktop explorer ([`app`], drawn by [`render`]) is behind the
//! `gui` feature, the Rerun recorder ([`record`]) behind the `record` feature.

#[cfg(feature = "gui")]
pub mod app;
pub mod compare;
pub mod dynamics;
pub mod fuzz;
pub mod gearset;
pub mod io;
pub mod mesh;
#[cfg(feature = "record")]
pub mod record;
#[cfg(feature = "gui")]
pub mod render;
pub mod report;
pub mod signal;
pub mod sweep;

//! gearscope: the planetary gear model of Yang, Jiang & Han (2017) with a broken planet
//! tooth, simulated and analysed.
//!
//! Data flows one way: [`gearset`] → [`mesh`] and [`dynamics`] (the stepper streams
//! [`dynamics::Sample`]s) → [`signal`] analysis → outputs. None of these modules
//! depends on a GUI.

pub mod dynamics;
pub mod gearset;
pub mod io;
pub mod mesh;
pub mod record;
pub mod report;
pub mod signal;
pub mod sweep;

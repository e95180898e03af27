//! gearscope: the planetary gear model of Yang, Jiang & Han (2017) with a broken planet
//! tooth, simulated and analysed.
//!
//! Data flows one way: [`gearset`] → [`mesh`] and [`dynamics`] (the stepper streams
//! [`dynamics::Sample`]s) → [`signal`] analysis → outputs. None of these modules
//! depends on a GUI; the desktop explorer ([`app`], drawn by [`render`]) is behind the
//! `gui` feature, the Rerun recorder ([`record`]) behind the `record` feature.
//!
//! The user guide is `docs/guide/` (an mdBook) and the contributors' map
//! `ARCHITECTURE.md`. Rustdoc cites the paper by its equations, tables and figures, the
//! guide's chapter on the readings the paper leaves open (`docs/guide/src/readings.md`)
//! as *readings §N* (its register's entries as *readings A1* … *A17*), and the chapter on
//! the energy method and the fault models (`docs/guide/src/fault-models.md`) as
//! *fault-models §N*.

#![warn(missing_docs)]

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

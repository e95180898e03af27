//! The desktop explorer (eframe/egui, wgpu): the planetary stage animated by the gear
//! pass, the simulation on a background thread, and live linked plots in tiles.
//!
//! Data flows one way. The threads ([`worker`], [`analysis`], [`convergence_check`])
//! send what they computed; [`Explorer`] takes it into the [`state::State`] it owns
//! (settings, [`history`], analysis outcomes, lesson, options); the views — the
//! toolbar, the control panel, the lesson panel and the [`panes`] in their
//! [`layout`] — read that state and return [`request::Request`]s, which the explorer
//! does after the frame's views are drawn. No view imports the explorer or changes
//! the state; nothing here computes physics of its own.

pub mod analysis;
mod control_panel;
mod control_widgets;
pub mod controls;
pub mod convergence_check;
pub mod diagnostics;
pub mod explorer;
pub mod export;
mod export_preset;
mod facts;
pub mod failure;
pub mod gear_view;
pub mod heap;
pub mod history;
pub mod keys;
pub mod layout;
pub mod lesson;
mod lesson_panel;
pub mod live;
pub mod measured;
pub mod pace;
pub mod pane;
pub mod panes;
pub mod playback;
pub mod plot_cache;
pub mod plot_data;
pub mod plots;
pub mod request;
pub mod settings;
pub mod spectrogram;
pub mod state;
pub mod stats;
mod submit;
mod threads;
mod toolbar;
pub mod tsa_plot;
mod window;
pub mod worker;

pub use explorer::Explorer;
pub use export::DEFAULT_EXPORT_DIR;
pub use window::{AppError, AppOptions, flatten, run};

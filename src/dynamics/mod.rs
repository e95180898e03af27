//! The dynamic model: assembly, modal analysis, loads and the Newmark stepper.

mod config;
mod kernel;
pub mod modal;
pub mod model;
mod pose;
mod stepper;

pub use config::{ConfigError, RunConfig, SimError};
pub use modal::{ModalResult, ModeClass, natural_frequencies};
pub use model::Model;
pub use pose::Pose;
pub use stepper::{MAX_MESHES, Sample, Simulation, StateView};

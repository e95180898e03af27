//! The dynamic model: assembly, modal analysis, loads and the Newmark stepper.

mod config;
pub mod convergence;
pub mod divergence;
pub mod floquet;
mod kernel;
pub mod load_sharing;
pub mod modal;
pub mod model;
mod pose;
mod profile;
mod sensor;
mod snr;
mod stepper;
pub mod validity;

pub use config::{ConfigError, RunConfig, SimError};
pub use floquet::{Crossing, Stability, StabilityError, crossings, stability};
pub use modal::{ModalResult, ModeClass, natural_frequencies};
pub use model::Model;
pub use pose::Pose;
pub use profile::{PAPER_RUN_UP, ProfileError, SpeedProfile};
pub use snr::{SnrLevel, resolve_snr};
pub use stepper::{MAX_MESHES, Sample, Simulation, StateView};
pub use validity::{Validity, Verdict};

//! Files in and out: streaming sample writers (CSV, WAV) and signal readers.

mod writer;

pub use writer::{Format, SampleWriter, WriteError, incomplete_marker, mesh_column_names};

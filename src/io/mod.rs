//! Files in and out: streaming sample writers (CSV, WAV) and signal readers.

mod reader;
mod writer;

pub use reader::{ReadError, Selection, Signal, read_signal};
pub use writer::{Format, SampleWriter, WriteError, incomplete_marker, mesh_column_names};

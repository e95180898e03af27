//! Files in and out: streaming sample writers (CSV, WAV), signal readers and where a
//! read signal's carrier angle comes from.

mod angle_source;
mod reader;
pub mod text;
mod writer;

pub use angle_source::{AngleError, AngleSource};
pub use reader::{ReadError, Selection, Signal, csv_columns, read_signal};
pub use writer::{Format, SampleWriter, WriteError, incomplete_marker, mesh_column_names};

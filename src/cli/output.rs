//! Standard output that survives a reader who stops early (`gearscope presets | head -1`):
//! `println!` panics on a closed pipe; [`out!`] ends the program quietly instead (status 0:
//! the reader asked for no more) and reports any other write error (status 1).

/// `println!` to standard output, closed pipes handled (see the module docs).
macro_rules! out {
    ($($t:tt)*) => {
        crate::cli::output::write(format_args!("{}\n", format_args!($($t)*)))
    };
}

/// Writes `args` to standard output; a closed pipe ends the program with status 0.
pub fn write(args: std::fmt::Arguments) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_fmt(args).and_then(|()| stdout.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(1);
    }
}

//! An X display for the explorer's window tests: the caller's, or a private Xvfb.

use std::process::{Child, Command};

/// An X display: the caller's, or a private Xvfb started for this test.
pub struct Display {
    pub name: String,
    server: Option<Child>,
}

impl Display {
    pub fn get() -> Self {
        if let Ok(name) = std::env::var("DISPLAY")
            && !name.is_empty()
        {
            return Self { name, server: None };
        }
        // Xvfb picks a free display itself and writes its number to stdout (-displayfd),
        // so tests running at once each get their own server.
        let mut server = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1280x800x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(std::process::Stdio::piped())
            .spawn()
            .expect("no DISPLAY and no Xvfb: run scripts/setup.sh (installs xvfb)");
        let mut line = String::new();
        std::io::BufRead::read_line(
            &mut std::io::BufReader::new(server.stdout.take().unwrap()),
            &mut line,
        )
        .unwrap();
        let name = format!(":{}", line.trim());
        assert!(name.len() > 1, "Xvfb printed no display number");
        Self {
            name,
            server: Some(server),
        }
    }
}

impl Drop for Display {
    fn drop(&mut self) {
        if let Some(s) = &mut self.server {
            let _ = s.kill();
            let _ = s.wait();
        }
    }
}

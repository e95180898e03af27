//! Taking what the explorer shows out of the window (issue 40): a plot's data as CSV, a
//! plot or the whole window as PNG (a screenshot of the window, cropped to the plot),
//! and the settings as a preset TOML. The files go to one folder (`--export-dir`, shown in
//! the *Export* menu), named by what they hold and numbered so that none is overwritten;
//! the newest outcome (the path written, or why not) is shown in the toolbar.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Where the *Export* menu writes unless told otherwise (`--export-dir`), relative to the
/// working directory.
pub const DEFAULT_EXPORT_DIR: &str = "gearscope-exports";

/// A plot that can be exported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlotId {
    /// The mesh stiffness over the time span.
    Stiffness,
    /// The sensor's waveform (or the residual) over the time span.
    Waveform,
    /// The amplitude spectrum (Hz).
    Spectrum,
    /// The envelope spectrum (Hz).
    Envelope,
}

impl PlotId {
    /// Every exportable plot, in the column's order.
    pub const ALL: [PlotId; 4] = [
        PlotId::Stiffness,
        PlotId::Waveform,
        PlotId::Spectrum,
        PlotId::Envelope,
    ];

    /// Its name in file names and the menu.
    pub fn name(self) -> &'static str {
        match self {
            PlotId::Stiffness => "stiffness",
            PlotId::Waveform => "waveform",
            PlotId::Spectrum => "spectrum",
            PlotId::Envelope => "envelope",
        }
    }
}

/// What the *Export* menu asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Request {
    /// The whole window as PNG.
    WindowPng,
    /// A plot as PNG (as drawn).
    PlotPng(PlotId),
    /// A plot's data as CSV (the samples or bins in view, every trace).
    PlotCsv(PlotId),
    /// The settings as a preset TOML.
    Preset,
}

/// A table of numbers: its column names (with units) and its rows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// As CSV text: the header, then one line per row (numbers as Rust prints them: the
    /// shortest text that reads back as the same number).
    pub fn csv(&self) -> String {
        let mut out = self.header.join(",");
        out.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(f64::to_string).collect();
            out.push_str(&line.join(","));
            out.push('\n');
        }
        out
    }
}

/// A file written, and what it leaves out if anything.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Saved {
    /// Where.
    pub path: PathBuf,
    /// What the file does not hold that the view showed (e.g. a record at another rate).
    pub note: Option<String>,
}

/// What became of an export: the file written, or why none was.
pub type Outcome = Result<Saved, String>;

fn saved(path: PathBuf) -> Saved {
    Saved { path, note: None }
}

/// Where the exports go and what became of the newest.
#[derive(Debug)]
pub struct Exports {
    dir: PathBuf,
    /// Outcomes of screenshots, pushed by their callbacks (the renderer's thread).
    pending: Arc<Mutex<Vec<Outcome>>>,
    /// The paths of screenshots asked for: not on disk until the renderer has taken
    /// them, so not free for the next file either.
    reserved: Vec<PathBuf>,
    last: Option<Outcome>,
}

impl Exports {
    /// Exports into `dir` (made when the first file is written).
    pub fn new(dir: PathBuf) -> Self {
        Self {
            dir,
            pending: Arc::default(),
            reserved: Vec::new(),
            last: None,
        }
    }

    /// The folder the files go to.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Takes the outcomes of the screenshots the renderer has taken since.
    pub fn poll(&mut self) {
        let done = self
            .pending
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .drain(..)
            .next_back();
        if done.is_some() {
            self.last = done;
        }
    }

    /// The newest outcome as of the last [`Self::poll`]: the path written, or why
    /// nothing was.
    pub fn newest(&self) -> Option<&Outcome> {
        self.last.as_ref()
    }

    /// The newest outcome now ([`Self::poll`], then [`Self::newest`]).
    pub fn last(&mut self) -> Option<&Outcome> {
        self.poll();
        self.newest()
    }

    /// Writes `text` as `STEM-N.EXT`.
    pub fn text(&mut self, stem: &str, ext: &str, text: &str) {
        self.last = Some(fresh(&self.dir, stem, ext, &self.reserved).and_then(|p| {
            std::fs::write(&p, text)
                .map(|()| saved(p.clone()))
                .map_err(|e| format!("cannot write {}: {e}", p.display()))
        }));
    }

    /// Writes `table` as `STEM-N.csv`; `note` says what it leaves out.
    pub fn csv(&mut self, stem: &str, table: &Table, note: Option<String>) {
        self.text(stem, "csv", &table.csv());
        if let Some(Ok(s)) = self.last.as_mut() {
            s.note = note;
        }
    }

    /// Records an export that could not be made (`why`).
    pub fn failed(&mut self, why: String) {
        self.last = Some(Err(why));
    }

    /// Asks `ctx` for a screenshot of the window and writes it (cropped to `rect`, in
    /// points, when given) as `STEM-N.png` once the renderer has taken it.
    pub fn png(&mut self, ctx: &egui::Context, stem: &str, rect: Option<egui::Rect>) {
        let path = match fresh(&self.dir, stem, "png", &self.reserved) {
            Ok(p) => p,
            Err(e) => {
                self.last = Some(Err(e));
                return;
            }
        };
        self.reserved.push(path.clone());
        let pending = Arc::clone(&self.pending);
        let ppp = ctx.pixels_per_point();
        ctx.request_screenshot(move |image| {
            let image = match rect {
                Some(r) => image.region(&r, Some(ppp)),
                None => (*image).clone(),
            };
            let done = save_png(&path, &image).map(|()| saved(path));
            pending.lock().unwrap_or_else(|e| e.into_inner()).push(done);
        });
    }
}

/// `dir/STEM-N.EXT` for the first N from 1 that names no file and is not `reserved`
/// (`dir` made if need be).
fn fresh(dir: &Path, stem: &str, ext: &str, reserved: &[PathBuf]) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot make {}: {e}", dir.display()))?;
    (1..100_000)
        .map(|n| dir.join(format!("{stem}-{n}.{ext}")))
        .find(|p| !p.exists() && !reserved.contains(p))
        .ok_or_else(|| format!("{}: 99 999 {stem} files already", dir.display()))
}

/// Writes `image` as an RGBA PNG.
pub fn save_png(path: &Path, image: &egui::ColorImage) -> Result<(), String> {
    let [w, h] = image.size;
    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    image::save_buffer(
        path,
        &bytes,
        w as u32,
        h as u32,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| format!("{}: {e}", path.display()))
}

/// The toolbar's *Export* menu.
pub fn menu(ui: &mut egui::Ui, dir: &Path) -> Option<Request> {
    let mut asked = None;
    ui.menu_button("Export", |ui| {
        ui.label(format!("into {}", dir.display()));
        ui.separator();
        let mut item = |ui: &mut egui::Ui, label: String, r: Request| {
            if ui.button(label).clicked() {
                asked = Some(r);
                ui.close();
            }
        };
        item(ui, "Window as PNG".into(), Request::WindowPng);
        for p in PlotId::ALL {
            item(ui, format!("{} plot as PNG", p.name()), Request::PlotPng(p));
            item(ui, format!("{} data as CSV", p.name()), Request::PlotCsv(p));
        }
        ui.separator();
        item(ui, "Save preset (TOML)".into(), Request::Preset);
    })
    .response
    .on_hover_text("Save a plot (PNG, or its data as CSV), the whole window, or the settings as a preset that --preset loads.");
    asked
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_numbered_and_never_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        let mut x = Exports::new(dir.path().join("out"));
        let t = Table {
            header: vec!["time_s".into(), "v".into()],
            rows: vec![vec![0.1, 1.0 / 3.0], vec![0.2, -2.5]],
        };
        x.csv("waveform", &t, None);
        x.csv("waveform", &t, Some("n".into()));
        let second = x.last().unwrap().clone().unwrap();
        assert_eq!(second.path, dir.path().join("out/waveform-2.csv"));
        assert_eq!(second.note.as_deref(), Some("n"));
        let text = std::fs::read_to_string(dir.path().join("out/waveform-1.csv")).unwrap();
        // The numbers read back as themselves.
        assert_eq!(text, "time_s,v\n0.1,0.3333333333333333\n0.2,-2.5\n");
        let back: f64 = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(back, 1.0 / 3.0);
        // Two screenshots asked for in one frame (neither taken yet) get two names.
        let ctx = egui::Context::default();
        x.png(&ctx, "window", None);
        x.png(&ctx, "window", None);
        let out = dir.path().join("out");
        assert_eq!(
            x.reserved,
            [out.join("window-1.png"), out.join("window-2.png")]
        );
        // A folder that cannot be made is said, with its path.
        std::fs::write(dir.path().join("file"), "").unwrap();
        let mut y = Exports::new(dir.path().join("file/sub"));
        y.csv("spectrum", &t, None);
        let e = y.last().unwrap().clone().unwrap_err();
        assert!(e.contains("file/sub"), "{e}");
    }
}

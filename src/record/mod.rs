//! Rerun recording of a run: the sensor signal, mesh stiffness, speeds, the animated
//! gearbox, the final spectrum and envelope spectrum, and the run's parameters.
//!
//! Entity paths (timeline `sim_time`, a duration in seconds):
//! - `signal/ring_accel`: Eq. 18's sensor, m/s², at the sample rate (sensor `paper` or
//!   `both`); `signal/transfer_path`: the housing sensor of the transfer-path model
//!   (`transfer-path` or `both`);
//! - `mesh/sun_planet_N/stiffness`, `mesh/ring_planet_N/stiffness` (N/m) and
//!   `…/pairs_in_contact` (tooth pairs geometrically in mesh);
//! - `speed/carrier_rpm`, `speed/sun_rpm`, `speed/planet_N_rpm` (absolute);
//! - `gearbox/{ring,sun,carrier,planet_N}`: involute outlines (mm, static) under
//!   transforms updated at the animation rate; each fault in red under
//!   `gearbox/{sun,ring,planet_N}/fault_K` (a break truncated, a crack as a line, a spall as a notch);
//!   `gearbox/contacts`: the pitch points of every mesh, labelled with its pairs in contact;
//! - `analysis/spectrum`, `analysis/envelope_spectrum`: bar charts with a frequency
//!   abscissa (Hz) of the analysed window; `analysis/envelope_cursors`: the fault cursors
//!   as bars; `analysis/peaks`: the labelled peaks (Markdown); `analysis/spectrogram`:
//!   the STFT of the analysed window, a tensor [time_frame, frequency_bin] of amplitudes
//!   (m/s², up to 5 kHz) whose axes `analysis/spectrogram_axes` states;
//!   `analysis/order_spectrum`: the order spectrum of the analysed window (bar chart,
//!   abscissa in carrier orders, up to 0.8 × the Nyquist order: the clean range) and
//!   `analysis/tsa`: its time-synchronous average over one carrier revolution (abscissa
//!   the carrier angle in degrees from the carrier's position at the start), both from
//!   the order tracking of [`crate::signal::diagnose`] at z_r ⌈2.5·3⌉ samples per
//!   revolution, the carrier angle integrated from the carrier speed; their revolutions
//!   and the TSA's condition indicators are in `analysis/peaks` (or why they could not
//!   be computed: fewer than 3 revolutions);
//! - `run/parameters`: the preset, its errata and the run settings (Markdown);
//!   `run/status`: complete, or why the run stopped, with the validity verdict;
//!   `run/validity`: the verdict, its reasons and numbers (Markdown with the JSON).
//!
//! Long series (and the animation's transforms) go out with `send_columns` in blocks of
//! 0.1 s, static data in one chunk per entity, all built on the caller's thread: the same
//! run gives the same chunks in the same order (deterministic recordings, compared by
//! `gearscope compare` and `rerun rrd compare`). The file's footer is written when the
//! stream is dropped or flushed, on every path.

use std::f64::consts::TAU;

mod analysis;

use rerun::{RecordingStream, TimeColumn};

use crate::dynamics::load_sharing::LoadShare;
use crate::dynamics::{Pose, Sample, Validity};
use crate::gearset::geometry::{GearShapes, planet_tooth_angle_rad};
use crate::gearset::{FaultyCentral, GearSet};
use crate::mesh::{Fault, Gear, MeshKind};
use crate::signal::BandChoice;

/// Highest frequency of the recorded spectrogram, Hz.
pub const SPECTROGRAM_MAX_HZ: f64 = 5000.0;

/// Timeline of every time series.
pub const TIMELINE: &str = "sim_time";

/// The viewer layout the recording opens to: the animated gearbox and the sensor signal;
/// mesh stiffness and speeds; the final spectra (tabs) and the text documents (tabs).
pub fn blueprint(planets: usize) -> rerun::blueprint::Blueprint {
    use rerun::blueprint::{
        BarChartView, Blueprint, Horizontal, Spatial2DView, Tabs, TextDocumentView, TimeSeriesView,
        Vertical,
    };
    // Entity filters allow `**` only at the end: list the meshes one by one.
    let meshes = |leaf: &str| -> Vec<String> {
        (1..=planets)
            .flat_map(|p| {
                [
                    format!("+ /mesh/sun_planet_{p}/{leaf}"),
                    format!("+ /mesh/ring_planet_{p}/{leaf}"),
                ]
            })
            .collect()
    };
    Blueprint::new(Horizontal::new([
        Vertical::new([
            Spatial2DView::new("gearbox").with_origin("gearbox").into(),
            TimeSeriesView::new("ring acceleration (m/s²)")
                .with_origin("signal")
                .into(),
        ])
        .into(),
        Vertical::new([
            TimeSeriesView::new("mesh stiffness (N/m)")
                .with_origin("mesh")
                .with_contents(meshes("stiffness"))
                .into(),
            TimeSeriesView::new("tooth pairs in contact")
                .with_origin("mesh")
                .with_contents(meshes("pairs_in_contact"))
                .into(),
            TimeSeriesView::new("speeds (rpm)")
                .with_origin("speed")
                .into(),
        ])
        .into(),
        Vertical::new([
            Tabs::new([
                BarChartView::new("envelope spectrum (Hz)")
                    .with_origin("analysis/envelope_spectrum")
                    .into(),
                BarChartView::new("envelope at the fault cursors (Hz)")
                    .with_origin("analysis/envelope_cursors")
                    .into(),
                BarChartView::new("spectrum (Hz)")
                    .with_origin("analysis/spectrum")
                    .into(),
                BarChartView::new("order spectrum (carrier orders)")
                    .with_origin("analysis/order_spectrum")
                    .into(),
                BarChartView::new("TSA (carrier angle, degrees)")
                    .with_origin("analysis/tsa")
                    .into(),
            ])
            .into(),
            Tabs::new([
                TextDocumentView::new("peaks")
                    .with_origin("analysis/peaks")
                    .into(),
                TextDocumentView::new("parameters")
                    .with_origin("run/parameters")
                    .into(),
                TextDocumentView::new("status")
                    .with_origin("run/status")
                    .into(),
            ])
            .into(),
        ])
        .into(),
    ]))
}

/// Errors of the recorder.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// Rerun's SDK failed (its message).
    #[error("rerun: {0}")]
    Rerun(String),
}

fn rr<E: std::fmt::Display>(e: E) -> RecordError {
    RecordError::Rerun(e.to_string())
}

/// Options of a recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordOptions {
    /// Animation frames per second of simulated time.
    pub animation_hz: f64,
    /// Start of the analysed window, s.
    pub analyze_from_s: f64,
    /// The envelope band of the final analysis.
    pub band: BandChoice,
}

/// Columns of the time series, sent every 0.1 s of simulated time: per sample, and per
/// animation frame.
#[derive(Default)]
struct Columns {
    times: Vec<f64>,
    signal: Vec<f64>,
    transfer_path: Vec<f64>,
    carrier_rpm: Vec<f64>,
    sun_rpm: Vec<f64>,
    stiffness: Vec<Vec<f64>>,
    frame_times: Vec<f64>,
    pairs: Vec<Vec<f64>>,
    planet_rpm: Vec<Vec<f64>>,
    frames: Frames,
}

/// The animation frames of a block: poses (translation in mm, rotation in rad) and the
/// contact points.
#[derive(Default)]
struct Frames {
    carrier: Vec<([f32; 3], f32)>,
    ring: Vec<([f32; 3], f32)>,
    sun: Vec<([f32; 3], f32)>,
    planets: Vec<Vec<([f32; 3], f32)>>,
    contact_points: Vec<[f32; 2]>,
    contact_labels: Vec<String>,
    contact_colors: Vec<rerun::Color>,
}

impl Columns {
    fn new(planets: usize) -> Self {
        Self {
            stiffness: vec![Vec::new(); 2 * planets],
            pairs: vec![Vec::new(); 2 * planets],
            planet_rpm: vec![Vec::new(); planets],
            frames: Frames {
                planets: vec![Vec::new(); planets],
                ..Frames::default()
            },
            ..Self::default()
        }
    }
}

/// Sends `arch` as static data at `path` in a chunk of its own, built on this thread:
/// chunks reach the file in the order they are sent, so a recording's content and order
/// depend only on the run (`RecordingStream::log` batches rows on a background thread
/// that flushes its entities in no fixed order).
fn send_static(
    rec: &RecordingStream,
    path: impl Into<rerun::EntityPath>,
    arch: &dyn rerun::AsComponents,
) -> Result<(), RecordError> {
    let chunk = rerun::log::Chunk::builder(path.into())
        .with_archetype(rerun::log::RowId::new(), rerun::TimePoint::default(), arch)
        .build()
        .map_err(rr)?;
    rec.send_chunk(chunk);
    Ok(())
}

/// The id of a recording of the run described by `settings` (everything that determines
/// its content): `gearscope-` and the 64-bit FNV-1a hash of the text, in hex, so the same
/// run gives the same id. FNV-1a (Fowler–Noll–Vo, IETF draft-eastlake-fnv) is written
/// here because std's hasher does not promise a stable output across Rust versions.
pub fn recording_id(settings: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in settings.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("gearscope-{h:016x}")
}

/// Streams one run into a Rerun recording.
pub struct Recorder {
    rec: RecordingStream,
    gs: GearSet,
    opts: RecordOptions,
    fs_hz: f64,
    cols: Columns,
    analysed: Vec<f64>,
    analysed_rpm: f64,
    /// Carrier angle since the start, revolutions (trapezoid rule on the carrier speed),
    /// and the speed of the previous sample, rpm.
    carrier_revs: f64,
    last_rpm: Option<f64>,
    /// The carrier angle at each analysed sample, revolutions.
    analysed_revs: Vec<f64>,
    block: usize,
    frame_every: u64,
    samples: u64,
    with_signal: bool,
    /// Central gears with a fault (their cursors in the final analysis).
    faulty_central: FaultyCentral,
}

/// `[x, y]` in the viewer's 2-D space (mm, y down), from model axes (m, y up).
fn view(x: f64, y: f64) -> [f32; 2] {
    [(x * 1e3) as f32, (-y * 1e3) as f32]
}

fn mm_outline(points: &[[f64; 2]]) -> Vec<[f32; 2]> {
    points.iter().map(|p| view(p[0], p[1])).collect()
}

fn mesh_name(kind: MeshKind, planet: usize) -> String {
    match kind {
        MeshKind::Sun => format!("mesh/sun_planet_{}", planet + 1),
        MeshKind::Ring => format!("mesh/ring_planet_{}", planet + 1),
    }
}

impl Recorder {
    /// Starts a recording of `gs` on `rec`: logs the parameters and the static outlines.
    /// `with_signal` is false for a stiffness-only (rigid-kinematics) recording.
    pub fn new(
        rec: RecordingStream,
        gs: &GearSet,
        parameters_markdown: &str,
        fs_hz: f64,
        opts: RecordOptions,
        with_signal: bool,
    ) -> Result<Self, RecordError> {
        // The recording's name, in place of the SDK's properties (whose start time is the
        // wall clock): see `record`'s builder.
        send_static(
            &rec,
            rerun::EntityPath::properties(),
            &rerun::RecordingInfo::new().with_name(format!("gearscope: {}", gs.name)),
        )?;
        send_static(
            &rec,
            "run/parameters",
            &rerun::TextDocument::from_markdown(parameters_markdown),
        )?;
        let n = gs.planet_count();
        let shapes = GearShapes::of(gs);
        let GearShapes { sun, ring, planet } = shapes;
        let grey = rerun::Color::from_rgb(90, 90, 90);
        let strip =
            |path: String, pts: Vec<[f32; 2]>, color: rerun::Color| -> Result<(), RecordError> {
                send_static(
                    &rec,
                    path,
                    &rerun::LineStrips2D::new([pts])
                        .with_colors([color])
                        .with_radii([0.15]),
                )
            };
        strip(
            "gearbox/sun".into(),
            mm_outline(&sun.outline(0.0, None)),
            rerun::Color::from_rgb(70, 110, 200),
        )?;
        strip(
            "gearbox/ring".into(),
            mm_outline(&ring.outline(0.0, None)),
            grey,
        )?;
        strip(
            "gearbox/ring/housing".into(),
            mm_outline(&circle(shapes.housing_radius_m(), 180)),
            grey,
        )?;
        let rc = gs.carrier_radius_m;
        let mut arms = Vec::new();
        for &psi in &gs.planet_angles_rad {
            arms.push(vec![view(0.0, 0.0), view(rc * psi.cos(), rc * psi.sin())]);
        }
        send_static(
            &rec,
            "gearbox/carrier",
            &rerun::LineStrips2D::new(arms)
                .with_colors([rerun::Color::from_rgb(200, 150, 40)])
                .with_radii([0.6]),
        )?;
        for p in 0..n {
            strip(
                format!("gearbox/planet_{}", p + 1),
                mm_outline(&planet.outline(planet_tooth_angle_rad(gs, p, 1), None)),
                rerun::Color::from_rgb(60, 160, 90),
            )?;
        }
        let me = Self {
            rec,
            gs: gs.clone(),
            opts,
            fs_hz,
            cols: Columns::new(n),
            analysed: Vec::new(),
            analysed_rpm: 0.0,
            carrier_revs: 0.0,
            last_rpm: None,
            analysed_revs: Vec::new(),
            block: (fs_hz / 10.0).round().max(1.0) as usize,
            frame_every: (fs_hz / opts.animation_hz).round().max(1.0) as u64,
            samples: 0,
            with_signal,
            faulty_central: FaultyCentral::default(),
        };
        Ok(me)
    }

    /// Draws every fault on its tooth (red): a break truncated, a crack as a line from the
    /// root, a spall as a notch, under `gearbox/{sun,ring,planet_N}/fault_K`.
    pub fn log_faults(&mut self, faults: &[Fault]) -> Result<(), RecordError> {
        self.faulty_central = crate::mesh::faults::faulty_central(faults);
        for (k, f) in faults.iter().enumerate() {
            let mark = f.mark(&self.gs);
            let gear = match mark.gear {
                Gear::Sun => "sun".to_string(),
                Gear::Ring => "ring".to_string(),
                Gear::Planet(p) => format!("planet_{}", p + 1),
            };
            send_static(
                &self.rec,
                format!("gearbox/{gear}/fault_{}", k + 1),
                &rerun::LineStrips2D::new([mm_outline(&mark.points_m)])
                    .with_colors([rerun::Color::from_rgb(220, 30, 30)])
                    .with_radii([0.35])
                    .with_labels([mark.label]),
            )?;
        }
        Ok(())
    }

    /// Adds one sample: `stiffness` (2N, N/m), and the pose when an animation frame is due.
    pub fn push(&mut self, sample: &Sample, pose: Option<&Pose>) -> Result<(), RecordError> {
        self.samples += 1;
        self.cols.times.push(sample.time_s);
        self.cols.signal.push(sample.signal_m_per_s2);
        self.cols.transfer_path.push(sample.transfer_path_m_per_s2);
        self.cols.carrier_rpm.push(sample.carrier_speed_rpm);
        self.cols.sun_rpm.push(sample.sun_speed_rpm);
        for (c, &k) in self
            .cols
            .stiffness
            .iter_mut()
            .zip(sample.mesh_stiffness_n_per_m())
        {
            c.push(k);
        }
        if let Some(prev) = self.last_rpm {
            self.carrier_revs += (prev + sample.carrier_speed_rpm) / (120.0 * self.fs_hz);
        }
        self.last_rpm = Some(sample.carrier_speed_rpm);
        if self.with_signal && sample.time_s > self.opts.analyze_from_s {
            self.analysed.push(sample.analysed(self.gs.sensor.model));
            self.analysed_rpm += sample.carrier_speed_rpm;
            self.analysed_revs.push(self.carrier_revs);
        }
        if let Some(p) = pose {
            self.frame(p);
        }
        if self.cols.times.len() >= self.block {
            self.send_columns()?;
        }
        Ok(())
    }

    /// Whether the next pushed sample should carry a pose.
    pub fn frame_due(&self) -> bool {
        (self.samples + 1).is_multiple_of(self.frame_every)
    }

    /// Buffers one animation frame (sent with the next block of columns).
    fn frame(&mut self, p: &Pose) {
        let pose = |q: [f64; 3]| {
            let [x, y] = view(q[0], q[1]);
            ([x, y, 0.0], -q[2] as f32)
        };
        let f = &mut self.cols.frames;
        f.carrier.push(pose(p.carrier));
        f.ring.push(pose(p.ring));
        f.sun.push(pose(p.sun));
        let n = p.planets.len();
        let rp = self.gs.planet_base_radius_m / self.gs.pressure_angle_rad.cos();
        for (i, pl) in p.planets.iter().enumerate() {
            f.planets[i].push(pose([pl[0], pl[1], pl[2]]));
            // The planet's own spin, relative to its orbit position, is what its outline
            // was drawn for (tooth 1 facing the sun at t = 0).
            let psi = self.gs.planet_angles_rad[i] + p.carrier[2];
            for (side, mesh) in [(-1.0, i), (1.0, n + i)] {
                let (c, s) = (psi.cos(), psi.sin());
                f.contact_points
                    .push(view(pl[0] + side * rp * c, pl[1] + side * rp * s));
                let pairs = p.pairs.get(mesh).copied().unwrap_or(0);
                f.contact_labels.push(format!("{pairs}"));
                f.contact_colors.push(if pairs >= 2 {
                    rerun::Color::from_rgb(240, 140, 0)
                } else {
                    rerun::Color::from_rgb(240, 220, 0)
                });
            }
        }
        self.cols.frame_times.push(p.time_s);
        for (c, &k) in self.cols.pairs.iter_mut().zip(&p.pairs) {
            c.push(f64::from(k));
        }
        for (c, &r) in self.cols.planet_rpm.iter_mut().zip(&p.planet_rpm) {
            c.push(r);
        }
    }

    /// The buffered frames' transforms (`gearbox/{carrier,ring,sun,planet_N}`) and contact
    /// points (`gearbox/contacts`), as columns on `sim_time`.
    fn send_frames(&self, times: &[f64], f: Frames) -> Result<(), RecordError> {
        if times.is_empty() {
            return Ok(());
        }
        let time = || TimeColumn::new_duration_secs(TIMELINE, times.iter().copied());
        let transforms = |path: String, poses: &[([f32; 3], f32)]| {
            let cols = rerun::Transform3D::update_fields()
                .with_many_translation(poses.iter().map(|p| p.0))
                .with_many_rotation_axis_angle(poses.iter().map(|p| {
                    rerun::RotationAxisAngle::new([0.0, 0.0, 1.0], rerun::Angle::from_radians(p.1))
                }))
                .columns_of_unit_batches()
                .map_err(rr)?;
            self.rec.send_columns(path, [time()], cols).map_err(rr)
        };
        transforms("gearbox/carrier".into(), &f.carrier)?;
        transforms("gearbox/ring".into(), &f.ring)?;
        transforms("gearbox/sun".into(), &f.sun)?;
        for (i, poses) in f.planets.iter().enumerate() {
            transforms(format!("gearbox/planet_{}", i + 1), poses)?;
        }
        let per_frame = f.contact_points.len() / times.len();
        let cols = rerun::Points2D::update_fields()
            .with_positions(f.contact_points)
            .with_radii(vec![1.2_f32; per_frame * times.len()])
            .with_colors(f.contact_colors)
            .with_labels(f.contact_labels)
            .columns(std::iter::repeat_n(per_frame, times.len()))
            .map_err(rr)?;
        self.rec
            .send_columns("gearbox/contacts", [time()], cols)
            .map_err(rr)
    }

    fn scalars(&self, path: String, times: &[f64], values: &[f64]) -> Result<(), RecordError> {
        if values.is_empty() {
            return Ok(());
        }
        let time = TimeColumn::new_duration_secs(TIMELINE, times.iter().copied());
        let cols = rerun::Scalars::update_fields()
            .with_scalars(values.iter().copied())
            .columns_of_unit_batches()
            .map_err(rr)?;
        self.rec.send_columns(path, [time], cols).map_err(rr)
    }

    fn send_columns(&mut self) -> Result<(), RecordError> {
        let n = self.gs.planet_count();
        let c = std::mem::replace(&mut self.cols, Columns::new(n));
        if self.with_signal {
            let sensor = self.gs.sensor.model;
            if sensor.has_paper() {
                self.scalars("signal/ring_accel".into(), &c.times, &c.signal)?;
            }
            if sensor.has_transfer_path() {
                self.scalars("signal/transfer_path".into(), &c.times, &c.transfer_path)?;
            }
            self.scalars("speed/carrier_rpm".into(), &c.times, &c.carrier_rpm)?;
            self.scalars("speed/sun_rpm".into(), &c.times, &c.sun_rpm)?;
        }
        for j in 0..2 * n {
            let kind = if j < n { MeshKind::Sun } else { MeshKind::Ring };
            let name = mesh_name(kind, j % n);
            self.scalars(format!("{name}/stiffness"), &c.times, &c.stiffness[j])?;
            self.scalars(
                format!("{name}/pairs_in_contact"),
                &c.frame_times,
                &c.pairs[j],
            )?;
        }
        for (p, rpm) in c.planet_rpm.iter().enumerate() {
            self.scalars(format!("speed/planet_{}_rpm", p + 1), &c.frame_times, rpm)?;
        }
        self.send_frames(&c.frame_times, c.frames)
    }

    /// Logs the planets' load shares of the run (`run/load_share/mean/planetN` and
    /// `…/peak/planetN`, L_n of the mean and of the peak sun-mesh forces over the judged
    /// window, and `run/load_share/k_gamma`), static scalars.
    pub fn log_load_shares(
        &mut self,
        mean: &LoadShare,
        peak: &LoadShare,
    ) -> Result<(), RecordError> {
        for (what, share) in [("mean", mean), ("peak", peak)] {
            for (n, l) in share.load_share.iter().enumerate() {
                send_static(
                    &self.rec,
                    format!("run/load_share/{what}/planet{}", n + 1),
                    &rerun::Scalars::new([*l]),
                )?;
            }
        }
        send_static(
            &self.rec,
            "run/load_share/k_gamma",
            &rerun::Scalars::new([mean.k_gamma]),
        )
    }

    /// Sends what is buffered, the analysis (runs with a signal), the validity verdict
    /// (dynamic runs) and the status, then flushes.
    pub fn finish(mut self, status: &str, validity: Option<&Validity>) -> Result<(), RecordError> {
        self.send_columns()?;
        if self.with_signal && self.analysed.len() >= 1024 {
            self.log_analysis()?;
        }
        let status = match validity {
            Some(v) => {
                let json = serde_json::to_string_pretty(v).unwrap_or_default();
                let mut md = format!("## Validity: **{}**\n\n", v.verdict.name());
                for r in &v.reasons {
                    md.push_str(&format!("- {r}\n"));
                }
                md.push_str(&format!("\n```json\n{json}\n```\n"));
                send_static(
                    &self.rec,
                    "run/validity",
                    &rerun::TextDocument::from_markdown(md),
                )?;
                format!("{status}; validity: {}", v.verdict.name())
            }
            None => status.to_string(),
        };
        send_static(
            &self.rec,
            "run/status",
            &rerun::TextDocument::from_markdown(format!("**{status}**")),
        )?;
        self.rec.flush_blocking().map_err(rr)
    }
}

fn circle(r: f64, n: usize) -> Vec<[f64; 2]> {
    (0..=n)
        .map(|i| {
            let a = TAU * i as f64 / n as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recording_ids_are_fnv1a() {
        // FNV-1a 64 test vectors (draft-eastlake-fnv, appendix C): "" and "a".
        assert_eq!(recording_id(""), "gearscope-cbf29ce484222325");
        assert_eq!(recording_id("a"), "gearscope-af63dc4c8601ec8c");
        assert_ne!(recording_id("p = 1"), recording_id("p = 0.9"));
    }
}

//! Manufacturing and assembly errors as data (`[[errors]]` in a preset, `--error SPEC`):
//! run-outs, planet pin-hole position errors, cumulative pitch errors and profile errors,
//! one kind per file. Each is a displacement along the lines of action of the meshes it
//! touches, positive where it presses the teeth together (the mesh model turns them
//! into each mesh's excitation e_j(γ), `mesh/excitation.rs`).
//!
//! Spec grammar, in the style of the fault specs: `KIND@GEAR,key=value,...` with KIND
//! `runout`, `pin`, `pitch` or `profile` and GEAR `sun`, `ring`, `carrier` or
//! `planet1..planetN`. Lengths are given in µm and kept in m.

mod lines;
mod pin;
mod pitch;
mod profile;
mod runout;

use serde::Serialize;

use super::GearSet;
use super::spec_keys::{Keys, split_spec};
pub use lines::{ErrorLine, lines};
pub use pin::PinError;
pub use pitch::{PitchErrors, PitchSource};
pub use profile::ToothProfileError;
pub use runout::RunOut;

/// The spec grammar, for messages.
pub const ERROR_SPEC_HELP: &str = "KIND@GEAR[,key=value...]: runout@GEAR,amplitude_um=A[,phase_deg=P] (GEAR sun, ring, carrier or planetN); pin@planetN,tangential_um=T,radial_um=R; pitch@GEAR,rms_um=S,seed=K or pitch@GEAR,errors_um=[e1,e2,...] (one per tooth); profile@GEAR,amplitude_um=A[,harmonics=[h1,h2,...]]";

/// The largest error amplitude a spec accepts, µm (a millimetre: far beyond any
/// manufacturing tolerance, small enough that a typo is caught).
pub const MAX_ERROR_UM: f64 = 1000.0;

/// The gear (or carrier) an error sits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ErrorGear {
    /// The sun.
    Sun,
    /// The ring.
    Ring,
    /// The carrier (its run-out moves every planet pin alike).
    Carrier,
    /// Planet n, 0-based.
    Planet(usize),
}

impl ErrorGear {
    fn parse(text: &str) -> Option<Self> {
        match text {
            "sun" => Some(Self::Sun),
            "ring" => Some(Self::Ring),
            "carrier" => Some(Self::Carrier),
            _ => text
                .strip_prefix("planet")
                .and_then(|n| n.parse::<usize>().ok())
                .filter(|&n| n >= 1)
                .map(|n| Self::Planet(n - 1)),
        }
    }

    /// The name in specs: `sun`, `ring`, `carrier`, `planet1`…
    pub fn name(self) -> String {
        match self {
            Self::Sun => "sun".into(),
            Self::Ring => "ring".into(),
            Self::Carrier => "carrier".into(),
            Self::Planet(n) => format!("planet{}", n + 1),
        }
    }

    /// Its number of teeth in `gs` (None for the carrier).
    pub fn teeth(self, gs: &GearSet) -> Option<u32> {
        match self {
            Self::Sun => Some(gs.teeth.sun),
            Self::Ring => Some(gs.teeth.ring),
            Self::Planet(_) => Some(gs.teeth.planet),
            Self::Carrier => None,
        }
    }

    /// Whether `gs` has this gear (a planet index below its planet count).
    fn check(self, gs: &GearSet) -> Result<(), String> {
        match self {
            Self::Planet(n) if n >= gs.planet_count() => Err(format!(
                "planet{} does not exist: allowed planet1..planet{} (preset `{}`)",
                n + 1,
                gs.planet_count(),
                gs.name
            )),
            _ => Ok(()),
        }
    }
}

/// One manufacturing or assembly error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum ManufacturingError {
    /// Eccentricity (run-out) of a gear or the carrier.
    RunOut(RunOut),
    /// A planet pin-hole position error.
    Pin(PinError),
    /// Cumulative pitch (indexing) errors, per tooth.
    Pitch(PitchErrors),
    /// A profile error (static transmission error per tooth mesh).
    Profile(ToothProfileError),
}

/// A bad error spec or one that does not fit the gear set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid error `{spec}`: {reason}")]
pub struct ErrorSpecError {
    /// The spec as given.
    pub spec: String,
    /// What is wrong with it, and what is allowed.
    pub reason: String,
}

/// A length key given in µm within ±[`MAX_ERROR_UM`] (or [0, max] when `signed` is
/// false), in m.
fn micrometres(k: &mut Keys, key: &str, default: Option<f64>, signed: bool) -> Result<f64, String> {
    let lo = if signed { -MAX_ERROR_UM } else { 0.0 };
    Ok(k.number(key, default, lo, MAX_ERROR_UM)? * 1e-6)
}

impl ManufacturingError {
    /// Parses `spec` and checks it against `gs` (gear, planet, tooth count); random pitch
    /// errors are drawn here, from their seed.
    pub fn parse(spec: &str, gs: &GearSet) -> Result<Self, ErrorSpecError> {
        let err = |reason: String| ErrorSpecError {
            spec: spec.to_string(),
            reason,
        };
        let (kind, head, parts) =
            split_spec(spec).ok_or_else(|| err(format!("expected {ERROR_SPEC_HELP}")))?;
        let head = head.trim();
        let gear = ErrorGear::parse(head).ok_or_else(|| {
            err(format!(
                "unknown gear `{head}`: allowed sun, ring, carrier, planet1..planet{}",
                gs.planet_count()
            ))
        })?;
        gear.check(gs).map_err(err)?;
        let mut keys = Keys::from_parts(parts).map_err(err)?;
        let e = match kind {
            "runout" => Self::RunOut(RunOut::from_keys(&mut keys, gear).map_err(err)?),
            "pin" => Self::Pin(PinError::from_keys(&mut keys, gear).map_err(err)?),
            "pitch" => Self::Pitch(PitchErrors::from_keys(&mut keys, gear, gs).map_err(err)?),
            "profile" => Self::Profile(ToothProfileError::from_keys(&mut keys, gear).map_err(err)?),
            other => {
                return Err(err(format!(
                    "unknown error kind `{other}`: allowed runout, pin, pitch, profile"
                )));
            }
        };
        if let Some(k) = keys.unused() {
            return Err(err(format!("unknown key `{k}` for {kind}")));
        }
        Ok(e)
    }

    /// The spec that parses back to this error (lengths in µm).
    pub fn spec(&self) -> String {
        match self {
            Self::RunOut(e) => e.spec(),
            Self::Pin(e) => e.spec(),
            Self::Pitch(e) => e.spec(),
            Self::Profile(e) => e.spec(),
        }
    }

    /// Whether it changes nothing (every amplitude zero).
    pub fn is_noop(&self) -> bool {
        match self {
            Self::RunOut(e) => e.amplitude_m == 0.0,
            Self::Pin(e) => e.tangential_m == 0.0 && e.radial_m == 0.0,
            Self::Pitch(e) => e.errors_m.iter().all(|&x| x == 0.0),
            Self::Profile(e) => e.amplitude_m == 0.0 || e.harmonics.iter().all(|&h| h == 0.0),
        }
    }
}

/// The error specs in one line (the explorer's hover text; `--error`'s help says more).
pub const SPEC_HELP: &str = "runout@GEAR,amplitude_um=A[,phase_deg=P] (GEAR sun, ring, carrier, planetN); pin@planetN,tangential_um=T,radial_um=R; pitch@GEAR,rms_um=S,seed=K or errors_um=[...]; profile@GEAR,amplitude_um=A[,harmonics=[...]]. ISO quality 6: run-out 11-14 um, profile 5 um";

/// `specs` parsed and checked against `gs`, appended to its errors (the CLI's
/// `--error`s after the preset's `[[errors]]`).
pub fn add_specs(gs: &mut GearSet, specs: &[String]) -> Result<(), ErrorSpecError> {
    for s in specs {
        let e = ManufacturingError::parse(s, gs)?;
        gs.errors.push(e);
    }
    Ok(())
}

/// The errors' specs joined by `; ` (`none` when there are none), for outputs.
pub fn describe(errors: &[ManufacturingError]) -> String {
    let specs: Vec<String> = errors
        .iter()
        .filter(|e| !e.is_noop())
        .map(ManufacturingError::spec)
        .collect();
    if specs.is_empty() {
        "none".into()
    } else {
        specs.join("; ")
    }
}

/// A µm figure for a spec: the f64 nearest `x_m` × 1e6 whose product with 1e-6 (how a
/// spec is read) is `x_m` again, in its shortest form, so that a spec parses back to the
/// same error (the plain product where no neighbour within 4 ulps is).
fn um(x_m: f64) -> String {
    let v = x_m * 1e6;
    let (mut up, mut down) = (v, v);
    for _ in 0..=4 {
        for c in [up, down] {
            if c * 1e-6 == x_m {
                return format!("{c}");
            }
        }
        (up, down) = (up.next_up(), down.next_down());
    }
    format!("{v}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn yang() -> GearSet {
        GearSet::load("yang2017").unwrap()
    }

    #[test]
    fn specs_round_trip() {
        let gs = yang();
        for spec in [
            "runout@sun,amplitude_um=12,phase_deg=30",
            "runout@carrier,amplitude_um=5",
            "runout@planet2,amplitude_um=11.5",
            "pin@planet1,tangential_um=10,radial_um=-4",
            "pitch@ring,rms_um=5,seed=3",
            "profile@sun,amplitude_um=2,harmonics=[1,0.5,-0.25]",
        ] {
            let e = ManufacturingError::parse(spec, &gs).unwrap();
            let again = ManufacturingError::parse(&e.spec(), &gs).unwrap();
            assert_eq!(again, e, "{spec} -> {}", e.spec());
        }
        let listed: Vec<String> = (0..gs.teeth.sun)
            .map(|i| format!("{}", i as f64 * 0.1))
            .collect();
        let spec = format!("pitch@sun,errors_um=[{}]", listed.join(","));
        let e = ManufacturingError::parse(&spec, &gs).unwrap();
        assert_eq!(ManufacturingError::parse(&e.spec(), &gs).unwrap(), e);
    }

    #[test]
    fn bad_specs_name_the_value_and_the_allowed_range() {
        let gs = yang();
        for (spec, needle) in [
            ("dent@sun,amplitude_um=1", "unknown error kind `dent`"),
            ("runout@moon,amplitude_um=1", "unknown gear `moon`"),
            ("runout@planet4,amplitude_um=1", "allowed planet1..planet3"),
            (
                "runout@sun,amplitude_um=-1",
                "amplitude_um = -1 is outside [0, 1000]",
            ),
            ("runout@sun", "`amplitude_um` is required"),
            ("runout@sun,amplitude_um=1,foo=2", "unknown key `foo`"),
            ("pin@sun,tangential_um=1", "sits on a planet"),
            ("pin@planet1,tangential_um=2000", "outside [-1000, 1000]"),
            ("pitch@carrier,rms_um=1,seed=1", "sun, ring or a planet"),
            (
                "pitch@sun,errors_um=[1,2]",
                "27 values (one per tooth of the sun), got 2",
            ),
            ("pitch@sun,rms_um=1", "`seed` is required"),
            (
                "pitch@sun,rms_um=1,seed=1.5",
                "seed = 1.5 is not a whole number",
            ),
            (
                "pitch@sun,rms_um=1,seed=1,errors_um=[1]",
                "either rms_um and seed or errors_um",
            ),
            ("profile@sun,amplitude_um=1,harmonics=[]", "harmonics"),
            (
                "runout@sun;amplitude_um=1",
                "unknown gear `sun;amplitude_um=1`",
            ),
            ("runout", "expected KIND@GEAR"),
        ] {
            let e = ManufacturingError::parse(spec, &gs)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains(needle) && e.contains("invalid error"),
                "{spec}: {e}"
            );
        }
    }

    #[test]
    fn zero_errors_are_noops_and_describe_says_none() {
        let gs = yang();
        let zero = ManufacturingError::parse("runout@sun,amplitude_um=0", &gs).unwrap();
        assert!(zero.is_noop());
        assert_eq!(describe(&[zero]), "none");
        let pin = ManufacturingError::parse("pin@planet1,tangential_um=10", &gs).unwrap();
        assert_eq!(describe(&[pin]), "pin@planet1,tangential_um=10,radial_um=0");
    }
}

//! Tooth faults as data (issue 10): a broken tooth, a root crack or a flank spall on any
//! tooth of any gear, any number at once (one per tooth).
//!
//! A fault is written `KIND@GEAR#TOOTH[,key=value...]` (`break@planet1#1,size=0.5`,
//! `crack@sun#3,depth=0.5`, `spall@ring#10,start=0.3,length=0.2,width=0.5`), on the
//! command line (`--fault`) or in a preset's `[[faults]]`. Each kind is one file here
//! implementing [`ToothFault`]: it says in which meshes it acts and how it changes the
//! pair that holds its tooth ([`Effect`]); the mesh model turns that into the stiffness
//! the stepper is handed.
//!
//! Contact positions: X in [0, ε] pitches along the path (readings A6: in the sun
//! mesh X = 0 is at the planet's root and the sun's tip; in the ring mesh at the planet's
//! tip and the ring's root). `start`/`length` of a spall and the lost arc of a break are
//! measured on the faulted tooth's own flank, from its root.

mod breakage;
mod crack;
mod marks;
mod spall;
mod spec;

pub(crate) use crate::gearset::spec_keys::Keys;
pub use breakage::Break;
pub use crack::Crack;
pub use marks::FaultMark;
pub use spall::{Flank, Spall};
pub use spec::SPEC_HELP;

use super::MeshKind;
use crate::gearset::{GearSet, StiffnessModel};

/// Which gear a tooth belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Gear {
    /// The sun.
    Sun,
    /// The ring.
    Ring,
    /// Planet index, 0-based (written `planet1`.. in specs).
    Planet(usize),
}

impl Gear {
    /// The gear's name in specs: `sun`, `ring`, `planet1`…
    pub fn name(self) -> String {
        match self {
            Self::Sun => "sun".into(),
            Self::Ring => "ring".into(),
            Self::Planet(p) => format!("planet{}", p + 1),
        }
    }

    fn parse(s: &str) -> Option<Self> {
        match s {
            "sun" => Some(Self::Sun),
            "ring" => Some(Self::Ring),
            _ => {
                // planet0 is no gear (found by fuzzing: `n - 1` overflowed).
                let n: usize = s.strip_prefix("planet")?.parse().ok()?;
                n.checked_sub(1).map(Self::Planet)
            }
        }
    }

    /// Teeth of this gear in `gs`.
    pub fn teeth(self, gs: &GearSet) -> u32 {
        match self {
            Self::Sun => gs.teeth.sun,
            Self::Ring => gs.teeth.ring,
            Self::Planet(_) => gs.teeth.planet,
        }
    }
}

/// The mesh a central gear's tooth meets (None for a planet, which has two).
pub(crate) fn central_mesh(gear: Gear) -> Option<MeshKind> {
    match gear {
        Gear::Sun => Some(MeshKind::Sun),
        Gear::Ring => Some(MeshKind::Ring),
        Gear::Planet(_) => None,
    }
}

/// One tooth: gear and tooth number (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ToothRef {
    /// The gear.
    pub gear: Gear,
    /// The tooth's number on it, 1-based.
    pub tooth: u32,
}

/// How a fault changes the pair holding its tooth, over the open interval
/// `from < X < to` of contact positions (pitches); healthy elsewhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Effect {
    /// Start of the interval, pitches of contact position X.
    pub from: f64,
    /// Its end, pitches.
    pub to: f64,
    /// What happens inside it.
    pub rule: Rule,
}

/// What happens inside an [`Effect`]'s interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// The pair carries nothing (lost contact arc).
    Lost,
    /// Only this share of the face width carries load (a spall, fault-models §6.2).
    FaceWidth(f64),
    /// The tooth has a root crack of this depth (fraction of q_ref, §6.1).
    Crack(f64),
}

/// Where a fault's tooth sits in one mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshContext {
    /// The sun–planet or the ring–planet mesh.
    pub kind: MeshKind,
    /// Contact ratio ε of the mesh.
    pub contact_ratio: f64,
    /// The faulted tooth's root is at X = 0 (else at X = ε).
    pub root_at_start: bool,
}

impl MeshContext {
    /// The open X-interval of the flank fraction [f0, f1] measured from the root.
    pub fn flank_interval(&self, f0: f64, f1: f64) -> (f64, f64) {
        let e = self.contact_ratio;
        if self.root_at_start {
            (f0 * e, f1 * e)
        } else {
            ((1.0 - f1) * e, (1.0 - f0) * e)
        }
    }
}

/// One kind of tooth fault (one file per kind).
pub trait ToothFault {
    /// Its spec keyword: `break`, `crack`, `spall`.
    fn kind(&self) -> &'static str;
    /// Its parameters as spec keys (`size=0.5`).
    fn params(&self) -> String;
    /// True when it changes nothing (size 0): the model drops it, so the run is the
    /// healthy one bit for bit.
    fn is_noop(&self) -> bool;
    /// Why the stiffness model cannot represent it, if it cannot.
    fn unsupported(&self, model: StiffnessModel, at: ToothRef) -> Option<String>;
    /// Its effect in one mesh (None: it does not act there).
    fn effect(&self, ctx: &MeshContext, at: ToothRef) -> Option<Effect>;
}

/// A fault of any kind on one tooth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// The faulted tooth.
    pub at: ToothRef,
    /// The fault and its parameters.
    pub kind: FaultKind,
}

/// The fault kinds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// A broken tooth (the lost fraction of its contact arc).
    Break(Break),
    /// A root crack.
    Crack(Crack),
    /// A flank spall.
    Spall(Spall),
}

impl FaultKind {
    fn get(&self) -> &dyn ToothFault {
        match self {
            Self::Break(f) => f,
            Self::Crack(f) => f,
            Self::Spall(f) => f,
        }
    }
}

/// A bad fault spec or a fault that does not fit the gear set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid fault `{spec}`: {reason}")]
pub struct FaultError {
    /// The spec as given (`KIND@GEAR#TOOTH,key=value…`).
    pub spec: String,
    /// What is wrong with it, and what is allowed.
    pub reason: String,
}

impl Fault {
    /// The paper's broken planet tooth (`--breakage/--planet/--tooth`).
    pub fn planet_break(planet: usize, tooth: u32, size: f64) -> Self {
        Self {
            at: ToothRef {
                gear: Gear::Planet(planet),
                tooth,
            },
            kind: FaultKind::Break(Break { size }),
        }
    }

    /// The canonical spec, e.g. `break@planet1#1,size=0.5`.
    pub fn spec(&self) -> String {
        let f = self.kind.get();
        format!(
            "{}@{}#{},{}",
            f.kind(),
            self.at.gear.name(),
            self.at.tooth,
            f.params()
        )
    }

    /// The kind's keyword.
    pub fn kind_name(&self) -> &'static str {
        self.kind.get().kind()
    }

    /// True when it changes nothing.
    pub fn is_noop(&self) -> bool {
        self.kind.get().is_noop()
    }

    /// Its effect in one mesh, for the tooth's place in it.
    pub fn effect(&self, ctx: &MeshContext) -> Option<Effect> {
        self.kind.get().effect(ctx, self.at)
    }

    /// Checks the gear and tooth against `gs` and the kind against its stiffness model.
    pub fn check(&self, gs: &GearSet) -> Result<(), FaultError> {
        let err = |reason: String| FaultError {
            spec: self.spec(),
            reason,
        };
        let n = gs.planet_count();
        if let Gear::Planet(p) = self.at.gear
            && p >= n
        {
            return Err(err(format!(
                "planet{} does not exist: allowed sun, ring, planet1..planet{n}",
                p + 1
            )));
        }
        let z = self.at.gear.teeth(gs);
        if self.at.tooth == 0 || self.at.tooth > z {
            return Err(err(format!(
                "tooth {} is out of range: {} has teeth 1..={z}",
                self.at.tooth,
                self.at.gear.name()
            )));
        }
        if let Some(why) = self
            .kind
            .get()
            .unsupported(gs.mesh.stiffness_model, self.at)
        {
            return Err(err(why));
        }
        Ok(())
    }
}

/// Checks a list of faults against `gs`: each one, and at most one per tooth.
pub fn check_all(faults: &[Fault], gs: &GearSet) -> Result<(), FaultError> {
    for (i, f) in faults.iter().enumerate() {
        f.check(gs)?;
        if let Some(g) = faults[..i].iter().find(|g| g.at == f.at) {
            return Err(FaultError {
                spec: f.spec(),
                reason: format!(
                    "{} tooth {} already has a fault (`{}`): one fault per tooth",
                    f.at.gear.name(),
                    f.at.tooth,
                    g.spec()
                ),
            });
        }
    }
    Ok(())
}

/// A run's faults: the preset's `[[faults]]`, then `breakage` (the shorthand), then the
/// `extra` specs, checked together against `gs` (what the CLI and the explorer both use).
pub fn gather(
    gs: &GearSet,
    breakage: Option<Fault>,
    extra: &[String],
) -> Result<Vec<Fault>, FaultError> {
    let mut out = Vec::with_capacity(gs.fault_specs.len() + extra.len() + 1);
    for spec in &gs.fault_specs {
        out.push(Fault::parse(spec).map_err(|e| FaultError {
            reason: format!("{} (preset `{}` [[faults]])", e.reason, gs.name),
            ..e
        })?);
    }
    out.extend(breakage);
    for spec in extra {
        out.push(Fault::parse(spec)?);
    }
    check_all(&out, gs)?;
    Ok(out)
}

/// The fault specs joined by `; ` (`healthy` when there are none), for outputs.
pub fn describe(faults: &[Fault]) -> String {
    if faults.iter().all(Fault::is_noop) {
        "healthy".into()
    } else {
        faults
            .iter()
            .filter(|f| !f.is_noop())
            .map(Fault::spec)
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// The kinematics of `gs` at `rpm` as a simulated run is labelled: the model's mesh rate
/// ([`crate::gearset::Kinematics::at_model_mesh_rate`]) and the central gears that
/// `faults` touch (their f_sf / f_rf cursors).
pub fn model_kinematics(
    gs: &crate::gearset::GearSet,
    faults: &[Fault],
    rpm: f64,
) -> crate::gearset::Kinematics {
    crate::gearset::Kinematics::new(gs, rpm)
        .at_model_mesh_rate(gs)
        .with_faulty_central(faulty_central(faults))
}

/// Which central gears carry a fault (the analysis draws their f_sf / f_rf cursors).
pub fn faulty_central(faults: &[Fault]) -> crate::gearset::FaultyCentral {
    let on = |g: Gear| faults.iter().any(|f| f.at.gear == g && !f.is_noop());
    crate::gearset::FaultyCentral {
        sun: on(Gear::Sun),
        ring: on(Gear::Ring),
    }
}

//! The fault spec grammar: `KIND@GEAR#TOOTH[,key=value...]`.

use super::{Break, Crack, Fault, FaultError, FaultKind, Gear, Spall, ToothRef};
use crate::gearset::spec_keys::{Keys, split_spec};

/// The spec grammar, for messages.
pub const SPEC_HELP: &str = "KIND@GEAR#TOOTH[,key=value...]: KIND break (size), crack (depth[, angle_deg]) or spall (start, length, width[, depth_mm][, flank]); GEAR sun, ring or planet1..planetN";

impl Fault {
    /// Parses a spec (syntax only; [`Fault::check`] fits it to a gear set).
    pub fn parse(spec: &str) -> Result<Self, FaultError> {
        let err = |reason: String| FaultError {
            spec: spec.to_string(),
            reason,
        };
        let (kind, head, parts) =
            split_spec(spec).ok_or_else(|| err(format!("expected {SPEC_HELP}")))?;
        let (gear, tooth) = head
            .split_once('#')
            .ok_or_else(|| err(format!("expected GEAR#TOOTH after `@`, got `{head}`")))?;
        let gear = Gear::parse(gear.trim()).ok_or_else(|| {
            err(format!(
                "unknown gear `{gear}`: allowed sun, ring, planet1..planetN"
            ))
        })?;
        let tooth: u32 = tooth
            .trim()
            .parse()
            .map_err(|_| err(format!("tooth `{tooth}` is not a whole number >= 1")))?;
        let mut keys = Keys::from_parts(parts).map_err(err)?;
        let kind = match kind.trim() {
            "break" => FaultKind::Break(Break::from_keys(&mut keys).map_err(err)?),
            "crack" => FaultKind::Crack(Crack::from_keys(&mut keys).map_err(err)?),
            "spall" => FaultKind::Spall(Spall::from_keys(&mut keys, gear).map_err(err)?),
            other => {
                return Err(err(format!(
                    "unknown fault kind `{other}`: allowed break, crack, spall"
                )));
            }
        };
        if let Some(k) = keys.unused() {
            return Err(err(format!("unknown key `{k}` for {}", kind.get().kind())));
        }
        Ok(Self {
            at: ToothRef { gear, tooth },
            kind,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gearset::GearSet;
    use crate::mesh::faults::check_all;

    #[test]
    fn specs_round_trip_and_bad_ones_name_the_problem() {
        for spec in [
            "break@planet1#1,size=0.5",
            "crack@sun#3,depth=0.6,angle_deg=45",
            "spall@ring#10,start=0.3,length=0.2,width=0.5,depth_mm=0.5",
            "spall@planet2#4,start=0.3,length=0.2,width=0.5,depth_mm=0.1,flank=ring",
        ] {
            let f = Fault::parse(spec).unwrap();
            assert_eq!(Fault::parse(&f.spec()).unwrap(), f, "{spec}");
        }
        let gs = GearSet::load("yang2017").unwrap();
        for (spec, needle) in [
            ("dent@sun#1", "unknown fault kind `dent`"),
            ("break@moon#1,size=1", "unknown gear `moon`"),
            ("break@planet4#1,size=1", "planet4 does not exist"),
            ("break@planet0#1,size=0.5", "unknown gear `planet0`"),
            ("break@sun#28,size=1", "1..=27"),
            ("break@sun#1,size=1.5", "size = 1.5 is outside [0, 1]"),
            ("break@sun#1,size=1,foo=2", "unknown key `foo`"),
            ("crack@planet1#1,depth=0.5", "energy"),
            (
                "spall@sun#1,start=0.8,length=0.4,width=0.5",
                "start + length",
            ),
        ] {
            let e = Fault::parse(spec)
                .and_then(|f| f.check(&gs).map(|_| f))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains(needle) && e.contains("invalid fault"),
                "{spec}: {e}"
            );
        }
        let twice = [
            Fault::parse("break@sun#2,size=1").unwrap(),
            Fault::parse("spall@sun#2,start=0,length=0.5,width=0.5").unwrap(),
        ];
        let e = check_all(&twice, &gs).unwrap_err().to_string();
        assert!(e.contains("one fault per tooth"), "{e}");
    }
}

//! The kernel tests' run: yang2017 at 237 rpm with p = 1 on planet 1, under a contact
//! law with 50 µm of backlash on both mesh types, from rest with the carrier given a unit
//! angular acceleration.

use super::{Core, Kernel, StepParams};
use crate::dynamics::RunConfig;
use crate::dynamics::model::{self, Model};
use crate::gearset::{ContactModel, GearSet};
use crate::mesh::{Fault, MeshModel};

/// Every contact law, the paper's first.
pub(super) const CONTACT_LAWS: [ContactModel; 3] = [
    ContactModel::Linear,
    ContactModel::Separation,
    ContactModel::Backlash,
];

/// The run's model, mesh stiffness and step constants.
pub(super) struct Rig {
    model: Model,
    pub(super) mesh: MeshModel,
    params: StepParams,
}

impl Rig {
    pub(super) fn new(contact: ContactModel) -> Self {
        Self::with_errors(contact, &[])
    }

    /// The run with the manufacturing errors `specs` (the excited step loop).
    pub(super) fn with_errors(contact: ContactModel, specs: &[&str]) -> Self {
        Self::realistic(contact, specs, 0.0)
    }

    /// The run with the manufacturing errors `specs` and tooth friction `mu`.
    pub(super) fn realistic(contact: ContactModel, specs: &[&str], mu: f64) -> Self {
        let mut gs = GearSet::load("yang2017").unwrap();
        gs.friction.coeff = mu;
        let specs: Vec<String> = specs.iter().map(|s| s.to_string()).collect();
        crate::gearset::errors::add_specs(&mut gs, &specs).unwrap();
        gs.mesh.contact.model = contact;
        gs.mesh.contact.sun_backlash_m = 50e-6;
        gs.mesh.contact.ring_backlash_m = 50e-6;
        let mut config = RunConfig::paper(237.0);
        config.faults = vec![Fault::planet_break(0, 1, 1.0)];
        Self {
            model: Model::new(&gs, gs.mass_matrix),
            mesh: MeshModel::new(&gs, &config.faults).unwrap(),
            params: StepParams::for_run(&gs, &config),
        }
    }

    /// A kernel at the run's start.
    pub(super) fn core(&self) -> Core<18, 6> {
        let mut core = Core::<18, 6>::new(&self.model, self.params.clone());
        let mut a0 = [0.0; 18];
        a0[model::CARRIER + 2] = 1.0;
        core.set_state(&self.mesh, &[0.0; 18], &[0.0; 18], &a0);
        core
    }
}

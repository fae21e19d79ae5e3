//! What the rig is: its drives (rotary, mast, pump drive, each a motor with the one [`Gearbox`]
//! type and its efficiencies: [`drives`]; or assembled from a motor, an inverter and a gear
//! unit bought apart and derated for the site: [`parts`]), and the mud pump ([`crate::hydraulics::Pump`]). The
//! envelope ([`crate::envelope`]), the job ([`crate::mission`]) and the torsion model take their
//! drives from here; the tracks' traction drive shares the [`Gearbox`].
//!
//! Left out: hydraulic drives (the diesel-hydraulic rig is not modelled here), the rod loader's
//! mechanics (a power and a time in [`crate::mission::Handling`]).

pub mod drives;
pub mod parts;

pub use drives::{
    Drive, DriveCurve, DrivePoint, Gearbox, Heating, LimitKind, RatedCurve, TabulatedCurve, Thermal,
};
pub use parts::{Cooling, GearUnit, Inverter, Motor, Site, assemble};

use crate::hydraulics::Pump;

/// The rig's actuators.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    /// The rotary (turns the string).
    pub rotary: Drive,
    /// The mast (pushes and pulls the string along its stroke).
    pub mast: Drive,
    /// The mud pump: its limits and efficiency.
    pub pump: Pump,
    /// Drive of the pump (for its electrical input only; the pump's own limits apply).
    pub pump_drive: Drive,
}

impl Rig {
    /// Table I rotary and mast, the reference pump (see [`Pump::reference`]) and its drive.
    pub fn reference() -> Self {
        Self {
            rotary: Drive::reference_rotary(),
            mast: Drive::reference_mast(),
            pump: Pump::reference(),
            pump_drive: Drive::reference_pump(),
        }
    }
}

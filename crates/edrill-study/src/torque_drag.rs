//! `torque-drag`: soft-string torque & drag of the scenario's `[operation]`, from the tool to
//! the rig ([`edrill::friction::torque_drag`]).

use crate::{Result, Study, Warning};
use edrill::friction::{StationLoad, TorqueDrag, torque_drag};
use serde::Serialize;

/// What `edrill torque-drag --json` prints: the loads at the rig (SI) and along the string.
/// Each field's name ends in its unit (`_m`, `_n`, `_nm`, `_w`).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TorqueDragReport {
    /// The scenario's name.
    pub scenario: String,
    /// The string model (soft or stiff string).
    pub model: edrill::friction::Model,
    /// The operation's direction.
    pub motion: edrill_scenario::Motion,
    /// String in the hole, m.
    pub string_length_m: f64,
    /// Axial force at the rig, N; tension positive.
    pub rig_axial_force_n: f64,
    /// Torque at the rig, N·m.
    pub rig_torque_nm: f64,
    /// The wall's drag at the rig, N.
    pub rig_drag_force_n: f64,
    /// The wall's friction torque at the rig, N·m.
    pub rig_friction_torque_nm: f64,
    /// Power lost to wall friction by the mast, W.
    pub friction_power_mast_w: f64,
    /// Power lost to wall friction by the rotary, W.
    pub friction_power_rotary_w: f64,
    /// The mast's power, W.
    pub mast_power_w: f64,
    /// The rotary's power, W.
    pub rotary_power_w: f64,
    /// Largest wall normal force, N/m.
    pub max_normal_force_n_per_m: f64,
    /// The scenario's warnings.
    pub warnings: Vec<Warning>,
    /// The loads along the string, tool to rig.
    pub stations: Vec<StationLoad>,
}

impl Study {
    /// Soft-string torque & drag of the scenario's `[operation]` from the tool to the rig.
    pub fn torque_drag(&self) -> Result<TorqueDragReport> {
        let s = &self.scenario;
        let input = s.torque_drag_input();
        let geometry = s.string_geometry()?;
        let TorqueDrag { stations, rig } = torque_drag(&geometry, &input);
        Ok(TorqueDragReport {
            scenario: s.name.clone(),
            model: input.string.model,
            motion: s.operation.motion,
            string_length_m: geometry.length(),
            rig_axial_force_n: rig.axial_force,
            rig_torque_nm: rig.torque,
            rig_drag_force_n: rig.drag_force,
            rig_friction_torque_nm: rig.friction_torque,
            friction_power_mast_w: rig.friction_power_mast,
            friction_power_rotary_w: rig.friction_power_rotary,
            mast_power_w: rig.axial_force * input.axial_speed,
            rotary_power_w: rig.torque * input.rotary_speed,
            max_normal_force_n_per_m: stations
                .iter()
                .map(|st| st.normal_force_n_per_m)
                .fold(0.0, f64::max),
            warnings: self.warnings.clone(),
            stations,
        })
    }
}

//! Where each drilling pass's returns flow: the holes on either side of the tool, shared by the
//! job's pump pressure and the frac-out check ([`crate::fracout::job_phases`]) so that both
//! see the same circuit.
//!
//! The pilot bore (and a trip-in, through the reamed hole) has one path, the annulus of its own
//! bit's hole around the rods back to the rig. A ream or the pullback has two ([`crate::hydraulics::return_path`]): toward the rig, the
//! hole of the pass before it around the rods; toward the far pit, the hole this pass cuts (or
//! follows) around what lies in it behind the tool: the rods for a ream, the product pipe for a
//! pullback that pulls one (the rods otherwise).
//!
//! With the circuit pressure model the job's pump pressure during a ream or the pullback is
//! [`crate::hydraulics::return_path::pump_pressure`] with the tool at its position: the split
//! of the frac-out check. The pilot bore keeps the circuit's own `hole_diameter`, and the
//! paper's linear law is unchanged.

use super::state::PhaseKind;
use super::{Job, Phase, Prepared};
use crate::Error;
use crate::bore::BorePath;
use crate::hydraulics::return_path::{ReturnPath, pump_pressure_unchecked};
use crate::hydraulics::{Conduit, PressureModel};

/// The holes around the tool of one drilling pass, m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PassHoles {
    /// Hole between the tool and the rig: the pilot's own bit, else the pass before's hole, m.
    pub hole_to_rig: f64,
    /// Outer diameter of the rods in it, m.
    pub rods_diameter: f64,
    /// Behind the tool toward the far pit: (the hole this pass makes, what lies in it), m;
    /// `None` for the pilot bore (no hole behind the bit).
    pub behind: Option<(f64, f64)>,
}

/// For each phase of `phases`, the holes of a drilling pass (module doc); `None` for the other
/// phases and for a ream or pullback with no hole before it.
pub fn pass_holes(phases: &[Phase], rods_diameter: f64) -> Vec<Option<PassHoles>> {
    let mut hole: Option<f64> = None;
    phases
        .iter()
        .map(|phase| {
            let Phase::Drilling(pass) = phase else {
                return None;
            };
            let d = pass.tool.diameter();
            let holes = match (pass.kind, hole) {
                // A trip-in runs the rods out through the hole the last pass left, its own.
                (PhaseKind::PilotBore | PhaseKind::TripIn, _) => Some(PassHoles {
                    hole_to_rig: d,
                    rods_diameter,
                    behind: None,
                }),
                (PhaseKind::Reaming, Some(h)) => Some(PassHoles {
                    hole_to_rig: h,
                    rods_diameter,
                    behind: Some((d, rods_diameter)),
                }),
                (PhaseKind::Pullback, Some(h)) => Some(PassHoles {
                    hole_to_rig: h,
                    rods_diameter,
                    behind: Some((
                        d,
                        pass.pipe
                            .as_ref()
                            .map_or(rods_diameter, |p| p.input().pipe.outer_diameter),
                    )),
                }),
                _ => None,
            };
            if holes.is_some() {
                hole = Some(d);
            }
            holes
        })
        .collect()
}

/// Depth below the entry of the point at measured length `s` of `path`, m.
fn depth_at(path: &BorePath, s: f64) -> f64 {
    path.stations(path.length().max(f64::MIN_POSITIVE), s)
        .ok()
        .and_then(|st| st.last().map(|p| p.z))
        .unwrap_or(0.0)
}

impl Job {
    /// The holes of every phase, checked where the circuit model uses them.
    pub(super) fn pass_holes_checked(&self) -> Result<Vec<Option<PassHoles>>, Error> {
        let holes = pass_holes(&self.phases, self.string.rods().outer_diameter);
        if matches!(self.pressure, PressureModel::Circuit { .. }) {
            for (phase, h) in holes.iter().enumerate() {
                let Some(PassHoles {
                    hole_to_rig,
                    rods_diameter,
                    behind: Some((hole, inside)),
                }) = *h
                else {
                    continue;
                };
                for (hole_diameter, pipe_diameter, side) in [
                    (hole_to_rig, rods_diameter, "toward the rig"),
                    (hole, inside, "toward the far pit"),
                ] {
                    Conduit::Annulus {
                        hole_diameter,
                        pipe_diameter,
                    }
                    .validate()
                    .map_err(|e| Error::BadPhase {
                        phase,
                        kind: self.phases[phase].kind().to_string(),
                        reason: format!("the returns {side}: {e}"),
                    })?;
                }
            }
        }
        Ok(holes)
    }

    /// The pump's pressure with `flow` and the tool at `tool` in phase `phase`, Pa (module
    /// doc): the split returns of a ream or pullback under the circuit model, else the
    /// pressure model with the string in the hole.
    pub(super) fn pump_pressure(
        &self,
        prepared: &Prepared,
        phase: usize,
        flow: f64,
        tool: f64,
    ) -> f64 {
        let tool = tool.max(0.0);
        let holes = prepared.holes.get(phase).copied().flatten();
        match (&self.pressure, holes) {
            (
                PressureModel::Circuit { .. },
                Some(PassHoles {
                    hole_to_rig,
                    rods_diameter,
                    behind: Some((hole, inside)),
                }),
            ) => {
                let length = self.bore_length();
                let z = depth_at(&self.path, tool);
                let z_exit = depth_at(&self.path, length);
                let to_rig = ReturnPath {
                    hole_diameter: hole_to_rig,
                    pipe_diameter: rods_diameter,
                    length: tool.min(length),
                    head: z,
                };
                let to_exit = ReturnPath {
                    hole_diameter: hole,
                    pipe_diameter: inside,
                    length: (length - tool).max(0.0),
                    head: z - z_exit,
                };
                pump_pressure_unchecked(&self.pressure, flow, &to_rig, &to_exit).total
            }
            _ => self.pressure.pressure_unchecked(flow, tool, 0.0).total,
        }
    }
}

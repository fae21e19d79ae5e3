//! The work cycle as an explicit state machine (the paper's Stateflow chart, Figures 13a/b).
//!
//! A job is a list of phases run in order. Inside a drilling phase the rod cycle repeats: drill
//! one mast stroke, stop, handle a rod, resume. A pilot bore and a trip-in add rods (break the
//! spindle joint, return the mast, load a rod, make up both joints); reaming and pullback remove
//! them (break the string joint, unload the rod, return the mast, make up the spindle to the
//! string). Every
//! transition is a case of [`next`], a pure function of the state and what the physics observed.

use serde::Serialize;

/// The phases of a job (paper Table III).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum PhaseKind {
    /// Tracking into position and anchoring.
    Installation,
    /// The pilot bore: a small tool pushed from the rig to the exit, rods added one by one.
    PilotBore,
    /// Changing the tool at the exit side, setting up the next pass.
    ToolChange,
    /// Reaming: a larger tool pulled back toward the rig, rods removed one by one.
    Reaming,
    /// Running the rods back out through the reamed hole to the exit, rods added one by one,
    /// cutting nothing: after a ream has brought the string home, the pullback needs it at the
    /// exit.
    TripIn,
    /// Pulling the product pipe in behind the reamer.
    Pullback,
    /// Lifting the anchors and tracking away.
    Uninstall,
}

impl std::fmt::Display for PhaseKind {
    /// In words, for messages: "pilot bore", "tool change", …
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Installation => "installation",
            Self::PilotBore => "pilot bore",
            Self::ToolChange => "tool change",
            Self::Reaming => "reaming",
            Self::TripIn => "trip-in",
            Self::Pullback => "pullback",
            Self::Uninstall => "uninstall",
        })
    }
}

impl std::fmt::Display for HandlingStep {
    /// In words, for messages: "break joint", "load rod", …
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::BreakJoint => "break joint",
            Self::LoadRod => "load rod",
            Self::UnloadRod => "unload rod",
            Self::MastReturn => "mast return",
            Self::MakeJoint => "make joint",
        })
    }
}

impl std::fmt::Display for Activity {
    /// In words, for messages: "stroke", "rod handling (break joint)", …
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Tracking => f.write_str("tracking"),
            Self::Positioning => f.write_str("positioning"),
            Self::Anchoring => f.write_str("anchoring"),
            Self::Setup => f.write_str("setup"),
            Self::Stroke => f.write_str("stroke"),
            Self::Handling(step) => write!(f, "rod handling ({step})"),
        }
    }
}

impl PhaseKind {
    /// The string is in the hole and the mast strokes (pilot bore, reaming, trip-in, pullback).
    pub fn is_drilling(self) -> bool {
        matches!(
            self,
            Self::PilotBore | Self::Reaming | Self::TripIn | Self::Pullback
        )
    }

    /// Rods are added while the string goes in, removed while it comes out.
    pub fn adds_rods(self) -> bool {
        matches!(self, Self::PilotBore | Self::TripIn)
    }

    /// The handling steps between two strokes, in order.
    pub fn rod_cycle(self) -> &'static [HandlingStep] {
        use HandlingStep::*;
        match self {
            Self::PilotBore | Self::TripIn => &[BreakJoint, MastReturn, LoadRod, MakeJoint],
            Self::Reaming | Self::Pullback => &[BreakJoint, UnloadRod, MastReturn, MakeJoint],
            _ => &[],
        }
    }

    fn first_activity(self) -> Activity {
        match self {
            Self::Installation => Activity::Tracking,
            Self::Uninstall => Activity::Anchoring,
            Self::ToolChange => Activity::Setup,
            Self::PilotBore | Self::Reaming | Self::TripIn | Self::Pullback => Activity::Stroke,
        }
    }
}

/// One step of handling a rod.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum HandlingStep {
    /// The rotary unscrews a joint, the grippers holding the string.
    BreakJoint,
    /// The rod loader brings a new rod.
    LoadRod,
    /// The rod loader takes the removed rod away.
    UnloadRod,
    /// The carriage runs back along the mast.
    MastReturn,
    /// The rotary screws the joints up.
    MakeJoint,
}

/// What the rig is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Activity {
    /// Travelling on the tracks (into position or away).
    Tracking,
    /// Turning on site to line up with the bore, or to leave it.
    Positioning,
    /// Setting or lifting the anchors.
    Anchoring,
    /// Setting up a tool at the exit side.
    Setup,
    /// Drilling or pulling through one mast stroke.
    Stroke,
    /// One step of adding or removing a rod between strokes.
    Handling(HandlingStep),
}

/// Where the job is: the index of its phase in the plan, and the activity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct State {
    /// Index of the phase in the job's plan.
    pub phase: usize,
    /// What the rig is doing in that phase.
    pub activity: Activity,
}

/// What the submodels observed over the last step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Observation {
    /// The activity's work is done: distance tracked, timer elapsed, stroke at its end.
    pub activity_done: bool,
    /// The tool has reached the end of the phase's run.
    pub tool_at_target: bool,
    /// The string or a drive could not go on, and why.
    pub stalled: Option<Interruption>,
    /// The battery cannot deliver any more.
    pub battery_empty: bool,
}

/// The next state, or the end of the job.
#[derive(Debug, Clone, PartialEq)]
pub enum Transition {
    /// Remain in the present state.
    Stay,
    /// Move to this state.
    Go(State),
    /// The last phase of the plan is done.
    Finished,
    /// The job stopped before its end, for this reason.
    Interrupted(Interruption),
}

/// Why a job stopped before its end, with the figures behind it. Serialised to JSON as an
/// object with a `kind`, a `message` (the sentence of [`std::fmt::Display`]) and the data.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Interruption {
    /// The rotary's envelope cannot give the torque the string needs.
    RotaryLimit {
        /// Torque needed at the rig, N·m.
        needed_nm: f64,
        /// Torque the envelope gives at that speed, N·m.
        available_nm: f64,
        /// Rotary speed, rpm.
        speed_rpm: f64,
    },
    /// The mast's envelope cannot give the axial force the string needs.
    MastLimit {
        /// Force needed at the rig, N (magnitude).
        needed_n: f64,
        /// Force the envelope gives at that speed, N.
        available_n: f64,
        /// Axial speed, m/min (magnitude).
        speed_m_per_min: f64,
    },
    /// A limit of the pump is exceeded.
    PumpLimit {
        /// Which limit.
        limit: crate::hydraulics::PumpLimit,
        /// Demand over the limit.
        ratio: f64,
        /// Flow, L/min.
        flow_l_per_min: f64,
        /// Pressure, bar.
        pressure_bar: f64,
    },
    /// The cut's power cannot be split between thrust and torque at the pass's thrust.
    CutNotSplit {
        /// The cutting model's reason.
        cause: String,
    },
    /// The dynamic string's tool stopped turning and stayed stopped.
    ToolStalled {
        /// Time into the stroke when it stalled, s.
        after_s: f64,
        /// Largest wind-up of the string, rad.
        windup_rad: f64,
    },
    /// The battery cannot deliver any more.
    BatteryEmpty,
    /// The equivalent-circuit pack met one of its limits (current, cell voltage, temperature,
    /// usable energy) and ended the job.
    PackLimit {
        /// Job time, s.
        at_s: f64,
        /// Which limit, with its figures.
        limit: crate::battery::ecm::PackLimit,
    },
}

impl std::fmt::Display for Interruption {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::RotaryLimit {
                needed_nm,
                available_nm,
                speed_rpm,
            } => write!(
                f,
                "the rotary needs {needed_nm:.0} N·m at {speed_rpm:.0} rpm and its envelope gives {available_nm:.0} N·m"
            ),
            Self::MastLimit {
                needed_n,
                available_n,
                speed_m_per_min,
            } => write!(
                f,
                "the mast needs {:.1} kN at {speed_m_per_min:.2} m/min and its envelope gives {:.1} kN",
                needed_n / 1e3,
                available_n / 1e3
            ),
            Self::PumpLimit {
                limit,
                ratio,
                flow_l_per_min,
                pressure_bar,
            } => write!(
                f,
                "the pump's {limit:?} limit is exceeded {ratio:.2} times ({flow_l_per_min:.0} L/min at {pressure_bar:.1} bar)"
            ),
            Self::CutNotSplit { cause } => {
                write!(f, "the cut cannot be split at this thrust: {cause}")
            }
            Self::ToolStalled {
                after_s,
                windup_rad,
            } => write!(
                f,
                "the tool stalled (dynamic string: {after_s:.1} s into the stroke, wind-up {windup_rad:.1} rad)"
            ),
            Self::BatteryEmpty => write!(f, "the battery is empty"),
            Self::PackLimit { at_s, limit } => {
                write!(
                    f,
                    "the pack ended the job at {:.2} h: {limit}",
                    at_s / 3600.0
                )
            }
        }
    }
}

/// The first state of a plan (None for an empty plan).
pub fn start(plan: &[PhaseKind]) -> Option<State> {
    plan.first().map(|p| State {
        phase: 0,
        activity: p.first_activity(),
    })
}

fn next_phase(plan: &[PhaseKind], phase: usize) -> Transition {
    match plan.get(phase + 1) {
        Some(p) => Transition::Go(State {
            phase: phase + 1,
            activity: p.first_activity(),
        }),
        None => Transition::Finished,
    }
}

/// The transition out of `state` given what was observed.
pub fn next(plan: &[PhaseKind], state: State, seen: &Observation) -> Transition {
    if seen.battery_empty {
        return Transition::Interrupted(Interruption::BatteryEmpty);
    }
    if let Some(reason) = &seen.stalled {
        return Transition::Interrupted(reason.clone());
    }
    let kind = plan[state.phase];
    if kind.is_drilling() && state.activity == Activity::Stroke && seen.tool_at_target {
        return next_phase(plan, state.phase);
    }
    if !seen.activity_done {
        return Transition::Stay;
    }
    let go = |activity| {
        Transition::Go(State {
            phase: state.phase,
            activity,
        })
    };
    match (kind, state.activity) {
        (PhaseKind::Installation, Activity::Tracking) => go(Activity::Positioning),
        (PhaseKind::Installation, Activity::Positioning) => go(Activity::Anchoring),
        (PhaseKind::Uninstall, Activity::Anchoring) => go(Activity::Positioning),
        (PhaseKind::Uninstall, Activity::Positioning) => go(Activity::Tracking),
        (_, Activity::Stroke) => go(Activity::Handling(kind.rod_cycle()[0])),
        (_, Activity::Handling(step)) => {
            let cycle = kind.rod_cycle();
            let i = cycle.iter().position(|&s| s == step).unwrap_or(cycle.len());
            match cycle.get(i + 1) {
                Some(&s) => go(Activity::Handling(s)),
                None => go(Activity::Stroke),
            }
        }
        _ => next_phase(plan, state.phase),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Activity::*;
    use HandlingStep::*;
    use PhaseKind::*;

    const PLAN: [PhaseKind; 6] = [
        Installation,
        PilotBore,
        ToolChange,
        Reaming,
        Pullback,
        Uninstall,
    ];

    fn at(phase: usize, activity: Activity) -> State {
        State { phase, activity }
    }

    fn done() -> Observation {
        Observation {
            activity_done: true,
            ..Default::default()
        }
    }

    #[test]
    fn nothing_moves_until_the_activity_is_done() {
        for (phase, activity) in [
            (0, Tracking),
            (0, Positioning),
            (0, Anchoring),
            (1, Stroke),
            (1, Handling(LoadRod)),
            (2, Setup),
            (5, Tracking),
        ] {
            assert_eq!(
                next(&PLAN, at(phase, activity), &Observation::default()),
                Transition::Stay
            );
        }
    }

    #[test]
    fn installation_tracks_then_lines_up_then_anchors_then_drills() {
        assert_eq!(start(&PLAN), Some(at(0, Tracking)));
        assert_eq!(
            next(&PLAN, at(0, Tracking), &done()),
            Transition::Go(at(0, Positioning))
        );
        assert_eq!(
            next(&PLAN, at(0, Positioning), &done()),
            Transition::Go(at(0, Anchoring))
        );
        assert_eq!(
            next(&PLAN, at(0, Anchoring), &done()),
            Transition::Go(at(1, Stroke))
        );
    }

    #[test]
    fn pilot_rod_cycle_adds_a_rod_between_strokes() {
        let mut s = at(1, Stroke);
        let mut seen = vec![];
        for _ in 0..5 {
            match next(&PLAN, s, &done()) {
                Transition::Go(n) => {
                    seen.push(n.activity);
                    s = n;
                }
                other => panic!("{other:?}"),
            }
        }
        assert_eq!(
            seen,
            [
                Handling(BreakJoint),
                Handling(MastReturn),
                Handling(LoadRod),
                Handling(MakeJoint),
                Stroke
            ]
        );
    }

    #[test]
    fn reaming_and_pullback_remove_rods() {
        for phase in [3, 4] {
            let mut s = at(phase, Stroke);
            let mut seen = vec![];
            for _ in 0..5 {
                if let Transition::Go(n) = next(&PLAN, s, &done()) {
                    seen.push(n.activity);
                    s = n;
                }
            }
            assert_eq!(
                seen,
                [
                    Handling(BreakJoint),
                    Handling(UnloadRod),
                    Handling(MastReturn),
                    Handling(MakeJoint),
                    Stroke
                ]
            );
        }
    }

    #[test]
    fn reaching_the_target_ends_a_drilling_phase_even_mid_stroke() {
        let target = Observation {
            tool_at_target: true,
            ..Default::default()
        };
        assert_eq!(
            next(&PLAN, at(1, Stroke), &target),
            Transition::Go(at(2, Setup))
        );
        assert_eq!(
            next(&PLAN, at(3, Stroke), &target),
            Transition::Go(at(4, Stroke))
        );
        assert_eq!(
            next(&PLAN, at(4, Stroke), &target),
            Transition::Go(at(5, Anchoring))
        );
        // Not while handling a rod: the target is checked on strokes.
        assert_eq!(
            next(&PLAN, at(3, Handling(MastReturn)), &target),
            Transition::Stay
        );
    }

    #[test]
    fn tool_change_then_uninstall_then_finished() {
        assert_eq!(
            next(&PLAN, at(2, Setup), &done()),
            Transition::Go(at(3, Stroke))
        );
        assert_eq!(
            next(&PLAN, at(5, Anchoring), &done()),
            Transition::Go(at(5, Positioning))
        );
        assert_eq!(
            next(&PLAN, at(5, Positioning), &done()),
            Transition::Go(at(5, Tracking))
        );
        assert_eq!(next(&PLAN, at(5, Tracking), &done()), Transition::Finished);
    }

    #[test]
    fn a_stall_or_an_empty_battery_interrupts_with_its_reason() {
        let stalled = Interruption::RotaryLimit {
            needed_nm: 9500.0,
            available_nm: 9000.0,
            speed_rpm: 20.0,
        };
        assert_eq!(
            stalled.to_string(),
            "the rotary needs 9500 N·m at 20 rpm and its envelope gives 9000 N·m"
        );
        let json = serde_json::to_value(&stalled).unwrap();
        assert_eq!(json["kind"], "rotary-limit");
        assert_eq!(json["needed_nm"], 9500.0);
        let stall = Observation {
            stalled: Some(stalled.clone()),
            ..done()
        };
        assert_eq!(
            next(&PLAN, at(3, Stroke), &stall),
            Transition::Interrupted(stalled)
        );
        let empty = Observation {
            battery_empty: true,
            ..done()
        };
        assert_eq!(
            next(&PLAN, at(0, Tracking), &empty),
            Transition::Interrupted(Interruption::BatteryEmpty)
        );
    }

    #[test]
    fn plans_with_several_reams_chain_them() {
        let plan = [PilotBore, ToolChange, Reaming, ToolChange, Reaming];
        assert_eq!(
            next(
                &plan,
                at(2, Stroke),
                &Observation {
                    tool_at_target: true,
                    ..Default::default()
                }
            ),
            Transition::Go(at(3, Setup))
        );
        assert_eq!(
            next(&plan, at(3, Setup), &done()),
            Transition::Go(at(4, Stroke))
        );
        assert_eq!(start(&[]), None);
    }
}

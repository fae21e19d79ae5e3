//! A whole job's drive log split into its passes (pilot, reams, trip-in, pullback), so that each
//! is fitted with its own tool.
//!
//! Where the log labels its samples by phase (`edrill run --out`'s `phase` column, a rig's own
//! state), a pass is a run of samples with one drilling label ([`PassKind::of_label`]); the
//! other labels (installation, tool change, …) belong to no pass.
//!
//! Otherwise the passes come from the kinematics alone. The samples that work (turning and
//! moving, [`Segmenter`]'s thresholds) are followed with a zigzag of threshold `h`, half the span
//! of their tool positions: the tool reverses into a new pass where it goes back more than `h`
//! from the farthest point of the current one (a pilot's wiper trips go back less); and a jump of
//! more than `h` between two working samples (a trip or a tool change that was not logged) starts
//! one too. A run that never travels `h` is no pass. The passes partition the log: each runs
//! from the end of the one before to its last working sample, the samples between (rod
//! connections, off-bottom rotation, the tool change before it) included. Left out: a job whose
//! passes travel less than half the bore (a log that starts mid-pass), told apart by the loads.

use super::{DriveLog, Segmenter};

/// Which way a pass drives the tool.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Travel {
    /// Pushed in, away from the rig (the tool position grows): a pilot.
    In,
    /// Pulled toward the rig (the tool position falls): a ream or the pullback.
    Out,
}

/// A drilling pass named by a log's phase label.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum PassKind {
    /// The pilot bore.
    Pilot,
    /// A ream.
    Ream,
    /// The rods run back out to the exit before the pullback, cutting nothing.
    TripIn,
    /// The pullback of the product pipe.
    Pullback,
}

impl PassKind {
    /// The pass a phase label names, case and `-`/`_`/space aside: `pilot`, `pilot-bore`,
    /// `pilot_bore`, `ream`, `reaming`, `back-ream`, `trip-in`, `run-in`, `pullback`,
    /// `pull-back`; `None` for any
    /// other label (installation, tool change, idle, …).
    pub fn of_label(label: &str) -> Option<Self> {
        let key: String = (label.chars())
            .filter(|c| !matches!(c, '-' | '_' | ' '))
            .flat_map(char::to_lowercase)
            .collect();
        match key.as_str() {
            "pilot" | "pilotbore" | "pilothole" => Some(Self::Pilot),
            "ream" | "reaming" | "backream" | "backreaming" => Some(Self::Ream),
            "tripin" | "runin" | "trippingin" => Some(Self::TripIn),
            "pullback" | "pipepull" | "pipepullback" => Some(Self::Pullback),
            _ => None,
        }
    }

    /// Which way it drives the tool.
    pub fn travel(self) -> Travel {
        match self {
            Self::Pilot | Self::TripIn => Travel::In,
            Self::Ream | Self::Pullback => Travel::Out,
        }
    }
}

/// One pass of a log.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LogPass {
    /// Its samples, `[start, end)`.
    pub start: usize,
    /// End of its samples (exclusive).
    pub end: usize,
    /// Which way it drives the tool.
    pub travel: Travel,
    /// The pass its phase label names, when the log labels its samples.
    pub kind: Option<PassKind>,
    /// Time of its first and last sample, s.
    pub time: (f64, f64),
    /// Tool position at its first and last working sample, m.
    pub positions: (f64, f64),
}

/// The passes of `log`, in time order: by its phase labels where it has them, else from its
/// kinematics (the module's doc).
pub fn split_passes(log: &DriveLog, how: &Segmenter) -> Vec<LogPass> {
    let n = log.len();
    let pass = |start: usize, end: usize, travel: Travel, kind, working: (usize, usize)| LogPass {
        start,
        end,
        travel,
        kind,
        time: (log.time[start], log.time[end - 1]),
        positions: (log.tool_position[working.0], log.tool_position[working.1]),
    };
    if let Some(labels) = &log.phase {
        let mut out = Vec::new();
        let mut i = 0;
        while i < n {
            let Some(kind) = PassKind::of_label(&labels[i]) else {
                i += 1;
                continue;
            };
            let j = (i..n).find(|&j| labels[j] != labels[i]).unwrap_or(n);
            let finite: Vec<usize> = (i..j)
                .filter(|&k| log.tool_position[k].is_finite())
                .collect();
            let ends = (
                finite.first().copied().unwrap_or(i),
                finite.last().copied().unwrap_or(j - 1),
            );
            out.push(pass(i, j, kind.travel(), Some(kind), ends));
            i = j;
        }
        return out;
    }
    let v = log.axial_speed();
    let working: Vec<usize> = (0..n)
        .filter(|&i| {
            let (s, w) = (log.tool_position[i], log.rotary_speed[i]);
            s.is_finite()
                && w.is_finite()
                && v[i].is_finite()
                && w > how.min_rotary_speed
                && v[i].abs() > how.min_axial_speed
        })
        .collect();
    let s = |k: usize| log.tool_position[working[k]];
    // The farthest sample of a pass that reverses at it: the old pass's where it still moves
    // the old way, else the new one's first (axial speed positive toward the rig).
    let split_at = |far: usize, new: Travel| {
        let outward = v[working[far]] > 0.0;
        if outward == (new == Travel::Out) {
            far
        } else {
            far + 1
        }
    };
    let (lo, hi) = (0..working.len()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), k| {
        (a.min(s(k)), b.max(s(k)))
    });
    let h = 0.5 * (hi - lo);
    if working.is_empty() || !(h > 0.0) {
        return Vec::new();
    }
    // Runs of working samples (indices into `working`), [first, last], with their travel.
    let mut runs: Vec<(usize, usize, Travel)> = Vec::new();
    let mut start = 0;
    let (mut dir, mut far) = (None, 0);
    let (mut run_lo, mut run_hi) = (0, 0);
    for k in 0..working.len() {
        if k > start && (s(k) - s(k - 1)).abs() > h {
            if let Some(d) = dir {
                runs.push((start, k - 1, d));
            }
            (start, dir, run_lo, run_hi) = (k, None, k, k);
            continue;
        }
        if s(k) < s(run_lo) {
            run_lo = k;
        }
        if s(k) > s(run_hi) {
            run_hi = k;
        }
        match dir {
            None if s(k) - s(run_lo) > h => (dir, far) = (Some(Travel::In), run_hi),
            None if s(run_hi) - s(k) > h => (dir, far) = (Some(Travel::Out), run_lo),
            None => {}
            Some(Travel::In) => {
                if s(k) > s(far) {
                    far = k;
                }
                if s(far) - s(k) > h {
                    let next = split_at(far, Travel::Out);
                    runs.push((start, next - 1, Travel::In));
                    (start, dir, run_lo, run_hi) = (next, Some(Travel::Out), k, next);
                    far = k;
                }
            }
            Some(Travel::Out) => {
                if s(k) < s(far) {
                    far = k;
                }
                if s(k) - s(far) > h {
                    let next = split_at(far, Travel::In);
                    runs.push((start, next - 1, Travel::Out));
                    (start, dir, run_lo, run_hi) = (next, Some(Travel::In), next, k);
                    far = k;
                }
            }
        }
    }
    if let Some(d) = dir {
        runs.push((start, working.len() - 1, d));
    }
    let last = runs.len();
    let mut from = 0;
    (runs.into_iter().enumerate())
        .map(|(r, (first, end, travel))| {
            let to = if r + 1 == last { n } else { working[end] + 1 };
            let p = pass(from, to, travel, None, (working[first], working[end]));
            from = to;
            p
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log of straight moves sampled every 10 s: (duration s, from m, to m, ω rad/s, label).
    fn log(moves: &[(f64, f64, f64, f64, &str)]) -> DriveLog {
        let mut out = DriveLog {
            phase: Some(Vec::new()),
            ..DriveLog::default()
        };
        let mut t = 0.0;
        for &(duration, from, to, omega, label) in moves {
            let n = (duration / 10.0) as usize;
            for k in 0..n {
                out.time.push(t);
                out.tool_position
                    .push(from + (to - from) * k as f64 / n as f64);
                out.rotary_speed.push(omega);
                out.rig_torque.push(0.0);
                out.rig_force.push(0.0);
                out.phase.as_mut().unwrap().push(label.to_string());
                t += 10.0;
            }
        }
        out
    }

    /// A job: set-up, a pilot to 100 m with a 10 m wiper trip, a tool change, a ream back, a
    /// tool change whose trip to the exit is not logged (the position jumps), a second ream.
    fn job() -> DriveLog {
        log(&[
            (300.0, 0.0, 0.0, 0.0, "installation"),
            (600.0, 0.0, 60.0, 10.0, "pilot-bore"),
            (100.0, 60.0, 50.0, 10.0, "pilot-bore"),
            (500.0, 50.0, 100.0, 10.0, "pilot-bore"),
            (300.0, 100.0, 100.0, 0.0, "tool-change"),
            (1000.0, 100.0, 0.0, 8.0, "reaming"),
            (300.0, 0.0, 0.0, 0.0, "tool-change"),
            (1000.0, 100.0, 0.0, 8.0, "reaming"),
            (200.0, 0.0, 0.0, 0.0, "uninstall"),
        ])
    }

    #[test]
    fn a_jobs_log_splits_into_its_passes_by_its_labels_and_by_its_travel_alike() {
        let labelled = job();
        let by_label = split_passes(&labelled, &Segmenter::default());
        let kinds: Vec<_> = by_label.iter().map(|p| p.kind).collect();
        assert_eq!(
            kinds,
            [
                Some(PassKind::Pilot),
                Some(PassKind::Ream),
                Some(PassKind::Ream)
            ]
        );
        let travel = DriveLog {
            phase: None,
            ..labelled.clone()
        };
        let by_travel = split_passes(&travel, &Segmenter::default());
        let travels: Vec<_> = by_travel.iter().map(|p| p.travel).collect();
        assert_eq!(travels, [Travel::In, Travel::Out, Travel::Out]);
        // The wiper trip (10 m back, under half the 100 m span) stays in the pilot; every pass
        // runs from its start to its end (exact positions of the samples).
        assert_eq!(by_travel[0].positions, (0.0, 100.0 - 50.0 / 50.0));
        assert_eq!(by_travel[1].positions.0, 100.0);
        assert_eq!(by_travel[2].positions.0, 100.0);
        // The kinematic passes partition the log; the labelled ones hold only their label's.
        assert_eq!(by_travel[0].start, 0);
        assert_eq!(by_travel[2].end, travel.len());
        assert!(by_travel.windows(2).all(|w| w[0].end == w[1].start));
        let labels = labelled.phase.as_ref().unwrap();
        for p in &by_label {
            assert!((p.start..p.end).all(|i| PassKind::of_label(&labels[i]) == p.kind));
        }
        // The same cutting samples in each pass, however found.
        for (a, b) in by_label.iter().zip(&by_travel) {
            assert!(b.start <= a.start && a.end <= b.end, "{a:?} within {b:?}");
        }
    }

    #[test]
    fn a_one_pass_log_is_one_pass_and_a_still_one_none() {
        let ream = log(&[(1000.0, 100.0, 0.0, 8.0, "x")]);
        let bare = DriveLog {
            phase: None,
            ..ream.clone()
        };
        let passes = split_passes(&bare, &Segmenter::default());
        assert_eq!(passes.len(), 1);
        assert_eq!(
            (passes[0].travel, passes[0].start, passes[0].end),
            (Travel::Out, 0, 100)
        );
        // Labels that name no pass: no pass.
        assert!(split_passes(&ream, &Segmenter::default()).is_empty());
        let still = log(&[(500.0, 20.0, 20.0, 0.0, "idle")]);
        assert!(
            split_passes(
                &DriveLog {
                    phase: None,
                    ..still
                },
                &Segmenter::default()
            )
            .is_empty()
        );
    }

    #[test]
    fn phase_labels_are_read_as_rigs_write_them() {
        for (label, kind) in [
            ("pilot-bore", Some(PassKind::Pilot)),
            ("Pilot Bore", Some(PassKind::Pilot)),
            ("PILOT", Some(PassKind::Pilot)),
            ("reaming", Some(PassKind::Ream)),
            ("Back-Ream", Some(PassKind::Ream)),
            ("pull_back", Some(PassKind::Pullback)),
            ("trip-in", Some(PassKind::TripIn)),
            ("Run In", Some(PassKind::TripIn)),
            ("tool-change", None),
            ("installation", None),
            ("", None),
        ] {
            assert_eq!(PassKind::of_label(label), kind, "{label}");
        }
    }
}

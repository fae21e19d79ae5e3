//! Segmenting a drive log from its kinematics: cutting, off-bottom rotation, pulls without
//! cutting, still samples, and from them the strokes and rod connections.
//!
//! A sample turns when `ω > min_rotary_speed` and moves when `|v| > min_axial_speed`. It cuts
//! when it turns, moves and the tool is beyond the farthest position reached so far in the
//! direction of the log's pass (`new_ground` past it): deeper for a pilot (pushed in, `s` grows),
//! nearer the rig for a ream (pulled, `s` falls). The pass is the direction of the tool's net
//! travel over the log's working samples (turning and moving), from the first of them: samples
//! before it (a tool change, logged at some other position) neither set the direction nor the
//! ground reached. A string turning slower than `min_off_bottom_speed` in place is still
//! (a joint made up or broken out in the vise). The pump's steady states are the runs where flow
//! and pressure stay within a band. The operating points are the set points (advance speed,
//! rotary speed) the cutting samples cluster at ([`operating_points`]). Left out: any use of the
//! loads themselves (a stroke that stalls in place is "off-bottom" here).

use super::DriveLog;

/// What the rig was doing at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum SampleKind {
    /// Turning and advancing into new ground: the tool cuts.
    Cutting,
    /// Turning in place: wall friction alone loads the rotary.
    OffBottomRotation,
    /// Moving over ground already cut, or without turning: friction alone loads the drives.
    PullWithoutCutting,
    /// Neither turning nor moving (a rod connection, a pause).
    Still,
    /// A channel needed to tell is not measured (NaN).
    Unknown,
}

impl SampleKind {
    /// Whether the drives carry wall friction only (no cut), moving or turning.
    pub fn friction_only(self) -> bool {
        matches!(
            self,
            SampleKind::OffBottomRotation | SampleKind::PullWithoutCutting
        )
    }
}

/// Thresholds of the segmenter (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segmenter {
    /// Below this rotary speed the string is taken as not turning, rad/s.
    pub min_rotary_speed: f64,
    /// Below this rotary speed a string that does not move is still, not rotating off bottom,
    /// rad/s: rod joints are made up and broken out by turning slowly with the string held in
    /// the vise, at a torque that is not the wall's.
    pub min_off_bottom_speed: f64,
    /// Below this axial speed the string is taken as still, m/s.
    pub min_axial_speed: f64,
    /// How far past the farthest point reached the tool must be to cut new ground, m.
    pub new_ground: f64,
    /// Relative band within which the pump's flow and pressure count as steady.
    pub steady_tolerance: f64,
    /// Fewest samples of a pump steady state.
    pub min_steady_samples: usize,
    /// Relative band within which a cutting sample's advance speed and rotary speed each lie of
    /// its operating point's first sample.
    pub operating_point_tolerance: f64,
}

impl Default for Segmenter {
    /// 0.1 rad/s (about 1 rpm), off bottom 2 rad/s (about 19 rpm), 0.1 mm/s (0.006 m/min), 1 mm;
    /// the pump steady within 2 % over at least 3 samples, an operating point within 5 %.
    fn default() -> Self {
        Self {
            min_rotary_speed: 0.1,
            min_off_bottom_speed: 2.0,
            min_axial_speed: 1e-4,
            new_ground: 1e-3,
            steady_tolerance: 0.02,
            min_steady_samples: 3,
            operating_point_tolerance: 0.05,
        }
    }
}

/// The log's samples classified, with its strokes and rod connections.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Segmentation {
    /// One kind per sample.
    pub kinds: Vec<SampleKind>,
    /// Whether the pass pulls toward the rig (a ream or pullback; else a pilot pushed in).
    pub pulling: bool,
    /// Strokes: index ranges `[start, end)` of consecutive cutting samples.
    pub strokes: Vec<(usize, usize)>,
    /// Rod connections: runs of still samples between two strokes, `[start, end)`.
    pub connections: Vec<(usize, usize)>,
    /// The pump's steady states: runs of at least [`Segmenter::min_steady_samples`] samples
    /// whose flow (> 0) and pressure each stay within [`Segmenter::steady_tolerance`] of the
    /// run's first sample, `[start, end)`; empty when the log has no flow and pressure.
    pub pump_steady: Vec<(usize, usize)>,
}

impl Segmentation {
    /// How many samples are of `kind`.
    pub fn count(&self, kind: SampleKind) -> usize {
        self.kinds.iter().filter(|k| **k == kind).count()
    }
}

/// Classify every sample of `log` by `how`.
pub fn segment(log: &DriveLog, how: &Segmenter) -> Segmentation {
    let v = log.axial_speed();
    let n = log.len();
    let works = |i: &usize| {
        let (s, w) = (log.tool_position[*i], log.rotary_speed[*i]);
        s.is_finite()
            && v[*i].is_finite()
            && w > how.min_rotary_speed
            && v[*i].abs() > how.min_axial_speed
    };
    let at = |i: usize| log.tool_position[i];
    let finite = |s: &f64| s.is_finite();
    let start = (0..n).find(works).unwrap_or(0);
    let first =
        ((0..n).find(works).map(at)).or_else(|| log.tool_position.iter().copied().find(finite));
    let last = ((0..n).rev().find(works).map(at))
        .or_else(|| log.tool_position.iter().rev().copied().find(finite));
    let pulling = matches!((first, last), (Some(a), Some(b)) if b < a);
    let mut reached = first.unwrap_or(0.0);
    let mut kinds = Vec::with_capacity(n);
    for (i, &vi) in v.iter().enumerate() {
        let (s, w) = (log.tool_position[i], log.rotary_speed[i]);
        if !(s.is_finite() && w.is_finite() && vi.is_finite()) {
            kinds.push(SampleKind::Unknown);
            continue;
        }
        let turning = w > how.min_rotary_speed;
        let moving = vi.abs() > how.min_axial_speed;
        // The sample's position is at its start: it cuts when it moves on from the farthest
        // point reached (within `new_ground`), in the pass's direction.
        let forward = if pulling { vi > 0.0 } else { vi < 0.0 };
        let at_front = if pulling {
            s <= reached + how.new_ground
        } else {
            s >= reached - how.new_ground
        };
        let kind = match (turning, moving) {
            (true, true) if forward && at_front => SampleKind::Cutting,
            (_, true) => SampleKind::PullWithoutCutting,
            (true, false) if w > how.min_off_bottom_speed => SampleKind::OffBottomRotation,
            (_, false) => SampleKind::Still,
        };
        if i >= start {
            reached = if pulling {
                reached.min(s)
            } else {
                reached.max(s)
            };
        }
        kinds.push(kind);
    }
    let runs = |pred: &dyn Fn(SampleKind) -> bool| {
        let mut out = Vec::new();
        let mut i = 0;
        while i < n {
            if pred(kinds[i]) {
                let j = (i..n).find(|&j| !pred(kinds[j])).unwrap_or(n);
                out.push((i, j));
                i = j;
            } else {
                i += 1;
            }
        }
        out
    };
    let strokes = runs(&|k| k == SampleKind::Cutting);
    let connections = runs(&|k| k == SampleKind::Still)
        .into_iter()
        .filter(|&(a, b)| a > 0 && b < n && strokes.iter().any(|s| s.1 <= a))
        .filter(|&(_, b)| strokes.iter().any(|s| s.0 >= b))
        .collect();
    let pump_steady = match (&log.flow, &log.pump_pressure) {
        (Some(q), Some(p)) => steady_runs(q, p, how),
        _ => Vec::new(),
    };
    Segmentation {
        kinds,
        pulling,
        strokes,
        connections,
        pump_steady,
    }
}

/// Runs where flow (> 0) and pressure stay within the tolerance of the run's first sample.
fn steady_runs(flow: &[f64], pressure: &[f64], how: &Segmenter) -> Vec<(usize, usize)> {
    let n = flow.len().min(pressure.len());
    let within = |a: f64, b: f64| (a - b).abs() <= how.steady_tolerance * b.abs();
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        let (q0, p0) = (flow[i], pressure[i]);
        if !(q0 > 0.0 && p0.is_finite()) {
            i += 1;
            continue;
        }
        let j = (i + 1..n)
            .find(|&j| !(within(flow[j], q0) && within(pressure[j], p0)))
            .unwrap_or(n);
        if j - i >= how.min_steady_samples.max(1) {
            out.push((i, j));
        }
        i = j;
    }
    out
}

/// A set point the rig cut at: the mean advance speed and rotary speed of its cutting samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct OperatingPoint {
    /// Mean advance speed (its magnitude), m/s.
    pub advance: f64,
    /// Mean rotary speed, rad/s.
    pub rotary_speed: f64,
    /// Its cutting samples.
    pub samples: usize,
}

/// The operating points of the samples `cutting` (indices into `speed`, the axial speed, and
/// `rotary`, the rotary speed), in order of first appearance: each sample joins the first point
/// whose first sample's `|v|` and `ω` it lies within `tolerance` (relative) of, or starts one.
/// Returns the points and, for each of `cutting`, its point.
pub fn operating_points(
    speed: &[f64],
    rotary: &[f64],
    cutting: &[usize],
    tolerance: f64,
) -> (Vec<OperatingPoint>, Vec<usize>) {
    let within = |a: f64, b: f64| (a - b).abs() <= tolerance * b.abs();
    let mut seeds: Vec<(f64, f64)> = Vec::new();
    let mut sums: Vec<(f64, f64, usize)> = Vec::new();
    let mut of = Vec::with_capacity(cutting.len());
    for &i in cutting {
        let (v, w) = (speed[i].abs(), rotary[i]);
        let k = seeds
            .iter()
            .position(|&(v0, w0)| within(v, v0) && within(w, w0))
            .unwrap_or_else(|| {
                seeds.push((v, w));
                sums.push((0.0, 0.0, 0));
                seeds.len() - 1
            });
        sums[k].0 += v;
        sums[k].1 += w;
        sums[k].2 += 1;
        of.push(k);
    }
    let points = sums
        .iter()
        .map(|&(v, w, n)| OperatingPoint {
            advance: v / n as f64,
            rotary_speed: w / n as f64,
            samples: n,
        })
        .collect();
    (points, of)
}

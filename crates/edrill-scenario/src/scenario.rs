//! The validated scenario: what a scenario file says, SI throughout, and the two ways to get
//! one (a file, or its text).

use crate::{
    BatterySpec, ScenarioError, Source, TorsionSpec, compare, crossing, job, power, tracks,
};
use edrill::bore::{BorePath, DesignSolution, HddDesign};
use edrill::string::DrillString;
use std::path::Path;

/// `[project]`: who and what a study is for, in the scenario's words (each may be absent).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Project {
    /// The client.
    pub client: Option<String>,
    /// The site or the crossing's place.
    pub site: Option<String>,
    /// Who made the study.
    pub author: Option<String>,
    /// Its date, as written.
    pub date: Option<String>,
    /// The project's or the drawing's reference.
    pub reference: Option<String>,
}

impl Project {
    /// The given entries as (label, value), in order.
    pub fn entries(&self) -> Vec<(&'static str, &str)> {
        [
            ("Client", &self.client),
            ("Site", &self.site),
            ("Reference", &self.reference),
            ("Author", &self.author),
            ("Date", &self.date),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.as_deref().map(|v| (k, v)))
        .collect()
    }
}

/// A validated job description, SI throughout.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario's name.
    pub name: String,
    /// What it describes, in words.
    pub description: Option<String>,
    /// `[project]`: who and what the study is for.
    pub project: Project,
    /// Rods, drilling fluid and wall friction: the one string description every model takes.
    pub string: DrillString,
    /// The bore path.
    pub bore: Bore,
    /// The soil along the bore (a library preset or a given specific energy).
    pub soil: Option<edrill::soils::Soil>,
    /// How every cut divides its power between torque and thrust (`[cutting]`; the paper's law
    /// when absent).
    pub cutting: edrill::cutting::CuttingLaw,
    /// The rig's drives and pump (`[drives]`, `[pump]`; the reference rig where absent).
    pub rig: power::RigSpec,
    /// The operation `torque-drag`, `envelope` and `torsion` look at.
    pub operation: OperatingPoint,
    /// The undercarriage, its soil and a manoeuvre (`[tracks]`), when given.
    pub tracks: Option<tracks::TracksSpec>,
    /// Tool, pump, drives and envelope sweep, when the scenario has a `[tool]`.
    pub power: Option<power::PowerSpec>,
    /// The `[battery]` section (the paper's assumptions when absent).
    pub battery: BatterySpec,
    /// The `[compare]` section: the diesel-hydraulic rig and the grid (defaults when absent).
    pub compare: compare::CompareSpec,
    /// The `[torsion]` section (`edrill torsion`; the paper case's values when absent).
    pub torsion: TorsionSpec,
    /// The design check's site (`[crossing]`): ground, utilities.
    pub crossing: crossing::CrossingSpec,
    /// The whole job, when the scenario describes one.
    pub job: Option<job::JobSpec>,
    /// Things worth a look that do not stop the run (e.g. bends tighter than the rods allow).
    pub warnings: Vec<String>,
}

/// The bore: its path and, when designed, the HDD design.
#[derive(Debug, Clone)]
pub struct Bore {
    /// The bore path.
    pub path: BorePath,
    /// The design and its five pieces, when the bore was given as an HDD design.
    pub design: Option<(HddDesign, DesignSolution)>,
    /// Longest torque & drag element, m.
    pub step: f64,
}

/// Direction of the string's axial motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Motion {
    /// Pushed into the hole (pilot bore).
    Push,
    /// Pulled toward the rig (reaming, pullback).
    Pull,
    /// Turning in place.
    Rotate,
}

impl Motion {
    /// The word a scenario writes (`operation.kind`).
    pub fn name(self) -> &'static str {
        match self {
            Motion::Push => "push",
            Motion::Pull => "pull",
            Motion::Rotate => "rotate",
        }
    }
}

/// The `[operation]`: what `torque-drag`, `envelope` and `torsion` look at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Push (pilot), pull (reaming) or rotate.
    pub motion: Motion,
    /// Measured length of the tool from the entry, m.
    pub tool_position: f64,
    /// Axial force at the tool, N (tension positive).
    pub tool_force: f64,
    /// Torque at the tool, N·m.
    pub tool_torque: f64,
    /// Tool speed along the bore, m/s (magnitude; the motion gives the direction).
    pub advance: f64,
    /// rad/s
    pub rotary_speed: f64,
}

impl OperatingPoint {
    /// Axial speed in edrill's sign: positive toward the rig.
    pub fn axial_speed(&self) -> f64 {
        match self.motion {
            Motion::Push => -self.advance,
            Motion::Pull => self.advance,
            Motion::Rotate => 0.0,
        }
    }
}

/// Parse a scenario's text. `name` is used in messages; `base_dir` resolves files it names.
pub fn parse_str(
    name: &str,
    text: &str,
    base_dir: Option<&Path>,
) -> Result<Scenario, ScenarioError> {
    parse_source(Source::new(name, text), base_dir)
}

/// Parse a scenario's text whose files must lie in the folder `dir` (a server's): a file it
/// names outside `dir` (an absolute path, a `..`, a symbolic link out) is refused at its field.
pub fn parse_within(name: &str, text: &str, dir: &Path) -> Result<Scenario, ScenarioError> {
    let src = Source {
        within: Some(dir),
        ..Source::new(name, text)
    };
    parse_source(src, Some(dir))
}

fn parse_source(src: Source, base_dir: Option<&Path>) -> Result<Scenario, ScenarioError> {
    let raw: crate::raw::RawScenario = toml::from_str(src.text).map_err(|e| src.from_toml(&e))?;
    crate::resolve::scenario(&src, raw, base_dir)
}

/// Read and validate a scenario file.
pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
    let (name, text) = read_text(path)?;
    parse_str(&name, &text, path.parent())
}

/// A scenario's, sweep's or optimisation's file, whole and bounded: (name, text).
pub(crate) fn read_text(path: &Path) -> Result<(String, String), ScenarioError> {
    let name = path.display().to_string();
    let whole = |message: String| ScenarioError {
        file: name.clone(),
        line: 0,
        column: 0,
        field: String::new(),
        message,
    };
    let bytes = crate::limits::read_bounded(path)
        .map_err(|e| whole(format!("cannot read the file: {e}")))?
        .map_err(|max| {
            whole(format!(
                "the file is larger than {} MiB: a scenario is a short text (data belong in the                  survey or map files it names)",
                max >> 20
            ))
        })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = valid.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        ScenarioError {
            line,
            column,
            ..whole("the file is not UTF-8 text: an invalid byte here".into())
        }
    })?;
    Ok((name, text))
}

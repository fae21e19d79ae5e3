//! The calibration library: calibrations kept in an SQLite file (rusqlite with SQLite compiled
//! in, nothing to install), each with its site, soil description, rig, tool, date, the log it
//! came from and its parameters with their 95 % intervals.
//!
//! **Schema** (version in `PRAGMA user_version`, now [`SCHEMA_VERSION`] = 2):
//! `calibrations(id INTEGER PRIMARY KEY, name TEXT UNIQUE NOT NULL, site, soil, rig, tool, date,
//! log, created_unix INTEGER)` and `parameters(calibration_id REFERENCES calibrations(id) ON DELETE
//! CASCADE, position, name, unit, value, standard_error, low_95, high_95, PRIMARY KEY
//! (calibration_id, position))`. Version 1 (the first cut) kept the parameters as one JSON text
//! column and had no soil, rig or tool; [`Library::open`] migrates it in one transaction. A file
//! of a newer version is refused, not downgraded.
//!
//! **In a scenario**, `[calibration] library = "FILE", name = "NAME", take = ["friction",
//! "soil"]` takes the wall friction (`μ = μ·β/β` with the scenario's β) and the soil's SE (the
//! mean of the kept layers' `specific_energy`, weighted by their kept `layer_samples`, or of
//! their `SE/η` times the `[tool]`'s constant
//! η, 0.35 by default) from a kept calibration, in place of `[friction] mu` and `[soil]
//! specific_energy`; `take` may also name `"pump"` (the kept pump law, in the scenario's form:
//! `base_pressure` and `pressure_per_metre`, or a Bingham mud's `plastic_viscosity` and
//! `yield_point`) and `"drives"` (each kept drive efficiency as the drive's motor efficiency
//! `η/η_gb`, the pump set's as `η/(η_pump·η_gb)`); a missing file, name or parameter is refused
//! at the `[calibration]` key.
//!
//! **Writes** are one transaction each (`BEGIN IMMEDIATE`: the write lock is taken at its start,
//! so two writers queue instead of failing half way); a crash leaves the library as it was
//! (SQLite's journal). A writer that finds the file locked waits up to [`BUSY_TIMEOUT`] for it.
//!
//! **On PostgreSQL** for a fleet of rigs the same two tables would sit unchanged but for
//! `id BIGSERIAL` (or `GENERATED ALWAYS AS IDENTITY`), `DOUBLE PRECISION` for the reals, `date
//! DATE` and `created TIMESTAMPTZ`, the version in a one-row `schema_version` table instead of
//! `user_version`, a `rig` column indexed (each rig's calibrations), and `name` unique per site
//! (`UNIQUE (site, name)`) rather than globally; each rig would write its calibrations in the same
//! one-transaction form, the server's row locks taking the place of SQLite's file lock.

use rusqlite::{Connection, OptionalExtension, TransactionBehavior, params};
use std::path::Path;
use std::time::Duration;

/// The schema version this build writes.
pub const SCHEMA_VERSION: i32 = 2;

/// How long a write waits for another writer's lock.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(30);

/// Why the library refused.
#[derive(Debug, thiserror::Error)]
pub enum LibraryError {
    /// SQLite's own error, with the file.
    #[error("{file}: {source}")]
    Sqlite {
        /// The library file.
        file: String,
        /// What SQLite said.
        source: rusqlite::Error,
    },
    /// The file was written by a newer edrill.
    #[error(
        "{file}: the library's schema is version {found}, newer than this edrill's {SCHEMA_VERSION}: use a newer edrill"
    )]
    NewerSchema {
        /// The library file.
        file: String,
        /// Its version.
        found: i32,
    },
    /// A calibration of that name is already kept.
    #[error("{file}: a calibration named {name:?} is already kept: choose another name")]
    Duplicate {
        /// The library file.
        file: String,
        /// The name.
        name: String,
    },
    /// A version-1 row whose parameters are not the JSON it should hold.
    #[error("{file}: calibration {name:?} (schema version 1) has unreadable parameters: {message}")]
    BadOldRow {
        /// The library file.
        file: String,
        /// The row's name.
        name: String,
        /// What was wrong.
        message: String,
    },
}

/// One stored parameter (SI value).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct StoredParameter {
    /// `mu_beta`, `se_over_eta[0]`, `specific_energy[0]`, `tool_efficiency`,
    /// `tool_efficiency[0]` (at an operating point), `base_pressure`, `pressure_per_metre`,
    /// `plastic_viscosity`, `yield_point`, `rotary_efficiency`, `mast_efficiency`,
    /// `pump_set_efficiency` (`edrill::calibrate::ParameterKind::name`).
    pub name: String,
    /// SI unit: `1`, `Pa`, `Pa/m` or `Pa s`.
    pub unit: String,
    /// The estimate.
    pub value: f64,
    /// Its standard error.
    pub standard_error: f64,
    /// Lower end of the 95 % interval.
    pub low_95: f64,
    /// Upper end.
    pub high_95: f64,
}

/// One calibration as kept.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Record {
    /// Its unique name.
    pub name: String,
    /// The site.
    pub site: String,
    /// The soil, in words.
    pub soil: String,
    /// The rig.
    pub rig: String,
    /// The tool.
    pub tool: String,
    /// The date of the log, `YYYY-MM-DD`.
    pub date: String,
    /// The log it came from (its path as given).
    pub log: String,
    /// The parameters, in the fit's order.
    pub parameters: Vec<StoredParameter>,
}

/// The name of the kept parameters that hold each layer's samples (`layer_samples[k]`), the
/// weights of the one soil a scenario takes from the layers.
pub const LAYER_SAMPLES: &str = "layer_samples";

/// An open library file.
pub struct Library {
    conn: Connection,
    file: String,
}

const CREATE_V2: &str = "
CREATE TABLE calibrations (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL UNIQUE,
    site TEXT NOT NULL DEFAULT '',
    soil TEXT NOT NULL DEFAULT '',
    rig TEXT NOT NULL DEFAULT '',
    tool TEXT NOT NULL DEFAULT '',
    date TEXT NOT NULL DEFAULT '',
    log TEXT NOT NULL DEFAULT '',
    created_unix INTEGER NOT NULL DEFAULT 0
);
CREATE TABLE parameters (
    calibration_id INTEGER NOT NULL REFERENCES calibrations(id) ON DELETE CASCADE,
    position INTEGER NOT NULL,
    name TEXT NOT NULL,
    unit TEXT NOT NULL,
    value REAL NOT NULL,
    standard_error REAL NOT NULL,
    low_95 REAL NOT NULL,
    high_95 REAL NOT NULL,
    PRIMARY KEY (calibration_id, position)
);
";

/// Version 1's schema (the first cut), kept so that its migration can be tested.
pub const CREATE_V1: &str = "
CREATE TABLE calibrations (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL UNIQUE,
    site TEXT NOT NULL DEFAULT '',
    date TEXT NOT NULL DEFAULT '',
    log TEXT NOT NULL DEFAULT '',
    parameters TEXT NOT NULL
);
PRAGMA user_version = 1;
";

/// SQLite's error on the library `file`.
fn sqlite_error(file: &str) -> impl Fn(rusqlite::Error) -> LibraryError + Copy + '_ {
    move |source| LibraryError::Sqlite {
        file: file.to_string(),
        source,
    }
}

impl Library {
    fn err(&self, source: rusqlite::Error) -> LibraryError {
        sqlite_error(&self.file)(source)
    }

    /// Open (or create) the library at `path`, migrating an older schema.
    pub fn open(path: &Path) -> Result<Library, LibraryError> {
        let file = path.display().to_string();
        let sql = sqlite_error(&file);
        let conn = Connection::open(path).map_err(sql)?;
        conn.busy_timeout(BUSY_TIMEOUT).map_err(sql)?;
        conn.pragma_update(None, "foreign_keys", true)
            .map_err(sql)?;
        let mut lib = Library { conn, file };
        lib.migrate()?;
        Ok(lib)
    }

    fn version(&self) -> Result<i32, LibraryError> {
        self.conn
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .map_err(|e| self.err(e))
    }

    /// Bring the schema to [`SCHEMA_VERSION`], one transaction per step.
    fn migrate(&mut self) -> Result<(), LibraryError> {
        let file = self.file.clone();
        let sql = sqlite_error(&file);
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .map_err(sql)?;
        let version: i32 = tx
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .map_err(sql)?;
        match version {
            v if v == SCHEMA_VERSION => return Ok(()),
            v if v > SCHEMA_VERSION => {
                return Err(LibraryError::NewerSchema { file, found: v });
            }
            0 => {
                tx.execute_batch(CREATE_V2).map_err(sql)?;
            }
            1 => {
                // Version 1 → 2: soil, rig, tool and the creation time as columns, the
                // parameters' JSON into rows.
                tx.execute_batch("ALTER TABLE calibrations RENAME TO calibrations_v1;")
                    .map_err(sql)?;
                tx.execute_batch(CREATE_V2).map_err(sql)?;
                let old: Vec<(i64, String, String, String, String, String)> = {
                    let mut st = tx
                        .prepare(
                            "SELECT id, name, site, date, log, parameters FROM calibrations_v1",
                        )
                        .map_err(sql)?;
                    st.query_map([], |r| {
                        Ok((
                            r.get(0)?,
                            r.get(1)?,
                            r.get(2)?,
                            r.get(3)?,
                            r.get(4)?,
                            r.get(5)?,
                        ))
                    })
                    .map_err(sql)?
                    .collect::<Result<_, _>>()
                    .map_err(sql)?
                };
                for (id, name, site, date, log, json) in old {
                    let params: Vec<StoredParameter> =
                        serde_json::from_str(&json).map_err(|e| LibraryError::BadOldRow {
                            file: file.clone(),
                            name: name.clone(),
                            message: e.to_string(),
                        })?;
                    tx.execute(
                        "INSERT INTO calibrations (id, name, site, date, log) VALUES (?1, ?2, ?3, ?4, ?5)",
                        params![id, name, site, date, log],
                    )
                    .map_err(sql)?;
                    insert_parameters(&tx, id, &params).map_err(sql)?;
                }
                tx.execute_batch("DROP TABLE calibrations_v1;")
                    .map_err(sql)?;
            }
            v => {
                return Err(LibraryError::NewerSchema { file, found: v });
            }
        }
        tx.pragma_update(None, "user_version", SCHEMA_VERSION)
            .map_err(sql)?;
        tx.commit().map_err(sql)
    }

    /// Keep `record`, in one transaction; refused when its name is taken.
    pub fn save(&mut self, record: &Record) -> Result<(), LibraryError> {
        let file = self.file.clone();
        let sql = sqlite_error(&file);
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .map_err(sql)?;
        let taken: Option<i64> = tx
            .query_row(
                "SELECT id FROM calibrations WHERE name = ?1",
                [&record.name],
                |r| r.get(0),
            )
            .optional()
            .map_err(sql)?;
        if taken.is_some() {
            return Err(LibraryError::Duplicate {
                file,
                name: record.name.clone(),
            });
        }
        let created = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs() as i64);
        tx.execute(
            "INSERT INTO calibrations (name, site, soil, rig, tool, date, log, created_unix)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
            params![
                record.name,
                record.site,
                record.soil,
                record.rig,
                record.tool,
                record.date,
                record.log,
                created
            ],
        )
        .map_err(sql)?;
        let id = tx.last_insert_rowid();
        insert_parameters(&tx, id, &record.parameters).map_err(sql)?;
        tx.commit().map_err(sql)
    }

    /// The calibration named `name`, if kept.
    pub fn get(&self, name: &str) -> Result<Option<Record>, LibraryError> {
        let row = self
            .conn
            .query_row(
                "SELECT id, name, site, soil, rig, tool, date, log FROM calibrations WHERE name = ?1",
                [name],
                |r| {
                    Ok((
                        r.get::<_, i64>(0)?,
                        Record {
                            name: r.get(1)?,
                            site: r.get(2)?,
                            soil: r.get(3)?,
                            rig: r.get(4)?,
                            tool: r.get(5)?,
                            date: r.get(6)?,
                            log: r.get(7)?,
                            parameters: Vec::new(),
                        },
                    ))
                },
            )
            .optional()
            .map_err(|e| self.err(e))?;
        let Some((id, mut record)) = row else {
            return Ok(None);
        };
        let mut st = self
            .conn
            .prepare(
                "SELECT name, unit, value, standard_error, low_95, high_95 FROM parameters
                 WHERE calibration_id = ?1 ORDER BY position",
            )
            .map_err(|e| self.err(e))?;
        record.parameters = st
            .query_map([id], |r| {
                Ok(StoredParameter {
                    name: r.get(0)?,
                    unit: r.get(1)?,
                    value: r.get(2)?,
                    standard_error: r.get(3)?,
                    low_95: r.get(4)?,
                    high_95: r.get(5)?,
                })
            })
            .map_err(|e| self.err(e))?
            .collect::<Result<_, _>>()
            .map_err(|e| self.err(e))?;
        Ok(Some(record))
    }

    /// Every kept calibration, in the order they were saved.
    pub fn list(&self) -> Result<Vec<Record>, LibraryError> {
        let names: Vec<String> = {
            let mut st = self
                .conn
                .prepare("SELECT name FROM calibrations ORDER BY id")
                .map_err(|e| self.err(e))?;
            st.query_map([], |r| r.get(0))
                .map_err(|e| self.err(e))?
                .collect::<Result<_, _>>()
                .map_err(|e| self.err(e))?
        };
        names
            .iter()
            .map(|n| Ok(self.get(n)?.expect("listed just now")))
            .collect()
    }

    /// The schema version of the open file.
    pub fn schema_version(&self) -> Result<i32, LibraryError> {
        self.version()
    }
}

/// What `[calibration]` takes.
const TAKES: [&str; 4] = ["friction", "soil", "pump", "drives"];

/// A kept calibration as a scenario's `[calibration]` takes it.
pub(crate) struct Taken<'a> {
    raw: &'a toml::Spanned<crate::raw::RawCalibration>,
    record: Record,
    take: Vec<String>,
}

/// The calibration `[calibration]` names, read from its library.
pub(crate) fn load<'a>(
    src: &crate::error::Source,
    raw: &'a toml::Spanned<crate::raw::RawCalibration>,
    base_dir: Option<&Path>,
) -> Result<Taken<'a>, crate::ScenarioError> {
    let c = raw.get_ref();
    let file = src.named_file(base_dir, &c.library, "calibration.library")?;
    let at = |span: std::ops::Range<usize>, field: &str, m: String| src.error(span, field, m);
    if !file.exists() {
        return Err(at(
            c.library.span(),
            "calibration.library",
            format!("no calibration library at {}", file.display()),
        ));
    }
    let lib = Library::open(&file)
        .map_err(|e| at(c.library.span(), "calibration.library", e.to_string()))?;
    let record = lib
        .get(c.name.get_ref())
        .map_err(|e| at(c.library.span(), "calibration.library", e.to_string()))?
        .ok_or_else(|| {
            at(
                c.name.span(),
                "calibration.name",
                format!(
                    "no calibration named {:?} in {}",
                    c.name.get_ref(),
                    file.display()
                ),
            )
        })?;
    let take: Vec<String> = match &c.take {
        None => vec!["friction".into(), "soil".into()],
        Some(t) => {
            for w in t.get_ref() {
                if !TAKES.contains(&w.as_str()) {
                    return Err(at(
                        t.span(),
                        "calibration.take",
                        format!(
                            "unknown {w:?}: expected \"friction\", \"soil\", \"pump\" or \"drives\""
                        ),
                    ));
                }
            }
            t.get_ref().clone()
        }
    };
    Ok(Taken { raw, record, take })
}

impl Taken<'_> {
    fn takes(&self, what: &str) -> bool {
        self.take.iter().any(|t| t == what)
    }

    fn value(&self, name: &str) -> Option<f64> {
        self.record
            .parameters
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.value)
    }

    fn error(&self, src: &crate::error::Source, message: String) -> crate::ScenarioError {
        src.error(self.raw.get_ref().name.span(), "calibration.name", message)
    }

    fn missing(&self, src: &crate::error::Source, what: &str) -> crate::ScenarioError {
        self.error(
            src,
            format!("calibration {:?} has no {what}", self.record.name),
        )
    }

    /// The scenario's string and soil with the kept friction and soil, where taken.
    pub(crate) fn string_and_soil(
        &self,
        src: &crate::error::Source,
        scenario: &crate::raw::RawScenario,
        string: edrill::string::DrillString,
        soil: Option<edrill::soils::Soil>,
    ) -> Result<(edrill::string::DrillString, Option<edrill::soils::Soil>), crate::ScenarioError>
    {
        // One soil: the layers' values weighted by their kept samples (one each where a record
        // of before the weights were kept has none), as `calibrate --write-scenario` does.
        let mean = |prefix: &str| -> Option<f64> {
            let samples = |layer: &str| {
                self.value(&format!("{LAYER_SAMPLES}[{layer}]"))
                    .map_or(1, |n| n as usize)
            };
            let layers: Vec<(f64, usize)> = (self.record.parameters.iter())
                .filter_map(|p| {
                    let layer = p.name.strip_prefix(prefix)?.strip_suffix(']')?;
                    Some((p.value, samples(layer)))
                })
                .collect();
            edrill::calibrate::one_soil(&layers)
        };
        let mut string = string;
        let mut soil = soil;
        if self.takes("friction") {
            let mb = self
                .value("mu_beta")
                .ok_or_else(|| self.missing(src, "wall friction (mu_beta)"))?;
            let beta = string.lubrication_factor();
            string = string
                .with_friction(mb / beta, beta)
                .map_err(|e| self.error(src, e.to_string()))?;
        }
        if self.takes("soil") {
            let eta = scenario
                .tool
                .as_ref()
                .and_then(|t| t.get_ref().efficiency.as_ref())
                .map_or(edrill::cutting::DEFAULT_TOOL_EFFICIENCY, |e| *e.get_ref());
            let se = mean("specific_energy[")
                .or_else(|| mean("se_over_eta[").map(|q| q * eta))
                .ok_or_else(|| self.missing(src, "specific energy"))?;
            let name = soil
                .as_ref()
                .map_or("calibrated".to_string(), |s| s.name.clone());
            soil = Some(
                edrill::soils::Soil::new(&name, se, &format!("calibration {:?}", self.record.name))
                    .map_err(|e| self.error(src, e.to_string()))?,
            );
        }
        Ok((string, soil))
    }

    /// The scenario's rig with the kept pump law and drive efficiencies, where taken: the paper's
    /// law's base and loss per metre, or a Bingham mud's μ_p and τ_y, in the scenario's form; each
    /// drive's motor efficiency `η/η_gb` (the pump's `η/(η_pump·η_gb)`), which must stay in (0, 1].
    pub(crate) fn rig(
        &self,
        src: &crate::error::Source,
        spec: crate::power::RigSpec,
    ) -> Result<crate::power::RigSpec, crate::ScenarioError> {
        use edrill::hydraulics::{PressureModel, Rheology};
        let mut spec = spec;
        if self.takes("pump") {
            spec.pressure = match spec.pressure {
                PressureModel::Linear { .. } => PressureModel::Linear {
                    base_pressure: self
                        .value("base_pressure")
                        .ok_or_else(|| self.missing(src, "pump law (base_pressure)"))?,
                    loss_per_metre: self
                        .value("pressure_per_metre")
                        .ok_or_else(|| self.missing(src, "pump law (pressure_per_metre)"))?,
                },
                PressureModel::Circuit { fluid, circuit } => {
                    let Rheology::Bingham {
                        plastic_viscosity, ..
                    } = fluid.rheology
                    else {
                        return Err(self.error(
                            src,
                            "the scenario's mud is a power-law fluid: a calibration keeps a Bingham mud's plastic_viscosity and yield_point".into(),
                        ));
                    };
                    let yield_point = self
                        .value("yield_point")
                        .ok_or_else(|| self.missing(src, "mud (yield_point)"))?;
                    PressureModel::Circuit {
                        fluid: edrill::hydraulics::Fluid {
                            rheology: Rheology::Bingham {
                                plastic_viscosity: self
                                    .value("plastic_viscosity")
                                    .unwrap_or(plastic_viscosity),
                                yield_point,
                            },
                            ..fluid
                        },
                        circuit,
                    }
                }
            };
            spec.pressure
                .validate()
                .map_err(|e| self.error(src, format!("the kept pump law: {e}")))?;
        }
        if self.takes("drives") {
            let pump = spec.rig.pump.efficiency;
            let drives = [
                ("rotary_efficiency", &mut spec.rig.rotary, 1.0),
                ("mast_efficiency", &mut spec.rig.mast, 1.0),
                ("pump_set_efficiency", &mut spec.rig.pump_drive, pump),
            ];
            let mut found = 0;
            for (name, drive, share) in drives {
                let Some(eta) = self.value(name) else {
                    continue;
                };
                let motor = eta / (share * drive.gearbox.efficiency);
                if !(motor > 0.0 && motor <= 1.0) {
                    return Err(self.error(
                        src,
                        format!(
                            "{name} {eta:.4} over the scenario's gearbox{} ({:.4}) gives a motor efficiency of {motor:.4}, outside (0, 1]",
                            if share < 1.0 { " and pump" } else { "" },
                            share * drive.gearbox.efficiency
                        ),
                    ));
                }
                drive.motor_efficiency = motor;
                found += 1;
            }
            if found == 0 {
                return Err(self.missing(src, "drive efficiency"));
            }
        }
        Ok(spec)
    }
}

fn insert_parameters(
    tx: &rusqlite::Transaction<'_>,
    id: i64,
    params: &[StoredParameter],
) -> rusqlite::Result<()> {
    let mut st = tx.prepare(
        "INSERT INTO parameters (calibration_id, position, name, unit, value, standard_error, low_95, high_95)
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
    )?;
    for (i, p) in params.iter().enumerate() {
        st.execute(params![
            id,
            i as i64,
            p.name,
            p.unit,
            p.value,
            p.standard_error,
            p.low_95,
            p.high_95
        ])?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(name: &str) -> Record {
        Record {
            name: name.into(),
            site: "Lauterbach crossing".into(),
            soil: "claystone, stiff".into(),
            rig: "e-HDD 120 kN".into(),
            tool: "reamer 200/80 mm".into(),
            date: "2026-12-16".into(),
            log: "ream.csv".into(),
            parameters: vec![
                StoredParameter {
                    name: "mu_beta".into(),
                    unit: "1".into(),
                    value: 0.15,
                    standard_error: 0.001,
                    low_95: 0.148,
                    high_95: 0.152,
                },
                StoredParameter {
                    name: "specific_energy[0]".into(),
                    unit: "Pa".into(),
                    value: 3.6e7,
                    standard_error: 1e5,
                    low_95: 3.58e7,
                    high_95: 3.62e7,
                },
            ],
        }
    }

    /// A kept parameter of no uncertainty.
    fn stored(name: &str, value: f64) -> StoredParameter {
        StoredParameter {
            name: name.into(),
            unit: String::new(),
            value,
            standard_error: 0.0,
            low_95: value,
            high_95: value,
        }
    }

    fn temp(tag: &str) -> std::path::PathBuf {
        let d = tempfile::tempdir().unwrap().keep();
        d.join(format!("{tag}.sqlite"))
    }

    #[test]
    fn a_calibration_is_written_read_back_and_listed() {
        // Exact: the values go through SQLite's REAL (an f64) and back.
        let path = temp("roundtrip");
        let mut lib = Library::open(&path).unwrap();
        lib.save(&record("a")).unwrap();
        lib.save(&record("b")).unwrap();
        drop(lib);
        let lib = Library::open(&path).unwrap();
        assert_eq!(lib.schema_version().unwrap(), SCHEMA_VERSION);
        assert_eq!(lib.get("a").unwrap().unwrap(), record("a"));
        assert!(lib.get("c").unwrap().is_none());
        let names: Vec<String> = lib.list().unwrap().into_iter().map(|r| r.name).collect();
        assert_eq!(names, ["a", "b"]);
    }

    #[test]
    fn a_circuit_scenario_takes_the_kept_mud_and_refuses_an_impossible_efficiency() {
        // A Bingham circuit takes μ_p and τ_y as kept (exact); a rotary efficiency above the
        // scenario's gearbox's is refused at the calibration's name, since η_m would pass 1.
        let path = temp("mud");
        let mut kept = record("mud");
        kept.parameters = vec![
            stored("plastic_viscosity", 0.021),
            stored("yield_point", 7.5),
            stored("rotary_efficiency", 0.97),
        ];
        Library::open(&path).unwrap().save(&kept).unwrap();
        let reference = include_str!("../../../scenarios/reference.toml");
        let text: String = reference
            .lines()
            .filter(|l| !l.starts_with("base_pressure") && !l.starts_with("pressure_per_metre"))
            .map(|l| format!("{l}\n"))
            .collect::<String>()
            .replace(
                "[pump]",
                "[pump]\ncircuit = { hole_diameter = \"200 mm\", nozzle_area = \"2 cm2\", rheology = \"bingham\", plastic_viscosity = \"15 cP\", yield_point = \"10 Pa\" }",
            )
            + &format!(
                "\n[calibration]\nlibrary = \"{}\"\nname = \"mud\"\ntake = [\"pump\"]\n",
                path.file_name().unwrap().to_str().unwrap()
            );
        let dir = path.parent();
        let s = crate::parse_str("mud.toml", &text, dir).unwrap();
        match s.rig.pressure {
            edrill::hydraulics::PressureModel::Circuit { fluid, .. } => assert_eq!(
                fluid.rheology,
                edrill::hydraulics::Rheology::Bingham {
                    plastic_viscosity: 0.021,
                    yield_point: 7.5
                }
            ),
            other => panic!("{other:?}"),
        }
        let text = text.replace("take = [\"pump\"]", "take = [\"drives\"]");
        let e = crate::parse_str("mud.toml", &text, dir).unwrap_err();
        assert_eq!(e.field, "calibration.name", "{e}");
        assert!(e.message.contains("outside (0, 1]"), "{e}");
    }

    #[test]
    fn kept_layers_give_the_one_soil_weighted_by_their_samples() {
        // Two layers, 30 and 10 kWh/m³, over 300 and 100 samples: the one soil is
        // (30·300 + 10·100)/400 = 25 kWh/m³, as `calibrate --write-scenario` writes it
        // (edrill::calibrate::one_soil); without the kept samples (a record of before): 20.
        let path = temp("layers");
        let mut kept = record("layers");
        kept.parameters = vec![
            stored("specific_energy[0]", 30.0 * 3.6e6),
            stored("specific_energy[1]", 10.0 * 3.6e6),
            stored("layer_samples[0]", 300.0),
            stored("layer_samples[1]", 100.0),
        ];
        let mut unweighted = kept.clone();
        unweighted.name = "old".into();
        unweighted.parameters.truncate(2);
        let mut lib = Library::open(&path).unwrap();
        lib.save(&kept).unwrap();
        lib.save(&unweighted).unwrap();
        let reference = include_str!("../../../scenarios/reference.toml");
        let se = |name: &str| {
            let text = format!(
                "{reference}\n[calibration]\nlibrary = \"{}\"\nname = \"{name}\"\ntake = [\"soil\"]\n",
                path.file_name().unwrap().to_str().unwrap()
            );
            let s = crate::parse_str("layers.toml", &text, path.parent()).unwrap();
            s.soil.unwrap().specific_energy / 3.6e6
        };
        assert!((se("layers") - 25.0).abs() < 1e-12, "{}", se("layers"));
        assert!((se("old") - 20.0).abs() < 1e-12, "{}", se("old"));
        let direct = edrill::calibrate::one_soil(&[(30.0, 300), (10.0, 100)]).unwrap();
        assert!((direct - 25.0).abs() < 1e-12);
    }

    #[test]
    fn a_name_kept_twice_is_refused_and_leaves_the_library_as_it_was() {
        let path = temp("dup");
        let mut lib = Library::open(&path).unwrap();
        lib.save(&record("a")).unwrap();
        let mut other = record("a");
        other.site = "elsewhere".into();
        let e = lib.save(&other).unwrap_err();
        assert!(e.to_string().contains("already kept"), "{e}");
        assert_eq!(lib.get("a").unwrap().unwrap(), record("a"));
        assert_eq!(lib.list().unwrap().len(), 1);
    }

    #[test]
    fn a_version_1_library_is_migrated_with_its_calibrations() {
        let path = temp("v1");
        let conn = Connection::open(&path).unwrap();
        conn.execute_batch(CREATE_V1).unwrap();
        let r = record("old");
        conn.execute(
            "INSERT INTO calibrations (name, site, date, log, parameters) VALUES (?1, ?2, ?3, ?4, ?5)",
            params![r.name, r.site, r.date, r.log, serde_json::to_string(&r.parameters).unwrap()],
        )
        .unwrap();
        drop(conn);
        let mut lib = Library::open(&path).unwrap();
        assert_eq!(lib.schema_version().unwrap(), 2);
        let got = lib.get("old").unwrap().unwrap();
        assert_eq!(got.parameters, r.parameters);
        assert_eq!(
            (got.site.as_str(), got.soil.as_str()),
            (r.site.as_str(), "")
        );
        lib.save(&record("new")).unwrap();
        assert_eq!(lib.list().unwrap().len(), 2);
    }

    #[test]
    fn a_newer_schema_is_refused() {
        let path = temp("v9");
        Connection::open(&path)
            .unwrap()
            .execute_batch("PRAGMA user_version = 9;")
            .unwrap();
        let e = Library::open(&path).err().unwrap();
        assert!(e.to_string().contains("version 9, newer"), "{e}");
    }

    #[test]
    fn writers_on_four_connections_at_once_lose_nothing() {
        // 4 threads × 25 saves, each on its own connection (SQLite locks the file for each,
        // exactly as for separate processes): all 100 kept, each whole.
        let path = temp("concurrent");
        Library::open(&path).unwrap();
        let threads: Vec<_> = (0..4)
            .map(|t| {
                let path = path.clone();
                std::thread::spawn(move || {
                    let mut lib = Library::open(&path).unwrap();
                    for i in 0..25 {
                        lib.save(&record(&format!("t{t}-{i}"))).unwrap();
                    }
                })
            })
            .collect();
        for t in threads {
            t.join().unwrap();
        }
        let lib = Library::open(&path).unwrap();
        let all = lib.list().unwrap();
        assert_eq!(all.len(), 100);
        assert!(all.iter().all(|r| r.parameters.len() == 2));
    }
}

//! The JSON Schema of every command's `--json` output, derived from the report types
//! (schemars): what each field is, its unit (in its name and description) and which may be
//! `null`. `edrill schema` prints them; `docs/schema/` keeps them.

use schemars::{JsonSchema, SchemaGenerator, generate::SchemaSettings};

/// The commands whose `--json` output a schema describes, with the schema (draft 2020-12).
pub fn report_schemas() -> Vec<(&'static str, serde_json::Value)> {
    fn of<T: JsonSchema>() -> serde_json::Value {
        let generator = SchemaGenerator::new(SchemaSettings::draft2020_12());
        serde_json::to_value(generator.into_root_schema_for::<T>()).expect("a schema is JSON")
    }
    vec![
        ("check", of::<crate::check::CheckReport>()),
        ("new", of::<crate::new::NewReport>()),
        ("run", of::<crate::job::JobReport>()),
        ("torque-drag", of::<crate::torque_drag::TorqueDragReport>()),
        ("track", of::<crate::track::TrackReport>()),
        ("envelope", of::<crate::envelope::EnvelopeReport>()),
        ("battery", of::<crate::battery::BatteryReport>()),
        ("compare", of::<crate::compare::CompareReport>()),
        ("torsion", of::<crate::torsion::TorsionReport>()),
        ("plan", of::<crate::plan::PlanReport>()),
        ("pullback", of::<crate::pullback::PullbackReport>()),
        ("frac-out", of::<crate::frac_out::FracOutReport>()),
        ("sweep", of::<crate::sweep::SweepOutput<'static>>()),
        ("optimize", of::<crate::optimize::OptimizeReport>()),
        ("design", of::<crate::design::DesignReport>()),
        ("calibrate", of::<crate::calibrate::CalibrationReport>()),
    ]
}

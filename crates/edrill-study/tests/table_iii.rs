//! The reference job against the paper's Table III, read as the paper defines it: per phase the
//! mean power ("hourly energy demand") and the peak power ("max hourly power demand"), each
//! within 25 % of the paper's for the reasons docs/MODELS.md gives.

use edrill::mission::state::PhaseKind;
use edrill::mission::{TableIiiComparison, TableIiiRow};
use edrill_study::job::JobStudy;
use edrill_study::{Quiet, Study};
use std::sync::OnceLock;

/// The reference job, run once for every test.
fn reference_job() -> &'static JobStudy {
    static JOB: OnceLock<JobStudy> = OnceLock::new();
    JOB.get_or_init(|| {
        Study::example("reference")
            .unwrap()
            .run(&mut Quiet)
            .unwrap()
    })
}

fn rows() -> Vec<TableIiiComparison> {
    TableIiiComparison::of(&reference_job().result.phases)
}

#[test]
fn every_row_of_table_iii_is_compared_once_and_the_trip_in_within_the_pullback() {
    let kinds: Vec<PhaseKind> = rows().iter().map(|r| r.paper.kind).collect();
    use PhaseKind::*;
    assert_eq!(
        kinds,
        [
            Installation,
            PilotBore,
            ToolChange,
            Reaming,
            Pullback,
            Uninstall
        ]
    );
    // The pullback's row: the trip-in and the pullback together, energy over time (1e-12).
    let phases = &reference_job().result.phases;
    let of = |k: PhaseKind| phases.iter().find(|p| p.kind == k).unwrap();
    let (trip, pull) = (of(TripIn), of(Pullback));
    let row = rows()
        .into_iter()
        .find(|r| r.paper.kind == Pullback)
        .unwrap();
    let mean = (trip.energy + pull.energy) / (trip.duration + pull.duration);
    assert!((row.mean_power / mean - 1.0).abs() < 1e-12);
    assert_eq!(row.peak_power, trip.peak_power.max(pull.peak_power));
    assert_eq!(TableIiiRow::of(TripIn), TableIiiRow::of(Pullback));
}

#[test]
fn the_reference_jobs_mean_and_peak_powers_are_table_iiis_within_25_percent() {
    for row in rows() {
        let paper = row.paper;
        assert!(row.peak_power >= row.mean_power);
        for (what, job, table) in [
            ("mean", row.mean_power, paper.mean_power),
            ("peak", row.peak_power, paper.peak_power),
        ] {
            if paper.kind == PhaseKind::ToolChange {
                // The paper's 0 kW is a rig left idle; edrill keeps the 1 kW auxiliaries and the
                // 1.5 kW rod loader on for the 30 min (docs/MODELS.md): 2.5 kW, mean and peak.
                assert!((job - 2.5e3).abs() < 1.0, "{what} {job}");
                continue;
            }
            let error = job / table - 1.0;
            assert!(
                error.abs() <= 0.25,
                "{}: {what} {:.1} kW against Table III's {:.0} kW ({:+.0} %): docs/MODELS.md",
                paper.kind,
                job / 1e3,
                table / 1e3,
                100.0 * error
            );
        }
    }
}

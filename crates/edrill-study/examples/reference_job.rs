//! Run the paper's reference job from Rust through the study API: load the embedded scenario,
//! run the whole job on its battery, print the energy per phase.
//!
//! `cargo run -p edrill-study --example reference_job`

use edrill_study::{Quiet, Study};

fn main() -> Result<(), edrill_study::Error> {
    let study = Study::default_example()?;
    let job = study.run(&mut Quiet)?.report;
    println!("{}: {:?}", job.scenario, job.ending);
    for p in &job.phases {
        println!(
            "{:<14} {:6.2} h {:7.1} kWh  mean {:5.1} kW",
            p.name, p.duration_h, p.energy_kwh, p.mean_power_kw
        );
    }
    let lowest = job.lowest_state_of_charge.unwrap_or(f64::NAN);
    println!("lowest state of charge {:.0} %", 100.0 * lowest);
    for w in &job.warnings {
        println!("warning: {w}");
    }
    Ok(())
}

//! Tracked-vehicle dynamics: a 60 s manoeuvre (climb of 30 % on dry sand with Table II's rig,
//! and a 60 s turn of 8 m radius). Throughput is in simulated seconds, so criterion's
//! "elements/s" reads as simulated seconds per wall-clock second.
//!
//! Measured (release, 2 shared cores under load, `--measurement-time 3`): climb 19.4 ms per
//! 60 s run, about 3100 simulated s per s; turn 23.5 ms, about 2600 simulated s per s.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use edrill::tracks::{Command, Manoeuvre, SimulationOptions, TerrainSoil, Vehicle, simulate};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let vehicle = Vehicle::reference();
    let soil = TerrainSoil::preset("dry-sand").expect("preset");
    let options = SimulationOptions {
        record_every: 10,
        ..SimulationOptions::default()
    };
    let mut group = c.benchmark_group("tracks_60s");
    group.throughput(Throughput::Elements(60));
    for name in ["climb", "turn"] {
        let mut manoeuvre = Manoeuvre::preset(name).expect("standard manoeuvre");
        manoeuvre.duration = 60.0;
        if name == "turn" {
            manoeuvre.command = Command::Turn {
                radius: 8.0,
                speed: 3.0 / 3.6,
            };
        }
        group.bench_function(name, |b| {
            b.iter(|| simulate(&vehicle, &soil, black_box(&manoeuvre), &options).expect("runs"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! One 200 × 200 operating envelope of the paper's reaming case (L = 200 m, 3 m elements),
//! with the friction table prepared inside the timed loop (the whole job) and outside it
//! (the sweep alone), for constant and mapped tool efficiency.

use criterion::{Criterion, criterion_group, criterion_main};
use edrill::cutting::efficiency_map::illustrative_points;
use edrill::cutting::{EfficiencyMap, ToolEfficiency};
use edrill::envelope::{StringInHole, Sweep, operating_envelope, reference};
use edrill::rig::Rig;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let rig = Rig::reference();
    let pressure = reference::pressure();
    let friction = reference::friction();
    let grid = reference::grid();
    let string = StringInHole::along(&reference::path(), 200.0, 3.0).expect("string");
    let constant = reference::cut();
    let mut mapped = reference::cut();
    mapped.tool.efficiency =
        ToolEfficiency::Map(EfficiencyMap::fit(&illustrative_points()).expect("map"));
    let mut group = c.benchmark_group("envelope_200x200");
    for (name, cut) in [("constant_eta", &constant), ("mapped_eta", &mapped)] {
        group.bench_function(format!("{name}/prepare_and_sweep"), |b| {
            b.iter(|| {
                operating_envelope(
                    black_box(cut),
                    &rig,
                    &pressure,
                    friction,
                    &string,
                    black_box(&grid),
                )
            })
        });
        let sweep = Sweep::new(cut, &rig, &pressure, friction, &string).expect("sweep");
        group.bench_function(format!("{name}/sweep_only"), |b| {
            b.iter(|| sweep.run(black_box(&grid)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

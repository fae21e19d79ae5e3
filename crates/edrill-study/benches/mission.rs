//! Wall time of the whole reference job (the embedded default scenario, as `edrill run`
//! simulates it) with the quasi-static string, on the grid and on its battery; and with every
//! reaming stroke on the dynamic string (n_d = 5), by the scenario's bit-rock law and by the
//! paper's law (the latter's three short-string strokes in stick-slip dominate its time).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let e = edrill_scenario::example(edrill_scenario::DEFAULT_EXAMPLE).expect("embedded");
    let scenario = edrill_scenario::parse_str(e.name, e.text, None).expect("valid");
    let job = scenario.job().expect("the reference has a job");
    let mut group = c.benchmark_group("mission");
    group.sample_size(10);
    group.bench_function("reference_job_quasi_static", |b| {
        b.iter(|| black_box(&job).simulate(None).expect("runs"))
    });
    group.bench_function("reference_job_on_its_battery", |b| {
        b.iter(|| {
            let mut pack = scenario.battery().expect("valid pack");
            black_box(&job).simulate(Some(&mut pack)).expect("runs")
        })
    });
    let mut dynamic = job.clone();
    dynamic.string_model = edrill::mission::StringModel::Dynamic(scenario.torsion.dynamics());
    group.bench_function("reference_job_dynamic_bit_rock", |b| {
        b.iter(|| black_box(&dynamic).simulate(None).expect("runs"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! The design search on the embedded `design` example (a season of the reference job, the
//! shipped catalogue of 2 304 combinations): pruned by the jobs' needs and bisected over the
//! pack, against the brute force of every combination and pack size.

use criterion::{Criterion, criterion_group, criterion_main};
use edrill_study::Quiet;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let e = edrill_scenario::study_example("design").expect("embedded");
    let spec = edrill_scenario::design::parse(e.name, e.text, None).expect("valid");
    let mut group = c.benchmark_group("design");
    group.sample_size(10);
    group.bench_function("reference_season_pruned", |b| {
        b.iter(|| edrill_study::design::design(black_box(&spec), false, &mut Quiet).expect("runs"))
    });
    group.bench_function("reference_season_brute_force", |b| {
        b.iter(|| edrill_study::design::design(black_box(&spec), true, &mut Quiet).expect("runs"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

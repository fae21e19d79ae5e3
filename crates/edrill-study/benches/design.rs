//! The design search on the embedded `design` example (a season of the reference job): on the
//! shipped catalogue with its assembled drives, pruned by the jobs' needs, by drives matched or
//! beaten, and bisected over the pack; and on its drives bought whole only (2 304
//! combinations), pruned against the brute force of every combination and pack size (the brute
//! force of the whole catalogue, about 2.7 min, is timed once in the GUIDE, not here).

use criterion::{Criterion, criterion_group, criterion_main};
use edrill_study::Quiet;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let e = edrill_scenario::study_example("design").expect("embedded");
    let spec = edrill_scenario::design::parse(e.name, e.text, None).expect("valid");
    let mut whole = spec.clone();
    for drives in [&mut whole.catalogue.rotary, &mut whole.catalogue.mast] {
        drives.retain(|p| p.item.thermal.is_none());
    }
    let mut group = c.benchmark_group("design");
    group.sample_size(10);
    group.bench_function("reference_season_pruned", |b| {
        b.iter(|| edrill_study::design::design(black_box(&spec), false, &mut Quiet).expect("runs"))
    });
    group.bench_function("whole_drives_pruned", |b| {
        b.iter(|| edrill_study::design::design(black_box(&whole), false, &mut Quiet).expect("runs"))
    });
    group.bench_function("whole_drives_brute_force", |b| {
        b.iter(|| edrill_study::design::design(black_box(&whole), true, &mut Quiet).expect("runs"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Real-time factor of the 200 m normal reaming case (60 s simulated) for n_d = 1, 5, 20.
//!
//! Criterion reports the wall time of one 60 s run; the real-time factor is 60 s divided by it
//! (also printed once per n_d before measuring).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use edrill::torsion::{ReamingCase, simulate};
use std::hint::black_box;
use std::time::Instant;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("torsion_reaming_200m_60s");
    group.sample_size(10);
    for n in [1usize, 5, 20] {
        let input = ReamingCase::reference(n)
            .and_then(|case| case.input())
            .expect("the paper case builds");
        let start = Instant::now();
        let run = simulate(&input).expect("the paper case runs");
        let wall = start.elapsed().as_secs_f64();
        eprintln!(
            "n_d = {n}: {} steps, real-time factor ≈ {:.0}",
            run.steps,
            input.duration / wall
        );
        group.bench_with_input(BenchmarkId::new("simulate", n), &input, |b, input| {
            b.iter(|| simulate(black_box(input)).expect("runs"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Real-time factor of the 200 m normal reaming case (60 s simulated) for n_d = 1, 5, 20, and of
//! a whole stroke of the reference job (a 3 m rod at 0.35 m/min, 514 s, n_d = 5), rigid on the
//! paper's law and axially compliant on the bit-rock law.
//!
//! Also the co-simulation of the FMU: 10 s of the 200 m ream stepped at 10 ms and 1 ms.
//!
//! Criterion reports the wall time of one run; the real-time factor is the simulated time
//! divided by it (also printed once per case before measuring).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use edrill::torsion::{Cosimulation, ReamingCase, simulate};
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

    let mut stroke = c.benchmark_group("torsion_reference_stroke_514s");
    stroke.sample_size(10);
    let mut case = ReamingCase::reference(5).expect("the paper case builds");
    case.advance = 0.35 / 60.0;
    case.duration = 3.0 / case.advance;
    case.output_interval = 1.0;
    let input = case.input().expect("the stroke builds");
    let start = Instant::now();
    let run = simulate(&input).expect("the stroke runs");
    let wall = start.elapsed().as_secs_f64();
    eprintln!(
        "stroke: {} steps, real-time factor ≈ {:.0}",
        run.steps,
        input.duration / wall
    );
    stroke.bench_function("simulate", |b| {
        b.iter(|| simulate(black_box(&input)).expect("runs"))
    });
    // The same stroke on the bit-rock law with the axially compliant string in mud (each node's
    // normal force at its own spring tension).
    case.law = edrill::cutting::CuttingLaw::BitRock(edrill::cutting::BitContact::default());
    case.dynamics.axial_compliance = true;
    let input = case.input().expect("the compliant stroke builds");
    let start = Instant::now();
    let run = simulate(&input).expect("the compliant stroke runs");
    eprintln!(
        "compliant stroke: {} steps, real-time factor ≈ {:.0}",
        run.steps,
        input.duration / start.elapsed().as_secs_f64()
    );
    stroke.bench_function("simulate_bit_rock_compliant", |b| {
        b.iter(|| simulate(black_box(&input)).expect("runs"))
    });
    stroke.finish();

    // The co-simulation (the FMU's stepping): 10 s of the reference ream, n_d = 5, the commands
    // held over each communication step.
    let mut cosim = c.benchmark_group("torsion_cosimulation_10s");
    cosim.sample_size(10);
    let input = ReamingCase::reference(5)
        .and_then(|case| case.input())
        .expect("the paper case builds");
    for step in [0.01f64, 0.001] {
        cosim.bench_with_input(
            BenchmarkId::new("step_ms", step * 1e3),
            &step,
            |b, &step| {
                b.iter(|| {
                    let mut run = Cosimulation::new(black_box(&input), 0.0).expect("builds");
                    for _ in 0..(10.0 / step).round() as usize {
                        run.step(step).expect("steps");
                    }
                    run.sample()
                })
            },
        );
    }
    cosim.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

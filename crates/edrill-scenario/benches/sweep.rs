//! A sweep's cost: one case (its scenario from the sweep, the whole job on its pack, its
//! figures), and 1000 cases of the shipped Latin hypercube on every core, as `edrill sweep`
//! runs them.

use criterion::{Criterion, criterion_group, criterion_main};
use edrill::explore::JobFigures;
use edrill_scenario::sweep::{Case, Sweep};
use rayon::prelude::*;

fn figures(sweep: &Sweep, case: &Case) -> JobFigures {
    let s = sweep.scenario(case).unwrap();
    let job = s.job().unwrap();
    let mut pack = s.battery().unwrap();
    let r = job.simulate(Some(&mut pack)).unwrap();
    JobFigures::of(&job, &r)
}

fn bench(c: &mut Criterion) {
    let text = include_str!("../../../scenarios/sweep.toml").replace("cases = 200", "cases = 1000");
    let sweep = edrill_scenario::sweep::parse("sweep.toml", &text, None).unwrap();
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("one_case", |b| b.iter(|| figures(&sweep, &sweep.cases[0])));
    group.bench_function("1000_cases_all_cores", |b| {
        b.iter(|| {
            sweep
                .cases
                .par_iter()
                .map(|case| figures(&sweep, case))
                .collect::<Vec<_>>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

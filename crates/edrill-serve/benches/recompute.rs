//! The planner's recompute after an edit, server side: the depth set in the text (layout kept),
//! the text parsed, and every answer the page asks for made as JSON: `check` (which runs the
//! quasi-static job), `plan`, `pullback`, `frac-out` and `run`. On the embedded `crossing`
//! (the reference crossing, 200 m) and on the 150 m road crossing `edrill new` makes.

use criterion::{Criterion, criterion_group, criterion_main};
use edrill_serve::{api, form};
use edrill_study::{Quiet, Study};
use std::hint::black_box;

fn recompute(text: &str, depth: &str) {
    let text = form::set_in(text, "bore.design.depth", depth).expect("a design bore");
    let study = Study::parse("planner.toml", &text, None).expect("valid");
    for command in ["check", "plan", "pullback", "frac-out", "run"] {
        black_box(
            api::compute(command, &study, serde_json::Value::Null, &mut Quiet).expect("runs"),
        );
    }
}

fn bench(c: &mut Criterion) {
    let crossing = edrill_scenario::example("crossing").expect("embedded").text;
    let words = edrill_scenario::new_crossing::CrossingWords {
        length: "150 m".into(),
        depth: "4 m".into(),
        pipe: "PE4710 160 SDR11".into(),
        soil: "medium-clay".into(),
        ..Default::default()
    };
    let road = edrill_study::new::new_crossing(&words, &mut Quiet)
        .expect("the road crossing")
        .toml;
    let mut group = c.benchmark_group("planner");
    group.sample_size(20);
    group.bench_function("recompute_crossing_200m", |b| {
        b.iter(|| recompute(crossing, "4.5 m"))
    });
    group.bench_function("recompute_road_crossing_150m", |b| {
        b.iter(|| recompute(&road, "4.5 m"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

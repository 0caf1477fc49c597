//! Whole-mission benchmarks (filled in by the sim-core work).
use criterion::{Criterion, criterion_group, criterion_main};

fn missions(c: &mut Criterion) {
    c.bench_function("noop", |b| b.iter(|| 1 + 1));
}

criterion_group!(benches, missions);
criterion_main!(benches);

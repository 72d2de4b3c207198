//! The standalone extended state observer, both forms: `cargo bench -p adrc-core --bench observer`.

use std::hint::black_box;

use adrc_core::{Gains, Observer, ObserverKind, Robot};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

mod common;

fn bench(c: &mut Criterion) {
    let ys = common::stream(4096, 0x5eed);
    let z = Vector3::zeros();
    let mut k = 0;
    for kind in [ObserverKind::Implicit, ObserverKind::Explicit] {
        let mut o =
            Observer::new(&Robot::paper(), Gains::paper().observer, common::DT, kind).unwrap();
        c.bench_function(&format!("observer_update_{}", kind.name()), |b| {
            b.iter(|| {
                k = (k + 1) & 4095;
                black_box(o.update(black_box(&ys[k]), black_box(&z)))
            })
        });
    }
}

criterion_group!(observer, bench);
criterion_main!(observer);

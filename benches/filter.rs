//! The standalone Butterworth filter, 3 axes, one sample: `cargo bench -p adrc-core --bench filter`.

use std::hint::black_box;

use adrc_core::{Butterworth3, Gains};
use criterion::{criterion_group, criterion_main, Criterion};

mod common;

fn bench(c: &mut Criterion) {
    let ys = common::stream(4096, 0x5eed);
    let mut f = Butterworth3::new(Gains::PAPER_CUTOFF, common::DT).unwrap();
    let mut k = 0;
    c.bench_function("butterworth3_step", |b| {
        b.iter(|| {
            k = (k + 1) & 4095;
            black_box(f.step(black_box(&ys[k])))
        })
    });
}

criterion_group!(filter, bench);
criterion_main!(filter);

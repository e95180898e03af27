//! The whole envelope-spectrum path (band-pass, Hilbert, envelope spectrum) on 160 000
//! samples, 4 s at 40 kHz (`cargo bench --bench envelope`).

use criterion::{Criterion, criterion_group, criterion_main};
use gearscope::signal::{Analyzer, Window};

fn envelope(c: &mut Criterion) {
    let fs = 40_000.0;
    let x: Vec<f64> = (0..160_000)
        .map(|i| {
            let t = f64::from(i) / fs;
            (1.0 + 0.5 * (std::f64::consts::TAU * 13.2 * t).cos())
                * (std::f64::consts::TAU * 2100.0 * t).cos()
        })
        .collect();
    let mut an = Analyzer::default();
    an.envelope_spectrum(&x, fs, [1700.0, 2500.0], 4, Window::Hann, 0)
        .unwrap();
    c.bench_function("envelope_spectrum_160k", |b| {
        b.iter(|| {
            an.envelope_spectrum(&x, fs, [1700.0, 2500.0], 4, Window::Hann, 0)
                .unwrap()
        })
    });
}

criterion_group!(benches, envelope);
criterion_main!(benches);

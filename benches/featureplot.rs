//! Feature-plot costs. Peer: `python3 benches/peers/featureplot_numpy.py` (the
//! straightforward NumPy reshape-and-mean per n) on the same signal length.
//! The fused diagnosis (`diagnose`'s pipeline) on 10 s of noise at 12 and 48 kHz, one
//! thread; peer: `python3 benches/peers/diagnose_peer.py --bench` (its envelope methods).
//! The fast kurtogram alone (the levels `diagnose` asks for at 48 kHz: 3); peer:
//! `python3 benches/peers/kurtogram.py --bench` (SciPy `upfirdn`, which also computes only
//! the kept outputs).
//! Run: `cargo bench --bench featureplot`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use machdiag::featureplot::{Feature, FeaturePlotter, FeatureSet, SegmentRange};

const N: usize = 76_800;
const FS: f64 = 76_800.0;

/// |x| of a deterministic pseudo-random signal (the same LCG as the NumPy peer).
fn signal() -> Vec<f64> {
    let mut state: u64 = 1;
    (0..N)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 * 2f64.powi(-53) - 0.5).abs()
        })
        .collect()
}

fn bench_featureplot(c: &mut Criterion) {
    let x = signal();
    let mut g = c.benchmark_group("featureplot_76800");
    g.sample_size(10);
    let sf = FeaturePlotter::new(Feature::ShapeFactor.into()).unwrap();
    g.bench_function("shape_factor_full_n2_to_38400", |b| {
        b.iter(|| black_box(sf.compute(&x, FS, SegmentRange::Full).unwrap()))
    });
    let sf_seq = sf.clone().sequential();
    g.bench_function("shape_factor_full_one_thread", |b| {
        b.iter(|| black_box(sf_seq.compute(&x, FS, SegmentRange::Full).unwrap()))
    });
    let nine: FeatureSet = Feature::DISSERTATION.into_iter().collect();
    let all = FeaturePlotter::new(nine).unwrap();
    g.bench_function("nine_features_one_pass_full", |b| {
        b.iter(|| black_box(all.compute(&x, FS, SegmentRange::Full).unwrap()))
    });
    g.bench_function("nine_single_feature_passes_full", |b| {
        b.iter(|| {
            for f in Feature::DISSERTATION {
                black_box(
                    FeaturePlotter::new(f.into())
                        .unwrap()
                        .compute(&x, FS, SegmentRange::Full)
                        .unwrap(),
                );
            }
        })
    });
    g.finish();

    let mut g = c.benchmark_group("featureplot_band");
    let band = SegmentRange::Band {
        low_hz: 100.0,
        high_hz: 200.0,
    };
    g.bench_function("shape_factor_100_200hz_at_76800", |b| {
        b.iter(|| black_box(sf.compute(&x, FS, band).unwrap()))
    });
    g.bench_function("shape_factor_100_200hz_one_thread", |b| {
        b.iter(|| black_box(sf_seq.compute(&x, FS, band).unwrap()))
    });
    g.finish();
}

/// Gaussian-like noise from the same LCG (sum of four uniforms), `seconds` at `fs`.
fn noise(fs: f64, seconds: f64) -> Vec<f64> {
    let mut state: u64 = 7;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 * 2f64.powi(-53) - 0.5
    };
    (0..(fs * seconds) as usize)
        .map(|_| uniform() + uniform() + uniform() + uniform())
        .collect()
}

fn bench_pipeline(c: &mut Criterion) {
    use machdiag::featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
    use machdiag::featureplot::BearingKinematics;
    let mut g = c.benchmark_group("diagnose_10s");
    g.sample_size(10);
    let pipeline = BearingDiagnosis::new(BearingKinematics::skf_6205(), ShaftSpeed::nominal(29.95));
    let mut with_kurtogram = pipeline.clone();
    with_kurtogram.kurtogram = true;
    for fs in [12_000.0, 48_000.0] {
        let x = noise(fs, 10.0);
        g.bench_function(format!("fused_{}k", fs / 1e3), |b| {
            b.iter(|| black_box(pipeline.run(&x, fs).unwrap()))
        });
        g.bench_function(format!("fused_with_kurtogram_{}k", fs / 1e3), |b| {
            b.iter(|| black_box(with_kurtogram.run(&x, fs).unwrap()))
        });
    }
    g.finish();
}

fn bench_kurtogram(c: &mut Criterion) {
    use machdiag::featureplot::methods::kurtogram::kurtogram;
    let mut g = c.benchmark_group("kurtogram_10s");
    g.sample_size(10);
    for (fs, levels) in [(48_000.0, 3), (48_000.0, 8)] {
        let x = noise(fs, 10.0);
        g.bench_function(format!("{}k_{levels}_levels", fs / 1e3), |b| {
            b.iter(|| black_box(kurtogram(&x, fs, levels).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_featureplot, bench_pipeline, bench_kurtogram);
criterion_main!(benches);

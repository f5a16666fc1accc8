//! The fast kurtogram against its independent NumPy/SciPy peer, `benches/peers/kurtogram.py`
//! (SciPy 1.17.1 `firwin` prototypes and `lfilter`, written from the definition in the
//! module documentation of `featureplot::methods::kurtogram`): the whole map of the same
//! test signal, K = 4, and of a length that no split divides (N = 1999, K = 3), equal to
//! 1e-10.

#![allow(clippy::excessive_precision)] // the peer's 17 digits, kept as printed

use featureplot::methods::kurtogram;

/// The peer's map: (level, kurtosis of each band, lowest first).
const PEER: &[(f64, &[f64])] = &[
    (0.000000, &[5.14851655115595186e+00]),
    (
        1.000000,
        &[1.23323816824804888e+00, 2.86199861564668190e+00],
    ),
    (
        1.584963,
        &[
            3.67065462187743385e-01,
            2.99439722098134720e+00,
            1.35332533400400568e+00,
        ],
    ),
    (
        2.000000,
        &[
            1.61816653627457008e-01,
            5.95593718524330296e-01,
            3.06797558053717623e+00,
            4.74203247580779585e-01,
        ],
    ),
    (
        2.584963,
        &[
            1.76126638765653265e-01,
            1.07190134784031610e-01,
            4.80296126666256651e-01,
            2.42653790559585492e+00,
            9.35718517038679920e-01,
            1.29002231530891631e-01,
        ],
    ),
    (
        3.000000,
        &[
            3.70015887594469461e-01,
            -4.84441709619956029e-02,
            1.29581842482010767e-01,
            3.24409223671905611e-01,
            1.52916291024993178e+00,
            1.31805223779574066e+00,
            1.68366944256423956e-01,
            -8.12803702914823845e-02,
        ],
    ),
    (
        3.584963,
        &[
            2.07660952762454443e-01,
            -9.27832067407232675e-02,
            -2.13943980747632656e-01,
            2.74373221673811507e-02,
            -3.15373532366824971e-02,
            2.03015718382023369e-01,
            7.46354675910748000e-01,
            9.25841090416581469e-01,
            2.91987442682226206e-01,
            2.05347793176864357e-01,
            3.77411061723318397e-01,
            1.58267952648892152e-01,
        ],
    ),
    (
        4.000000,
        &[
            2.01052480211760365e-01,
            1.74429938560466180e-01,
            5.11451660279731435e-02,
            -1.88360192502106116e-01,
            -2.02245859198415756e-01,
            8.56469612936190394e-02,
            -2.95987080507920108e-02,
            6.29970332845459779e-02,
            2.54484500278237213e-01,
            3.99673616869235637e-01,
            3.38370156383397180e-01,
            7.69816671637300054e-02,
            2.07067526584281847e-01,
            1.72672490237813392e-01,
            -2.27103929561403239e-01,
            8.35984941339540377e-02,
        ],
    ),
];

/// The peer's map of the test signal of N = 1999 samples (`--n 1999 --levels 3`): a length
/// that neither split divides, so that every node has a partial last block and tail.
const PEER_ODD: &[(f64, &[f64])] = &[
    (0.000000, &[4.83068095653943530e+00]),
    (
        1.000000,
        &[1.01680092868478056e+00, 2.92442586970333629e+00],
    ),
    (
        1.584963,
        &[
            2.84757160145089117e-01,
            3.13441772462761215e+00,
            1.43749804153804606e+00,
        ],
    ),
    (
        2.000000,
        &[
            1.60369530402571847e-01,
            4.61536035696364699e-01,
            3.18828536142925145e+00,
            5.15195496520926000e-01,
        ],
    ),
    (
        2.584963,
        &[
            1.89390607335818917e-01,
            5.22981499368935232e-02,
            4.59538722403608269e-01,
            2.52064328535083426e+00,
            8.97453610089424370e-01,
            2.97421042758530429e-01,
        ],
    ),
    (
        3.000000,
        &[
            4.31503449186507737e-01,
            -8.33219773065574376e-02,
            -4.97759850640779877e-02,
            2.95400566183845914e-01,
            1.72238732058107757e+00,
            1.39788665949081725e+00,
            1.66120199242540068e-01,
            1.83983735591719544e-02,
        ],
    ),
];

/// The peer's test signal: LCG noise in [−0.5, 0.5) with a decaying burst at 0.3 cycle per
/// sample every 97 samples.
fn test_signal(n: usize) -> Vec<f64> {
    let mut state: u64 = 1;
    let mut x: Vec<f64> = (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 * 2f64.powi(-53) - 0.5
        })
        .collect();
    for start in (0..n).step_by(97) {
        for k in 0..40.min(n - start) {
            let k_f = k as f64;
            x[start + k] +=
                2.0 * (-k_f / 8.0).exp() * (2.0 * std::f64::consts::PI * 0.3 * k_f).cos();
        }
    }
    x
}

fn assert_map_equals(k: &kurtogram::Kurtogram, peer: &[(f64, &[f64])]) {
    assert_eq!(k.levels.len(), peer.len());
    for (row, (level, values)) in k.levels.iter().zip(peer) {
        assert!(
            (row.level - level).abs() < 1e-5,
            "level {} vs {level}",
            row.level
        );
        assert_eq!(row.kurtosis.len(), values.len(), "level {level}");
        for (i, (got, want)) in row.kurtosis.iter().zip(values.iter()).enumerate() {
            assert!(
                (got - want).abs() <= 1e-10 * want.abs().max(1.0),
                "level {level} band {i}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn map_equals_the_scipy_peer() {
    let k = kurtogram(&test_signal(4096), 12_000.0, 4).unwrap();
    assert_map_equals(&k, PEER);
    // The band widths: f_s / 2^(level + 1).
    for row in &k.levels {
        let want = 6_000.0 / 2f64.powf(row.level);
        assert!((row.bandwidth_hz - want).abs() < 1e-6 * want, "{row:?}");
    }
}

#[test]
fn map_of_a_length_no_split_divides_equals_the_scipy_peer() {
    let k = kurtogram(&test_signal(1999), 12_000.0, 3).unwrap();
    assert_map_equals(&k, PEER_ODD);
}

//! The fused diagnosis on arbitrary samples and parameters: an error, `no_signal`, or a
//! verdict whose margins are numbers, never a panic or a hang.
//!
//! Layout of the input: byte 0 chooses the bearing (three catalogue bearings or one built
//! from bytes 1–4), bytes 5–12 the sampling rate, 13–20 the speed, 21 the speed's form and
//! whether the feature plot runs, the rest the samples (little-endian i16, or f32 when
//! byte 21 says so). Half of the parameter encodings are plausible values (a sampling rate
//! of 1–100 kHz, a speed of 1–100 Hz); the other half take the raw f64 bits, so NaN,
//! infinities, negatives and extremes are tried too.
#![no_main]

use libfuzzer_sys::fuzz_target;
use machdiag::featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
use machdiag::featureplot::BearingKinematics;

fn number(bytes: &[u8], plausible: bool, low: f64, high: f64) -> f64 {
    let raw = u64::from_le_bytes(bytes.try_into().expect("8 bytes"));
    if plausible {
        low + (high - low) * (raw >> 11) as f64 / (1u64 << 53) as f64
    } else {
        f64::from_bits(raw)
    }
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 22 {
        return;
    }
    let (head, body) = data.split_at(22);
    let kinematics = match head[0] % 4 {
        0 => BearingKinematics::skf_6205(),
        1 => BearingKinematics::skf_6203(),
        2 => BearingKinematics::mb_er16k(),
        _ => match BearingKinematics::from_mm(
            usize::from(head[1]),
            f64::from(head[2]) * 0.25,
            f64::from(head[3]),
            f64::from(head[4] as i8),
        ) {
            Ok(k) => k,
            Err(_) => return,
        },
    };
    let flags = head[21];
    let fs = number(&head[5..13], flags & 1 == 0, 1e3, 1e5);
    let speed_value = number(&head[13..21], flags & 2 == 0, 1.0, 100.0);
    let speed = if flags & 4 == 0 {
        ShaftSpeed::nominal(speed_value)
    } else {
        ShaftSpeed::Range {
            low_hz: speed_value,
            high_hz: speed_value * (1.0 + f64::from(flags >> 5) * 0.1),
        }
    };
    let samples: Vec<f64> = if flags & 8 == 0 {
        body.chunks_exact(2)
            .map(|c| f64::from(i16::from_le_bytes([c[0], c[1]])) / 1000.0)
            .collect()
    } else {
        body.chunks_exact(4)
            .map(|c| f64::from(f32::from_le_bytes([c[0], c[1], c[2], c[3]])))
            .collect()
    };
    if BearingDiagnosis::no_signal(&samples).is_some() {
        return;
    }
    let mut pipeline = BearingDiagnosis::new(kinematics, speed);
    pipeline.feature_plot = flags & 16 == 0;
    pipeline.kurtogram = true;
    if let Ok(report) = pipeline.run(&samples, fs) {
        let d = &report.decision;
        assert!(!d.margin.is_nan(), "verdict margin NaN");
        for f in &d.faults {
            assert!(!f.margin.is_nan() && !f.own_margin.is_nan(), "{f:?}");
        }
    }
});

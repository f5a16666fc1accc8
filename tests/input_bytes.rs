//! Every reader on arbitrary bytes returns a recording or an error, never panics
//! (the fuzz targets in `fuzz/` run the same readers for longer: docs/RELIABILITY.md).
//! The byte strategies start from a valid file's header so that the readers get past
//! their first check, then corrupt, truncate or extend it.

use std::path::Path;

use machdiag::input::{read_bytes, Format, Selection};
use proptest::prelude::*;

/// A valid file of `format` holding a short ramp.
fn valid(format: Format) -> Vec<u8> {
    match format {
        Format::Csv => b"t;a\n0;0,5\n1;-1,25\n2;3e-3\n".to_vec(),
        Format::Wav => {
            let mut cursor = std::io::Cursor::new(Vec::new());
            let spec = hound::WavSpec {
                channels: 2,
                sample_rate: 12000,
                bits_per_sample: 16,
                sample_format: hound::SampleFormat::Int,
            };
            let mut w = hound::WavWriter::new(&mut cursor, spec).expect("writer");
            for k in 0..64i16 {
                w.write_sample(k * 100).expect("sample");
            }
            w.finalize().expect("finalize");
            cursor.into_inner()
        }
        Format::Mat => {
            std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/two_vars.mat"))
                .expect("fixture")
        }
        Format::F32 | Format::F64 => (0..16).flat_map(|k| (k as f32).to_le_bytes()).collect(),
    }
}

/// Bytes near a valid file: some flipped, the file cut short or extended by junk.
fn near(format: Format) -> impl Strategy<Value = Vec<u8>> {
    near_bytes(valid(format))
}

fn near_bytes(base: Vec<u8>) -> impl Strategy<Value = Vec<u8>> {
    let len = base.len();
    (
        prop::collection::vec((0..len, any::<u8>()), 0..8),
        0..=len,
        prop::collection::vec(any::<u8>(), 0..32),
    )
        .prop_map(move |(flips, cut, tail)| {
            let mut b = base.clone();
            for (i, v) in flips {
                b[i] = v;
            }
            b.truncate(cut);
            b.extend(tail);
            b
        })
}

fn check(bytes: &[u8], format: Format) {
    for selection in [
        Selection::default(),
        Selection {
            column: Some("1".into()),
            variable: Some("x".into()),
            channel: 1,
        },
    ] {
        if let Ok(r) = read_bytes(bytes, Path::new("p"), format, &selection) {
            assert!(!r.samples.is_empty());
            if format == Format::Csv {
                assert!(r.samples.iter().all(|v| v.is_finite()));
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn any_bytes_as_any_format(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        for format in [Format::Csv, Format::Wav, Format::Mat, Format::F32, Format::F64] {
            check(&bytes, format);
        }
    }

    #[test]
    fn csv_near_valid(bytes in near(Format::Csv)) {
        check(&bytes, Format::Csv);
    }

    #[test]
    fn wav_near_valid(bytes in near(Format::Wav)) {
        check(&bytes, Format::Wav);
    }

    #[test]
    fn mat_near_valid(bytes in near(Format::Mat)) {
        check(&bytes, Format::Mat);
    }

    #[test]
    fn compressed_mat_near_valid(bytes in near_bytes(std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/compressed.mat"),
    ).expect("fixture"))) {
        check(&bytes, Format::Mat);
    }

    #[test]
    fn struct_mat_near_valid(bytes in near_bytes(std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mfpt_like.mat"),
    ).expect("fixture"))) {
        check(&bytes, Format::Mat);
    }

    #[test]
    fn compressed_struct_array_mat_near_valid(bytes in near_bytes(std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/struct_array.mat"),
    ).expect("fixture"))) {
        check(&bytes, Format::Mat);
    }

    #[test]
    fn raw_keeps_every_sample(bytes in near(Format::F32)) {
        match read_bytes(&bytes, Path::new("p"), Format::F32, &Selection::default()) {
            Ok(r) => prop_assert_eq!(r.samples.len() * 4, bytes.len()),
            Err(_) => prop_assert!(bytes.is_empty() || bytes.len() % 4 != 0),
        }
    }
}

#[test]
fn utf16_csv_reads_like_utf8() {
    let text = "t\ta\r\n0\t0,5\r\n1\t-1,25\r\n";
    let mut le = vec![0xFF, 0xFE];
    le.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
    let mut be = vec![0xFE, 0xFF];
    be.extend(text.encode_utf16().flat_map(u16::to_be_bytes));
    for bytes in [le, be] {
        let r = read_bytes(
            &bytes,
            Path::new("u.csv"),
            Format::Csv,
            &Selection::default(),
        )
        .expect("UTF-16 CSV");
        assert_eq!(r.samples, vec![0.5, -1.25]);
    }
}

#[test]
fn latin1_csv_reads_with_its_header() {
    // "Beschleunigung m/s²" saved as Latin-1: ² is the byte 0xB2.
    let bytes = b"t;Beschleunigung m/s\xb2\n0;0,5\n1;2\n".to_vec();
    let selection = Selection {
        column: Some("Beschleunigung m/s²".into()),
        ..Selection::default()
    };
    let r = read_bytes(&bytes, Path::new("l.csv"), Format::Csv, &selection).expect("Latin-1");
    assert_eq!(r.samples, vec![0.5, 2.0]);
}

#[test]
fn a_struct_cut_anywhere_is_an_error_or_a_recording() {
    // Every prefix of the uncompressed MFPT-like file (the struct's tags, its field names,
    // each field's header and data cut in turn).
    let whole =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mfpt_like.mat"))
            .expect("fixture");
    for end in 0..whole.len() {
        check(&whole[..end], Format::Mat);
    }
}

//! The CSV reader on arbitrary bytes: an error or a non-empty column of finite numbers,
//! never a panic. The first byte chooses the column asked for.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use machdiag::input::{read_bytes, Format, Selection};

fuzz_target!(|data: &[u8]| {
    let Some((&choice, bytes)) = data.split_first() else {
        return;
    };
    let column = match choice % 4 {
        0 => None,
        1 => Some("0".to_string()),
        2 => Some("1".to_string()),
        _ => Some("a".to_string()),
    };
    let selection = Selection {
        column,
        ..Selection::default()
    };
    if let Ok(r) = read_bytes(bytes, Path::new("fuzz.csv"), Format::Csv, &selection) {
        assert!(!r.samples.is_empty());
        assert!(r.samples.iter().all(|v| v.is_finite()));
    }
});

//! The .mat reader on arbitrary bytes: an error or a non-empty vector, never a panic.
//! The first byte chooses whether a variable is named.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use machdiag::input::{read_bytes, Format, Selection};

fuzz_target!(|data: &[u8]| {
    let Some((&choice, bytes)) = data.split_first() else {
        return;
    };
    let variable = match choice % 3 {
        0 => None,
        1 => Some("x".to_string()),
        _ => Some("X105_DE_time".to_string()),
    };
    let selection = Selection {
        variable,
        ..Selection::default()
    };
    if let Ok(r) = read_bytes(bytes, Path::new("fuzz.mat"), Format::Mat, &selection) {
        assert!(!r.samples.is_empty());
    }
});

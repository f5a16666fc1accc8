//! The raw float32/float64 readers on arbitrary bytes: an error or every sample, never a
//! panic. The first byte chooses the sample size.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use machdiag::input::{read_bytes, Format, Selection};

fuzz_target!(|data: &[u8]| {
    let Some((&choice, bytes)) = data.split_first() else {
        return;
    };
    let (format, size) = if choice % 2 == 0 {
        (Format::F32, 4)
    } else {
        (Format::F64, 8)
    };
    match read_bytes(bytes, Path::new("fuzz.raw"), format, &Selection::default()) {
        Ok(r) => assert_eq!(r.samples.len() * size, bytes.len()),
        Err(_) => assert!(bytes.is_empty() || bytes.len() % size != 0),
    }
});

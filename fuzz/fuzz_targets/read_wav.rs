//! The WAV reader on arbitrary bytes: an error or a non-empty channel, never a panic.
//! The first byte chooses the channel.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use machdiag::input::{read_bytes, Format, Selection};

fuzz_target!(|data: &[u8]| {
    let Some((&choice, bytes)) = data.split_first() else {
        return;
    };
    let selection = Selection {
        channel: usize::from(choice % 3),
        ..Selection::default()
    };
    if let Ok(r) = read_bytes(bytes, Path::new("fuzz.wav"), Format::Wav, &selection) {
        assert!(!r.samples.is_empty());
        assert!(r.sampling_hz.is_some());
    }
});

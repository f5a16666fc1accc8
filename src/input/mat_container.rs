//! The top-level container of a MATLAB v5/v7 .mat file, read before the `matfile` crate
//! parses it: a 128-byte header, then data elements (an 8-byte tag — type and size — and
//! the data, padded to 8 bytes). Compressed elements (type 15, zlib) are inflated here with
//! a size limit, elements other than arrays (type 14) are dropped, and the result — every
//! array uncompressed — goes to `matfile`. That keeps a small file from inflating without
//! bound (a zlib stream of a few kB can expand to gigabytes), and keeps the crate's own
//! diagnostics (it prints unsupported element types to standard output and zlib errors to
//! standard error) out of the command's output.

use std::io::Read;

/// Data element type of an array.
const MI_MATRIX: u32 = 14;
/// Data element type of a zlib-compressed element.
const MI_COMPRESSED: u32 = 15;

/// The most bytes the arrays of one file may take once inflated (1 GiB: 1.3·10⁸ float64
/// samples, more than the longest recording `simulate` writes).
pub const MAX_INFLATED_BYTES: u64 = 1 << 30;

/// The file with every array element uncompressed and every other element dropped, or why
/// it cannot be read.
pub fn uncompressed_arrays(bytes: &[u8]) -> Result<Vec<u8>, String> {
    uncompressed_arrays_within(bytes, MAX_INFLATED_BYTES)
}

fn uncompressed_arrays_within(bytes: &[u8], limit: u64) -> Result<Vec<u8>, String> {
    let little = match bytes.get(126..128) {
        Some(b"IM") => true,
        Some(b"MI") => false,
        _ => return Err("no endianness indicator in the .mat header".into()),
    };
    let word = |b: &[u8]| {
        let a = [b[0], b[1], b[2], b[3]];
        if little {
            u32::from_le_bytes(a)
        } else {
            u32::from_be_bytes(a)
        }
    };
    let mut out = bytes[..128].to_vec();
    let mut budget = limit;
    let mut at = 128usize;
    while at < bytes.len() {
        let Some(tag) = bytes.get(at..at + 8) else {
            return Err(format!(
                "truncated after byte {at} (an incomplete element tag)"
            ));
        };
        let (kind, size) = (word(&tag[..4]), word(&tag[4..]) as usize);
        let start = at + 8;
        let Some(data) = start
            .checked_add(size)
            .and_then(|end| bytes.get(start..end))
        else {
            return Err(format!(
                "truncated: an element at byte {at} declares {size} bytes, {} remain",
                bytes.len() - start.min(bytes.len())
            ));
        };
        match kind {
            MI_MATRIX => {
                out.extend_from_slice(tag);
                out.extend_from_slice(data);
                pad(&mut out);
                // Uncompressed elements are padded to 8 bytes.
                at = start + size.div_ceil(8) * 8;
            }
            MI_COMPRESSED => {
                let mut inflated = Vec::new();
                libflate::zlib::Decoder::new(data)
                    .map_err(|e| format!("a compressed variable is corrupt ({e})"))?
                    .take(budget + 1)
                    .read_to_end(&mut inflated)
                    .map_err(|e| format!("a compressed variable is corrupt ({e})"))?;
                if inflated.len() as u64 > budget {
                    return Err(format!(
                        "its variables inflate to more than {} MiB",
                        limit >> 20
                    ));
                }
                budget -= inflated.len() as u64;
                // The inflated stream is one data element of its own.
                if inflated.len() >= 8 && word(&inflated[..4]) == MI_MATRIX {
                    let inner = word(&inflated[4..8]) as usize;
                    if inner > inflated.len() - 8 {
                        return Err(format!(
                            "a compressed variable declares {inner} bytes and holds {}",
                            inflated.len() - 8
                        ));
                    }
                    out.extend_from_slice(&inflated[..8 + inner]);
                    pad(&mut out);
                }
                // Compressed elements are not padded.
                at = start + size;
            }
            _ => at = start + size.div_ceil(8) * 8,
        }
    }
    Ok(out)
}

fn pad(out: &mut Vec<u8>) {
    while out.len() % 8 != 0 {
        out.push(0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn header() -> Vec<u8> {
        let mut h = b"MATLAB 5.0 MAT-file, test".to_vec();
        h.resize(124, b' ');
        h.extend_from_slice(&[0x00, 0x01]);
        h.extend_from_slice(b"IM");
        h
    }

    fn element(kind: u32, data: &[u8]) -> Vec<u8> {
        let mut e = kind.to_le_bytes().to_vec();
        e.extend_from_slice(&(data.len() as u32).to_le_bytes());
        e.extend_from_slice(data);
        e
    }

    #[test]
    fn an_inflating_element_beyond_the_limit_is_refused() {
        // 4 MiB of zeros compress to a few kB.
        let mut z = libflate::zlib::Encoder::new(Vec::new()).unwrap();
        let mut inner = element(MI_MATRIX, &[]);
        inner[4..8].copy_from_slice(&(4u32 << 20).to_le_bytes());
        z.write_all(&inner).unwrap();
        z.write_all(&vec![0u8; 4 << 20]).unwrap();
        let compressed = z.finish().into_result().unwrap();
        assert!(compressed.len() < 64 << 10);
        let mut file = header();
        file.extend(element(MI_COMPRESSED, &compressed));
        let e = uncompressed_arrays_within(&file, 1 << 20).unwrap_err();
        assert!(e.contains("inflate to more than 1 MiB"), "{e}");
        // Within the limit it is inflated.
        let ok = uncompressed_arrays_within(&file, 8 << 20).unwrap();
        assert_eq!(ok.len(), 128 + 8 + (4 << 20));
    }

    #[test]
    fn other_elements_are_dropped_and_truncation_is_named() {
        let mut file = header();
        file.extend(element(5, &[1, 2, 3, 4])); // miINT32 at the top level
        file.extend([0; 4]); // its padding
        let out = uncompressed_arrays(&file).unwrap();
        assert_eq!(out.len(), 128);
        let mut cut = header();
        cut.extend(element(MI_MATRIX, &[0; 16]));
        cut.truncate(cut.len() - 4);
        let e = uncompressed_arrays(&cut).unwrap_err();
        assert!(e.contains("declares 16 bytes, 12 remain"), "{e}");
        let e = uncompressed_arrays(&[0u8; 130]).unwrap_err();
        assert!(e.contains("endianness"), "{e}");
        let e = uncompressed_arrays(&header()[..127]).unwrap_err();
        assert!(e.contains("endianness"), "{e}");
    }
}

//! The top-level container of a MATLAB v5/v7 .mat file, read before the `matfile` crate
//! parses it: a 128-byte header, then data elements (an 8-byte tag — type and size — and
//! the data, padded to 8 bytes). Compressed elements (type 15, zlib) are inflated here with
//! a size limit, elements other than arrays (type 14) are dropped, and the result — every
//! array uncompressed — goes to `matfile`. That keeps a small file from inflating without
//! bound (a zlib stream of a few kB can expand to gigabytes), and keeps the crate's own
//! diagnostics (it prints unsupported element types to standard output and zlib errors to
//! standard error) out of the command's output.
//!
//! Structures, which `matfile` does not read, are flattened here: every numeric field
//! becomes a top-level array named by its path, `bearing.gs` (the MFPT data set's layout:
//! a struct `bearing` with the signal `gs`, the sampling rate `sr` and the shaft rate
//! `rate`), `rec.Y(7).Data` for an element of a struct array (1-based, MATLAB's linear
//! index), nested structs to [`MAX_STRUCT_DEPTH`] levels. Cell arrays, text and the other
//! classes inside a struct are left out.

use std::io::Read;

/// Data element type of an array.
const MI_MATRIX: u32 = 14;
/// Data element type of a zlib-compressed element.
const MI_COMPRESSED: u32 = 15;
/// Data element types of an array's subelements: name (int8), dimensions (int32), flags
/// (uint32).
const MI_INT8: u32 = 1;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
/// Array classes of a structure and of text (the low byte of the array flags).
const MX_STRUCT: u32 = 2;
const MX_CHAR: u32 = 4;
/// Array classes of numeric arrays: double, single, int8 … uint64.
const MX_NUMERIC: std::ops::RangeInclusive<u32> = 6..=15;

/// Struct elements' `Name` texts: (the element's path, its text).
pub type Labels = Vec<(String, String)>;

/// The deepest struct nesting flattened (deeper fields are left out).
pub const MAX_STRUCT_DEPTH: usize = 8;

/// The most bytes the arrays of one file may take once inflated (1 GiB: 1.3·10⁸ float64
/// samples, more than the longest recording `simulate` writes).
pub const MAX_INFLATED_BYTES: u64 = 1 << 30;

/// The file with every array element uncompressed (structs flattened) and every other
/// element dropped, and the text of every struct's `Name` field by the struct's path
/// (`rec.Y(7)` → `vibration_1`: how the Paderborn files name their channels, so that a list
/// of variables can say which is which); or why the file cannot be read.
pub fn uncompressed_arrays_and_names(bytes: &[u8]) -> Result<(Vec<u8>, Labels), String> {
    let mut names = Vec::new();
    let out = uncompressed_arrays_within(bytes, MAX_INFLATED_BYTES, &mut names)?;
    Ok((out, names))
}

/// The file's byte order, read from its header's endianness indicator.
#[derive(Debug, Clone, Copy)]
struct ByteOrder {
    little: bool,
}

impl ByteOrder {
    /// The 32-bit word at the start of `b`.
    fn u32(self, b: &[u8]) -> u32 {
        let a = [b[0], b[1], b[2], b[3]];
        if self.little {
            u32::from_le_bytes(a)
        } else {
            u32::from_be_bytes(a)
        }
    }

    /// The 16-bit unit at the start of `b`.
    fn u16(self, b: &[u8]) -> u16 {
        let a = [b[0], b[1]];
        if self.little {
            u16::from_le_bytes(a)
        } else {
            u16::from_be_bytes(a)
        }
    }

    /// `v` as the file stores it.
    fn bytes(self, v: u32) -> [u8; 4] {
        if self.little {
            v.to_le_bytes()
        } else {
            v.to_be_bytes()
        }
    }
}

fn uncompressed_arrays_within(
    bytes: &[u8],
    limit: u64,
    names: &mut Labels,
) -> Result<Vec<u8>, String> {
    let order = ByteOrder {
        little: match bytes.get(126..128) {
            Some(b"IM") => true,
            Some(b"MI") => false,
            _ => return Err("no endianness indicator in the .mat header".into()),
        },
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
        let (kind, size) = (order.u32(&tag[..4]), order.u32(&tag[4..]) as usize);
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
                emit_array(data, order, &mut out, names)?;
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
                if inflated.len() >= 8 && order.u32(&inflated[..4]) == MI_MATRIX {
                    let inner = order.u32(&inflated[4..8]) as usize;
                    if inner > inflated.len() - 8 {
                        return Err(format!(
                            "a compressed variable declares {inner} bytes and holds {}",
                            inflated.len() - 8
                        ));
                    }
                    emit_array(&inflated[8..8 + inner], order, &mut out, names)?;
                }
                // Compressed elements are not padded.
                at = start + size;
            }
            _ => at = start + size.div_ceil(8) * 8,
        }
    }
    Ok(out)
}

/// Appends the array whose element data (after its tag) is `data`: as it is, or, for a
/// struct, its numeric fields as arrays of their own.
fn emit_array(
    data: &[u8],
    order: ByteOrder,
    out: &mut Vec<u8>,
    names: &mut Labels,
) -> Result<(), String> {
    match array_head(data, order) {
        Ok(head) if head.class == MX_STRUCT => {
            let name = String::from_utf8_lossy(head.name).into_owned();
            flatten_struct(data, &head, &name, 0, order, out, names)
        }
        // Any other array goes to `matfile` as it is (which reads it or says why not).
        _ => {
            push_element(out, MI_MATRIX, order, &[data]);
            Ok(())
        }
    }
}

/// The leading subelements of an array: its class, dimensions and name, and where the rest
/// of its data starts.
struct ArrayHead<'a> {
    class: u32,
    dims: Vec<usize>,
    /// Offset of the name subelement.
    name_at: usize,
    name: &'a [u8],
    /// Offset of the first subelement after the name.
    rest_at: usize,
}

fn array_head(data: &[u8], order: ByteOrder) -> Result<ArrayHead<'_>, String> {
    let malformed = || "a variable's header is malformed (truncated?)".to_string();
    let (kind, flags, at) = subelement(data, 0, order)?;
    if kind != MI_UINT32 || flags.len() < 8 {
        return Err(malformed());
    }
    let (kind, dims, name_at) = subelement(data, at, order)?;
    if kind != MI_INT32 || dims.len() % 4 != 0 {
        return Err(malformed());
    }
    let (kind, name, rest_at) = subelement(data, name_at, order)?;
    if kind != MI_INT8 {
        return Err(malformed());
    }
    Ok(ArrayHead {
        class: order.u32(&flags[..4]) & 0xff,
        dims: dims
            .chunks_exact(4)
            .map(|c| order.u32(c) as usize)
            .collect(),
        name_at,
        name,
        rest_at,
    })
}

/// One subelement at `at`: (type, data, offset of the next one). Handles the small data
/// element format (type and size in the first word's halves, up to 4 bytes of data in the
/// tag itself).
fn subelement(buf: &[u8], at: usize, order: ByteOrder) -> Result<(u32, &[u8], usize), String> {
    let truncated = || format!("a variable is truncated at byte {at} of its data");
    let tag = buf.get(at..at + 8).ok_or_else(truncated)?;
    let first = order.u32(&tag[..4]);
    if first >> 16 != 0 {
        let size = (first >> 16) as usize;
        if size > 4 {
            return Err(format!("a variable has a malformed element at byte {at}"));
        }
        return Ok((first & 0xffff, &tag[4..4 + size], at + 8));
    }
    let size = order.u32(&tag[4..]) as usize;
    let start = at + 8;
    let data = start
        .checked_add(size)
        .and_then(|end| buf.get(start..end))
        .ok_or_else(truncated)?;
    Ok((first, data, start + size.div_ceil(8) * 8))
}

/// Appends the numeric fields of the struct whose array data is `data` as top-level arrays
/// named `name.field` (`name(i).field` for element i of a struct array), and the text of a
/// `Name` field to `labels` under the element's path.
fn flatten_struct(
    data: &[u8],
    head: &ArrayHead<'_>,
    name: &str,
    depth: usize,
    order: ByteOrder,
    out: &mut Vec<u8>,
    labels: &mut Labels,
) -> Result<(), String> {
    if depth >= MAX_STRUCT_DEPTH {
        return Ok(());
    }
    let (_, length, at) = subelement(data, head.rest_at, order)?;
    let length = length.get(..4).map_or(0, |b| order.u32(b) as usize);
    let (_, names, mut at) = subelement(data, at, order)?;
    // No fields, no data (and no loop over a struct array's declared elements: every
    // element's fields are read from the data, so their number is bounded by its length).
    if length == 0 || names.is_empty() {
        return Ok(());
    }
    let fields: Vec<String> = names
        .chunks(length)
        .map(|c| {
            let end = c.iter().position(|&b| b == 0).unwrap_or(c.len());
            String::from_utf8_lossy(&c[..end]).into_owned()
        })
        .collect();
    let count = head
        .dims
        .iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d))
        .ok_or_else(|| format!("struct '{name}' declares too many elements"))?;
    for i in 0..count {
        for field in &fields {
            let (kind, value, next) = subelement(data, at, order)?;
            at = next;
            if kind != MI_MATRIX || value.is_empty() {
                continue;
            }
            let element = if count == 1 {
                name.to_string()
            } else {
                format!("{name}({})", i + 1)
            };
            let path = format!("{element}.{field}");
            let child = array_head(value, order)?;
            if child.class == MX_STRUCT {
                flatten_struct(value, &child, &path, depth + 1, order, out, labels)?;
            } else if child.class == MX_CHAR && field == "Name" {
                if let Some(text) = char_text(value, &child, order) {
                    labels.push((element, text));
                }
            } else if MX_NUMERIC.contains(&child.class) {
                // The field's array under its path's name: flags and dimensions, the new
                // name, then its data as stored.
                let mut name_element = Vec::new();
                push_element(&mut name_element, MI_INT8, order, &[path.as_bytes()]);
                push_element(
                    out,
                    MI_MATRIX,
                    order,
                    &[
                        &value[..child.name_at],
                        &name_element,
                        &value[child.rest_at..],
                    ],
                );
            }
        }
    }
    Ok(())
}

/// The text of a char array (UTF-16 or 8-bit code units), at most 64 characters; `None`
/// when its data is not text.
fn char_text(data: &[u8], head: &ArrayHead<'_>, order: ByteOrder) -> Option<String> {
    let (kind, units, _) = subelement(data, head.rest_at, order).ok()?;
    let text = match kind {
        // miUINT16, miUTF16: two bytes a unit in the file's byte order.
        4 | 17 => {
            let u: Vec<u16> = units.chunks_exact(2).map(|c| order.u16(c)).collect();
            String::from_utf16_lossy(&u)
        }
        // miINT8, miUINT8, miUTF8.
        1 | 2 | 16 => String::from_utf8_lossy(units).into_owned(),
        _ => return None,
    };
    Some(text.chars().filter(|c| !c.is_control()).take(64).collect())
}

/// Appends a data element of type `kind` whose data is the concatenation of `parts`,
/// padded to 8 bytes, in the file's byte order.
fn push_element(out: &mut Vec<u8>, kind: u32, order: ByteOrder, parts: &[&[u8]]) {
    let size: usize = parts.iter().map(|p| p.len()).sum();
    out.extend_from_slice(&order.bytes(kind));
    out.extend_from_slice(&order.bytes(size as u32));
    for p in parts {
        out.extend_from_slice(p);
    }
    pad(out);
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

    fn uncompressed_arrays(bytes: &[u8]) -> Result<Vec<u8>, String> {
        uncompressed_arrays_and_names(bytes).map(|(out, _)| out)
    }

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
        let e = uncompressed_arrays_within(&file, 1 << 20, &mut Vec::new()).unwrap_err();
        assert!(e.contains("inflate to more than 1 MiB"), "{e}");
        // Within the limit it is inflated.
        let ok = uncompressed_arrays_within(&file, 8 << 20, &mut Vec::new()).unwrap();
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

    /// A v5 file in either byte order holding struct `s` (dimensions `dims`, fields `names`)
    /// whose every element has the field arrays `fields` (each a double column).
    fn struct_file(little: bool, dims: [u32; 2], names: &[&str], fields: &[Vec<f64>]) -> Vec<u8> {
        let w = |v: u32| {
            if little {
                v.to_le_bytes()
            } else {
                v.to_be_bytes()
            }
        };
        let el = |kind: u32, data: &[u8]| {
            let mut e = w(kind).to_vec();
            e.extend_from_slice(&w(data.len() as u32));
            e.extend_from_slice(data);
            while e.len() % 8 != 0 {
                e.push(0);
            }
            e
        };
        let head = |class: u32, d: [u32; 2], name: &str| {
            let mut h = el(MI_UINT32, &[w(class), w(0)].concat());
            h.extend(el(MI_INT32, &[w(d[0]), w(d[1])].concat()));
            h.extend(el(MI_INT8, name.as_bytes()));
            h
        };
        let column = |v: &[f64]| {
            let mut a = head(6, [v.len() as u32, 1], "");
            let bytes: Vec<u8> = v
                .iter()
                .flat_map(|x| {
                    if little {
                        x.to_le_bytes()
                    } else {
                        x.to_be_bytes()
                    }
                })
                .collect();
            a.extend(el(9, &bytes)); // miDOUBLE
            el(MI_MATRIX, &a)
        };
        let mut body = head(MX_STRUCT, dims, "s");
        // The field name length as a small data element (type in the low half, size 4).
        body.extend_from_slice(&w((4 << 16) | MI_INT32));
        body.extend_from_slice(&w(8));
        let padded: Vec<u8> = names
            .iter()
            .flat_map(|n| {
                let mut b = n.as_bytes().to_vec();
                b.resize(8, 0);
                b
            })
            .collect();
        body.extend(el(MI_INT8, &padded));
        let count = if fields.is_empty() {
            0
        } else {
            u64::from(dims[0]) * u64::from(dims[1])
        };
        for _ in 0..count {
            for f in fields {
                body.extend(column(f));
            }
        }
        let mut file = b"MATLAB 5.0 MAT-file, test".to_vec();
        file.resize(124, b' ');
        if little {
            file.extend_from_slice(&[0x00, 0x01]);
            file.extend_from_slice(b"IM");
        } else {
            file.extend_from_slice(&[0x01, 0x00]);
            file.extend_from_slice(b"MI");
        }
        file.extend(el(MI_MATRIX, &body));
        file
    }

    #[test]
    fn struct_fields_become_arrays_named_by_path_in_either_byte_order() {
        for little in [true, false] {
            let file = struct_file(
                little,
                [1, 1],
                &["gs", "sr"],
                &[vec![1.0, -2.5, 3.0], vec![100.0]],
            );
            let flat = uncompressed_arrays(&file).unwrap();
            let mat = matfile::MatFile::parse(flat.as_slice()).unwrap();
            let names: Vec<&str> = mat.arrays().iter().map(|a| a.name()).collect();
            assert_eq!(names, ["s.gs", "s.sr"], "little endian: {little}");
            let gs = mat.find_by_name("s.gs").unwrap();
            assert_eq!(gs.size(), &[3, 1]);
            assert!(
                matches!(gs.data(), matfile::NumericData::Double { real, .. } if real == &[1.0, -2.5, 3.0])
            );
            // A 1 × 2 struct array: its elements by 1-based index.
            let file = struct_file(little, [1, 2], &["x"], &[vec![4.0, 5.0]]);
            let mat =
                matfile::MatFile::parse(uncompressed_arrays(&file).unwrap().as_slice()).unwrap();
            let names: Vec<&str> = mat.arrays().iter().map(|a| a.name()).collect();
            assert_eq!(names, ["s(1).x", "s(2).x"]);
        }
    }

    #[test]
    fn a_struct_that_declares_more_than_it_holds_is_refused_quickly() {
        // 2³² × 2³² elements declared, with one field and no data: truncated, at once.
        let mut file = struct_file(true, [u32::MAX, u32::MAX], &["x"], &[]);
        let e = uncompressed_arrays(&file).unwrap_err();
        assert!(e.contains("truncated"), "{e}");
        // With no fields, nothing to read.
        file = struct_file(true, [u32::MAX, u32::MAX], &[], &[]);
        assert_eq!(uncompressed_arrays(&file).unwrap().len(), 128);
    }
}

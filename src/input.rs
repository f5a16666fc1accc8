//! Reading vibration recordings: CSV (column by index or name), WAV, raw little-endian
//! f32/f64, and MATLAB v5 .mat files (variable by name, e.g. `X105_DE_time`).

use std::path::{Path, PathBuf};

mod mat_container;
pub use mat_container::MAX_INFLATED_BYTES;

use thiserror::Error;

/// A recording could not be read.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum InputError {
    /// The file cannot be opened or read.
    #[error("cannot read {path}: {message}")]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// The operating system's or decoder's message.
        message: String,
    },
    /// The format cannot be told from the extension.
    #[error(
        "cannot tell the format of {path} from its extension; pass --format csv|wav|mat|f32|f64"
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// A raw file's size is not a multiple of the sample size.
    #[error("{path} has {bytes} bytes, not a multiple of {sample_bytes}-byte samples")]
    RawSize {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: usize,
        /// Bytes per sample.
        sample_bytes: usize,
    },
    /// The CSV column does not exist.
    #[error("{path} has no column {column} (columns: {available})")]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The column asked for.
        column: String,
        /// The header (or the column count).
        available: String,
    },
    /// A CSV row has another number of fields than the header (or the first row).
    #[error("{path}, line {line}: {fields} field(s) where the first row has {expected}{hint}")]
    RaggedRow {
        /// The file.
        path: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// Fields found.
        fields: usize,
        /// Fields of the first row.
        expected: usize,
        /// What probably happened (decimal commas in a comma-separated file), or empty.
        hint: String,
    },
    /// A .mat file or variable cannot be a recording.
    #[error("{path}: {reason}")]
    MatUnsupported {
        /// The file.
        path: PathBuf,
        /// Why (a v7.3 file, no numeric array, a matrix, complex data).
        reason: String,
    },
    /// A CSV cell is not a (finite) number.
    #[error("{path}, line {row}, column {column}: '{cell}' is not a finite number")]
    BadCell {
        /// The file.
        path: PathBuf,
        /// Line number (1-based, counting the header).
        row: usize,
        /// Column.
        column: String,
        /// The text found.
        cell: String,
    },
    /// The .mat variable does not exist or is not numeric.
    #[error("{path} has no numeric variable '{variable}' (variables: {available})")]
    MissingVariable {
        /// The file.
        path: PathBuf,
        /// The name asked for.
        variable: String,
        /// The numeric variables present.
        available: String,
    },
    /// A .mat file has several numeric variables and none was named.
    #[error("{path} holds several variables ({available}); choose one with --variable")]
    AmbiguousVariable {
        /// The file.
        path: PathBuf,
        /// The numeric variables present.
        available: String,
    },
    /// The WAV channel does not exist.
    #[error("{path} has {channels} channel(s); channel {channel} does not exist")]
    MissingChannel {
        /// The file.
        path: PathBuf,
        /// Channel asked for (0-based).
        channel: usize,
        /// Channels present.
        channels: usize,
    },
    /// The file holds no samples.
    #[error("{path} holds no samples")]
    Empty {
        /// The file.
        path: PathBuf,
    },
}

/// File formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values.
    Csv,
    /// RIFF WAVE.
    Wav,
    /// MATLAB v5 .mat.
    Mat,
    /// Raw little-endian float32.
    F32,
    /// Raw little-endian float64.
    F64,
}

impl Format {
    /// Parses a format name (`csv`, `wav`, `mat`, `f32`, `f64`).
    pub fn from_name(name: &str) -> Option<Format> {
        match name.to_ascii_lowercase().as_str() {
            "csv" | "txt" => Some(Format::Csv),
            "wav" => Some(Format::Wav),
            "mat" => Some(Format::Mat),
            "f32" | "raw" => Some(Format::F32),
            "f64" => Some(Format::F64),
            _ => None,
        }
    }

    /// The format implied by a file's extension.
    ///
    /// # Errors
    ///
    /// [`InputError::UnknownFormat`] when the extension is missing or unknown.
    pub fn from_path(path: &Path) -> Result<Format, InputError> {
        path.extension()
            .and_then(|e| e.to_str())
            .and_then(Format::from_name)
            .ok_or_else(|| InputError::UnknownFormat {
                path: path.to_path_buf(),
            })
    }
}

/// Which data to take from a file.
#[derive(Debug, Clone, Default)]
pub struct Selection {
    /// CSV column (0-based index or header name); default: the last column.
    pub column: Option<String>,
    /// .mat variable; default: the only numeric variable, or the only one ending in
    /// `_DE_time`, or of several such the only one whose record stores its speed
    /// (`X099_DE_time` beside `X099RPM`).
    pub variable: Option<String>,
    /// WAV channel (0-based).
    pub channel: usize,
}

/// A recording: samples and, when the file says so, the sampling rate (WAV) and the shaft
/// speed (a CWRU-style .mat file's `X105RPM` beside `X105_DE_time`).
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Samples.
    pub samples: Vec<f64>,
    /// Sampling rate stored in the file (Hz), if any.
    pub sampling_hz: Option<f64>,
    /// Shaft speed stored in the file for these samples, if any.
    pub stored_speed: Option<StoredSpeed>,
    /// The samples' unit where the file's conventions tell it: `g` for a CWRU-style
    /// variable (`X105_DE_time`, `_FE_time`, `_BA_time`) and MFPT's `gs`, `m/s²` for a
    /// recording `machdiag simulate` wrote (its `FILE.json` beside it); else `None`.
    pub unit: Option<&'static str>,
}

/// A shaft speed a file stores beside its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredSpeed {
    /// The variable that holds it (`X105RPM`).
    pub variable: String,
    /// The speed (rpm).
    pub rpm: f64,
}

fn unreadable(path: &Path, e: impl std::fmt::Display) -> InputError {
    InputError::Unreadable {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Reads a recording.
///
/// # Errors
///
/// An [`InputError`] naming the file and what is wrong with it.
pub fn read(path: &Path, format: Format, selection: &Selection) -> Result<Recording, InputError> {
    let bytes = std::fs::read(path).map_err(|e| unreadable(path, e))?;
    let mut recording = read_bytes(&bytes, path, format, selection)?;
    if recording.unit.is_none() && simulated(path) {
        recording.unit = Some("m/s²");
    }
    Ok(recording)
}

/// The largest description read beside a recording (bytes); `machdiag simulate`'s is a
/// few kilobytes.
const MAX_DESCRIPTION_BYTES: u64 = 1 << 20;

/// Whether `path` is a recording `machdiag simulate` wrote: a CSV or WAV file with the
/// simulation's description (`machdiag.simulation/1`) beside it as `FILE.json`, whose
/// columns are in m/s². Only a regular file of a description's size is read: the user did
/// not name it, and a FIFO or device of that name would block the read, a large file is
/// no description.
fn simulated(path: &Path) -> bool {
    let side = path.with_extension("json");
    let Ok(meta) = std::fs::metadata(&side) else {
        return false;
    };
    if !meta.is_file() || meta.len() > MAX_DESCRIPTION_BYTES {
        return false;
    }
    let Ok(text) = std::fs::read_to_string(&side) else {
        return false;
    };
    serde_json::from_str::<serde_json::Value>(&text).is_ok_and(|v| {
        v["schema"] == "machdiag.simulation/1"
            && v["recording"]["units"]
                .as_str()
                .is_some_and(|u| u.contains("m/s^2"))
    })
}

/// The unit of a .mat variable whose data set's convention is known: the CWRU bearing data
/// (`X105_DE_time`, `X105_FE_time`, `X105_BA_time`) and the MFPT data (`bearing.gs`) are
/// accelerations in g.
fn mat_unit(name: &str) -> Option<&'static str> {
    let cwru = name
        .strip_prefix('X')
        .and_then(|rest| rest.split_once('_'))
        .is_some_and(|(number, channel)| {
            !number.is_empty()
                && number.bytes().all(|b| b.is_ascii_digit())
                && matches!(channel, "DE_time" | "FE_time" | "BA_time")
        });
    let mfpt = name == "gs" || name.ends_with(".gs");
    (cwru || mfpt).then_some("g")
}

/// Reads a recording from the bytes of a file (`path` names it in errors only).
///
/// # Errors
///
/// As [`read`], but never [`InputError::Unreadable`] for the file system.
pub fn read_bytes(
    bytes: &[u8],
    path: &Path,
    format: Format,
    selection: &Selection,
) -> Result<Recording, InputError> {
    let recording = match format {
        Format::F32 => raw(bytes, path, 4)?,
        Format::F64 => raw(bytes, path, 8)?,
        Format::Csv => csv_column(&text(bytes, path)?, path, selection.column.as_deref())?,
        Format::Wav => wav(bytes, path, selection.channel)?,
        Format::Mat => mat(bytes, path, selection.variable.as_deref())?,
    };
    if recording.samples.is_empty() {
        return Err(InputError::Empty {
            path: path.to_path_buf(),
        });
    }
    Ok(recording)
}

fn raw(bytes: &[u8], path: &Path, sample_bytes: usize) -> Result<Recording, InputError> {
    if bytes.len() % sample_bytes != 0 {
        return Err(InputError::RawSize {
            path: path.to_path_buf(),
            bytes: bytes.len(),
            sample_bytes,
        });
    }
    let samples = if sample_bytes == 4 {
        bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64)
            .collect()
    } else {
        bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect()
    };
    Ok(Recording {
        samples,
        sampling_hz: None,
        stored_speed: None,
        unit: None,
    })
}

/// The text of a CSV file: UTF-8 (a byte-order mark dropped), UTF-16 with its byte-order
/// mark (what spreadsheets save as "Unicode text"), else Latin-1.
fn text(bytes: &[u8], path: &Path) -> Result<String, InputError> {
    let utf16 = |little: bool| {
        let units: Vec<u16> = bytes[2..]
            .chunks(2)
            .map(|c| match (c, little) {
                ([a, b], true) => u16::from_le_bytes([*a, *b]),
                ([a, b], false) => u16::from_be_bytes([*a, *b]),
                _ => 0xFFFD,
            })
            .collect();
        String::from_utf16(&units).map_err(|_| unreadable(path, "invalid UTF-16 text"))
    };
    match bytes {
        [0xFF, 0xFE, ..] => utf16(true),
        [0xFE, 0xFF, ..] => utf16(false),
        _ => {
            let bytes = bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]).unwrap_or(bytes);
            // Not UTF-8: a Latin-1 (ISO 8859-1) export, where the only bytes above 0x7F are
            // in names and units ("m/s²"); each byte is its own code point.
            Ok(std::str::from_utf8(bytes)
                .map(str::to_string)
                .unwrap_or_else(|_| bytes.iter().map(|&b| char::from(b)).collect()))
        }
    }
}

/// The column separator of a CSV text: `;` or a tab when every one of the first lines has
/// one (the separator of locales with decimal commas), else `,` when any has one, else
/// runs of white space (`None`).
fn sniff_delimiter(text: &str) -> Option<u8> {
    let lines: Vec<&str> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .take(20)
        .collect();
    for d in [';', '\t'] {
        if !lines.is_empty() && lines.iter().all(|l| l.contains(d)) {
            return Some(d as u8);
        }
    }
    if lines.iter().any(|l| l.contains(','))
        || lines
            .iter()
            .all(|l| !l.trim().contains(char::is_whitespace))
    {
        Some(b',')
    } else {
        None
    }
}

/// A cell as a number: `1.5`, `-2e-3`, or with a decimal comma (`-0,083`) where the
/// separator is not a comma.
fn parse_cell(cell: &str, decimal_comma: bool) -> Option<f64> {
    cell.parse::<f64>().ok().or_else(|| {
        (decimal_comma && cell.matches(',').count() == 1 && !cell.contains('.'))
            .then(|| cell.replace(',', ".").parse::<f64>().ok())
            .flatten()
    })
}

/// The rows of a CSV text (line number, fields), empty lines left out.
fn csv_rows(
    path: &Path,
    text: &str,
    delimiter: Option<u8>,
) -> Result<Vec<(usize, Vec<String>)>, InputError> {
    let mut out = Vec::new();
    match delimiter {
        Some(d) => {
            let mut reader = csv::ReaderBuilder::new()
                .has_headers(false)
                .flexible(true)
                .delimiter(d)
                .trim(csv::Trim::All)
                .from_reader(text.as_bytes());
            for record in reader.records() {
                let record = record.map_err(|e| unreadable(path, e))?;
                if record.iter().all(|c| c.is_empty()) {
                    continue;
                }
                let line = record
                    .position()
                    .map_or(out.len() + 1, |p| p.line() as usize);
                out.push((line, record.iter().map(str::to_string).collect()));
            }
        }
        None => {
            for (k, l) in text.lines().enumerate() {
                let fields: Vec<String> = l.split_whitespace().map(str::to_string).collect();
                if !fields.is_empty() {
                    out.push((k + 1, fields));
                }
            }
        }
    }
    Ok(out)
}

/// The column of a CSV text (`text` has dropped its byte-order mark).
fn csv_column(text: &str, path: &Path, column: Option<&str>) -> Result<Recording, InputError> {
    let delimiter = sniff_delimiter(text);
    let decimal_comma = delimiter != Some(b',');
    let rows = csv_rows(path, text, delimiter)?;
    let Some((_, first)) = rows.first() else {
        return Err(InputError::Empty {
            path: path.to_path_buf(),
        });
    };
    // A first row with any non-numeric cell is a header.
    let is_header = first.iter().any(|c| parse_cell(c, decimal_comma).is_none());
    let names: Vec<String> = if is_header {
        first.clone()
    } else {
        (0..first.len()).map(|i| i.to_string()).collect()
    };
    let available = if is_header {
        names.join(", ")
    } else {
        format!("0..{}", names.len().saturating_sub(1))
    };
    let index = match column {
        None => names.len().saturating_sub(1),
        Some(c) => match c.parse::<usize>() {
            Ok(i) if i < names.len() => i,
            _ => names
                .iter()
                .position(|n| n == c)
                .ok_or_else(|| InputError::MissingColumn {
                    path: path.to_path_buf(),
                    column: c.to_string(),
                    available: available.clone(),
                })?,
        },
    };
    let column_name = names.get(index).cloned().unwrap_or_default();
    let expected = first.len();
    let mut samples = Vec::with_capacity(rows.len());
    for (line, fields) in rows.iter().skip(usize::from(is_header)) {
        if fields.len() != expected {
            let hint = if delimiter == Some(b',') && fields.len() > expected {
                " - decimal commas in a comma-separated file? Use '.' for decimals or ';' between columns".to_string()
            } else {
                String::new()
            };
            return Err(InputError::RaggedRow {
                path: path.to_path_buf(),
                line: *line,
                fields: fields.len(),
                expected,
                hint,
            });
        }
        let cell = &fields[index];
        match parse_cell(cell, decimal_comma) {
            Some(v) if v.is_finite() => samples.push(v),
            _ => {
                return Err(InputError::BadCell {
                    path: path.to_path_buf(),
                    row: *line,
                    column: column_name.clone(),
                    cell: cell.clone(),
                })
            }
        }
    }
    Ok(Recording {
        samples,
        sampling_hz: None,
        stored_speed: None,
        unit: None,
    })
}

fn wav(bytes: &[u8], path: &Path, channel: usize) -> Result<Recording, InputError> {
    let mut reader = hound::WavReader::new(bytes).map_err(|e| unreadable(path, e))?;
    let spec = reader.spec();
    let channels = spec.channels as usize;
    if channel >= channels {
        return Err(InputError::MissingChannel {
            path: path.to_path_buf(),
            channel,
            channels,
        });
    }
    let all: Vec<f64> = match spec.sample_format {
        hound::SampleFormat::Float => reader
            .samples::<f32>()
            .map(|s| s.map(|v| v as f64))
            .collect::<Result<_, _>>()
            .map_err(|e| unreadable(path, e))?,
        hound::SampleFormat::Int => {
            let scale = 0.5f64.powi(i32::from(spec.bits_per_sample) - 1);
            reader
                .samples::<i32>()
                .map(|s| s.map(|v| v as f64 * scale))
                .collect::<Result<_, _>>()
                .map_err(|e| unreadable(path, e))?
        }
    };
    Ok(Recording {
        samples: all.into_iter().skip(channel).step_by(channels).collect(),
        sampling_hz: Some(spec.sample_rate as f64),
        stored_speed: None,
        unit: None,
    })
}

fn mat(bytes: &[u8], path: &Path, variable: Option<&str>) -> Result<Recording, InputError> {
    let unsupported = |reason: String| InputError::MatUnsupported {
        path: path.to_path_buf(),
        reason,
    };
    let header = String::from_utf8_lossy(&bytes[..bytes.len().min(116)]);
    if header.starts_with("MATLAB 7.3") {
        return Err(unsupported(
            "a MATLAB v7.3 (HDF5) file; save it with save(..., '-v7') or export CSV".into(),
        ));
    }
    if bytes.len() < 128 || !header.starts_with("MATLAB") {
        return Err(unsupported(format!(
            "not a MATLAB v5/v7 .mat file ({} bytes, no 'MATLAB 5.0 MAT-file' header)",
            bytes.len()
        )));
    }
    let (arrays, labels) =
        mat_container::uncompressed_arrays_and_names(bytes).map_err(unsupported)?;
    let mat = matfile::MatFile::parse(arrays.as_slice())
        .map_err(|e| unsupported(format!("not a readable .mat file (truncated?): {e}")))?;
    if mat.arrays().is_empty() {
        return Err(unsupported(
            "holds no numeric array (truncated, or only cell arrays or text, which are not \
             read: save the signal as a numeric variable or a struct's numeric field)"
                .into(),
        ));
    }
    // Each variable, with the `Name` its struct element gives it (a Paderborn file's
    // `rec.Y(7).Data (vibration_1)`).
    let names: Vec<String> = mat
        .arrays()
        .iter()
        .map(|a| {
            let element = a.name().rsplit_once('.').map_or("", |(e, _)| e);
            match labels.iter().find(|(path, _)| path == element) {
                Some((_, label)) => format!("{} ({label})", a.name()),
                None => a.name().to_string(),
            }
        })
        .collect();
    let available = names.join(", ");
    let array = match variable {
        Some(v) => mat
            .find_by_name(v)
            .ok_or_else(|| InputError::MissingVariable {
                path: path.to_path_buf(),
                variable: v.to_string(),
                available: available.clone(),
            })?,
        None => {
            let de: Vec<_> = mat
                .arrays()
                .iter()
                .filter(|a| a.name().ends_with("_DE_time"))
                .collect();
            // Several drive-end records (some CWRU files carry a neighbour's too): the one
            // whose record also has its speed stored (X099_DE_time beside X099RPM).
            let with_speed: Vec<_> = de
                .iter()
                .copied()
                .filter(|a| stored_speed(&mat, a.name()).is_some())
                .collect();
            // Else the only vector: the others are scalars that describe it (`fs`, a
            // speed; MFPT's `bearing.sr`, `bearing.rate`, `bearing.load`).
            let vectors: Vec<_> = mat
                .arrays()
                .iter()
                .filter(|a| a.size().iter().product::<usize>() > 1)
                .collect();
            match (
                mat.arrays().len(),
                de.as_slice(),
                with_speed.as_slice(),
                vectors.as_slice(),
            ) {
                (1, _, _, _) => &mat.arrays()[0],
                (_, [a], _, _) | (_, _, [a], _) => a,
                (_, [], [], [a]) => a,
                _ => {
                    return Err(InputError::AmbiguousVariable {
                        path: path.to_path_buf(),
                        available,
                    })
                }
            }
        }
    };
    let dims = array.size();
    if dims.iter().filter(|&&d| d > 1).count() > 1 {
        let shape: Vec<String> = dims.iter().map(usize::to_string).collect();
        return Err(unsupported(format!(
            "variable '{}' is a {} array; a recording is one vector (save one channel)",
            array.name(),
            shape.join(" × ")
        )));
    }
    use matfile::NumericData as N;
    let complex = match array.data() {
        N::Double { imag, .. } => imag.is_some(),
        N::Single { imag, .. } => imag.is_some(),
        _ => false,
    };
    if complex {
        return Err(unsupported(format!(
            "variable '{}' is complex; a recording is real",
            array.name()
        )));
    }
    let samples = real_values(array.data());
    Ok(Recording {
        samples,
        sampling_hz: sibling_scalar(&mat, array.name(), SAMPLING_RATE_NAMES).map(|(_, v)| v),
        stored_speed: stored_speed(&mat, array.name()),
        unit: mat_unit(array.name()),
    })
}

/// Names under which a file stores its sampling rate (Hz) beside the samples, in the same
/// struct or at the top level: `fs` as MATLAB users save it, `sr` as the MFPT data set.
const SAMPLING_RATE_NAMES: &[&str] = &["fs", "Fs", "FS", "sr", "sample_rate", "sampling_rate"];

/// A positive finite scalar stored beside variable `name` (in the same struct, or at the top
/// level for a top-level variable) under one of `names`: (its full name, its value).
fn sibling_scalar(mat: &matfile::MatFile, name: &str, names: &[&str]) -> Option<(String, f64)> {
    let parent = name.rfind('.').map(|i| &name[..=i]).unwrap_or("");
    names.iter().find_map(|n| {
        let full = format!("{parent}{n}");
        scalar(mat, &full).map(|v| (full, v))
    })
}

/// The value of variable `name` when it is a positive finite scalar of any numeric class.
fn scalar(mat: &matfile::MatFile, name: &str) -> Option<f64> {
    let array = mat.find_by_name(name)?;
    // A scalar (checked before converting: a long variable of that name is no scalar).
    if array.size().iter().product::<usize>() != 1 {
        return None;
    }
    let &[v] = real_values(array.data()).as_slice() else {
        return None;
    };
    (v.is_finite() && v > 0.0).then_some(v)
}

/// The real parts of a numeric array, as f64.
fn real_values(data: &matfile::NumericData) -> Vec<f64> {
    use matfile::NumericData as N;
    match data {
        N::Double { real, .. } => real.clone(),
        N::Single { real, .. } => real.iter().map(|&v| v as f64).collect(),
        N::Int8 { real, .. } => real.iter().map(|&v| v as f64).collect(),
        N::UInt8 { real, .. } => real.iter().map(|&v| v as f64).collect(),
        N::Int16 { real, .. } => real.iter().map(|&v| v as f64).collect(),
        N::UInt16 { real, .. } => real.iter().map(|&v| v as f64).collect(),
        N::Int32 { real, .. } => real.iter().map(|&v| v as f64).collect(),
        N::UInt32 { real, .. } => real.iter().map(|&v| v as f64).collect(),
        N::Int64 { real, .. } => real.iter().map(|&v| v as f64).collect(),
        N::UInt64 { real, .. } => real.iter().map(|&v| v as f64).collect(),
    }
}

/// The shaft speed stored for the record of variable `name`: the CWRU files' convention,
/// the record's prefix (`X105` of `X105_DE_time`) followed by `RPM`; else a sibling `rpm` or
/// `RPM` (rpm) or `rate` (Hz: the MFPT data set's `bearing.rate` beside `bearing.gs`). A
/// positive finite scalar of any numeric class.
fn stored_speed(mat: &matfile::MatFile, name: &str) -> Option<StoredSpeed> {
    let cwru = name.split_once('_').and_then(|(prefix, _)| {
        let variable = format!("{prefix}RPM");
        scalar(mat, &variable).map(|rpm| StoredSpeed { variable, rpm })
    });
    cwru.or_else(|| {
        sibling_scalar(mat, name, &["rpm", "RPM"])
            .map(|(variable, rpm)| StoredSpeed { variable, rpm })
    })
    .or_else(|| {
        sibling_scalar(mat, name, &["rate"]).map(|(variable, hz)| StoredSpeed {
            variable,
            rpm: 60.0 * hz,
        })
    })
}

/// One row of the CWRU subset's `manifest.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct CwruRecord {
    /// File stem (`cwru_de12k_ir007_0hp_105`).
    pub name: String,
    /// Sampling rate (Hz).
    pub sampling_hz: f64,
    /// Shaft speed stored in the file (rpm).
    pub rpm: f64,
    /// `normal`, `inner`, `ball` or `outer`.
    pub fault: String,
    /// Fault diameter (in).
    pub fault_size_in: f64,
    /// Motor load (hp).
    pub load_hp: u32,
    /// Whether this is the fan-end accelerometer.
    pub fan_end: bool,
}

impl CwruRecord {
    /// The verdict its label names (`normal` → healthy, `inner`, `outer`, `ball`), or
    /// `None` for a label the manifest does not define.
    pub fn expected_verdict(&self) -> Option<featureplot::Verdict> {
        use featureplot::Verdict;
        match self.fault.as_str() {
            "normal" => Some(Verdict::Healthy),
            "inner" => Some(Verdict::InnerRace),
            "outer" => Some(Verdict::OuterRace),
            "ball" => Some(Verdict::Ball),
            _ => None,
        }
    }
}

/// The CWRU data folder: `$MACHDIAG_CWRU_DIR` or `../shared/data/cwru` relative to the
/// workspace root.
pub fn cwru_dir() -> PathBuf {
    std::env::var_os("MACHDIAG_CWRU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/cwru"))
}

/// Reads the CWRU manifest.
///
/// # Errors
///
/// [`InputError`] when the folder or manifest is missing or malformed (the message names
/// the folder, so a missing data set is obvious).
pub fn cwru_manifest(dir: &Path) -> Result<Vec<CwruRecord>, InputError> {
    let path = dir.join("manifest.csv");
    let mut reader = csv::Reader::from_path(&path).map_err(|e| unreadable(&path, e))?;
    let headers = reader.headers().map_err(|e| unreadable(&path, e))?.clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let (Some(i_name), Some(i_fs), Some(i_rpm), Some(i_fault), Some(i_size), Some(i_load)) = (
        col("name"),
        col("sampling_hz"),
        col("rpm"),
        col("fault"),
        col("fault_size_in"),
        col("load_hp"),
    ) else {
        return Err(unreadable(&path, "missing manifest columns"));
    };
    let mut out = Vec::new();
    for (k, r) in reader.records().enumerate() {
        let r = r.map_err(|e| unreadable(&path, e))?;
        let num = |i: usize| -> Result<f64, InputError> {
            r.get(i)
                .unwrap_or("")
                .parse::<f64>()
                .map_err(|_| InputError::BadCell {
                    path: path.clone(),
                    row: k + 2,
                    column: headers.get(i).unwrap_or("").to_string(),
                    cell: r.get(i).unwrap_or("").to_string(),
                })
        };
        let name = r.get(i_name).unwrap_or("").to_string();
        out.push(CwruRecord {
            fan_end: name.ends_with("_fe"),
            name,
            sampling_hz: num(i_fs)?,
            rpm: num(i_rpm)?,
            fault: r.get(i_fault).unwrap_or("").to_string(),
            fault_size_in: num(i_size)?,
            load_hp: num(i_load)? as u32,
        });
    }
    Ok(out)
}

/// Reads one CWRU record's samples (raw f32, in g).
///
/// # Errors
///
/// [`InputError`] for a missing or malformed file.
pub fn cwru_samples(dir: &Path, record: &CwruRecord) -> Result<Vec<f64>, InputError> {
    Ok(read(
        &dir.join(format!("{}.f32", record.name)),
        Format::F32,
        &Selection::default(),
    )?
    .samples)
}

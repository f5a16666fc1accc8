//! What every example shares: `--out DIR` (default `target/figures`), `--quick` (a short
//! version for CI), writing the JSON of key numbers, and a printed table.

use std::path::{Path, PathBuf};

use clap::Parser;

/// Command-line options common to every example.
#[derive(Debug, Clone, Parser)]
pub struct ExampleOptions {
    /// Directory for the SVG figure and the JSON of key numbers.
    #[arg(long, default_value = "target/figures")]
    pub out: PathBuf,
    /// Run a short version (what CI runs).
    #[arg(long)]
    pub quick: bool,
    /// Examples that read recordings: analyse only the first SECONDS of each.
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Examples that simulate the bearing: the integrator (lawson-ssprk43, ssprk43,
    /// dopri5, imex; default lawson-ssprk43).
    #[arg(long)]
    pub solver: Option<String>,
    /// Examples that simulate the bearing: the mass carried with the inner ring beyond the
    /// ring, the bearing's share of the shaft and rotor (kg; default 0, Table 1's ring alone).
    #[arg(long)]
    pub shaft_mass_kg: Option<f64>,
    /// Examples that simulate the bearing: the machine structure under the housing (none,
    /// rig; default none).
    #[arg(long)]
    pub structure: Option<String>,
    /// `threshold_calibration`: the number of synthetic machines of its healthy-recording
    /// calibration check (default half its healthy records: 300, 30 with `--quick`).
    #[arg(long)]
    pub machines: Option<usize>,
}

impl ExampleOptions {
    /// Parses the process arguments and creates the output directory; exits with a
    /// one-line message and code 2 when that fails.
    pub fn from_args() -> Self {
        let options = Self::parse();
        if let Err(e) = std::fs::create_dir_all(&options.out) {
            eprintln!("error: cannot create {}: {e}", options.out.display());
            std::process::exit(2);
        }
        options
    }

    /// The integrator `--solver` names (the default when absent); exits with a one-line
    /// message and code 2 for an unknown name.
    pub fn solver(&self) -> rebearing::Solver {
        match self.solver.as_deref() {
            None => rebearing::Solver::default(),
            Some(name) => rebearing::Solver::from_name(name).unwrap_or_else(|| {
                eprintln!(
                    "error: unknown solver '{name}' ({})",
                    rebearing::Solver::names()
                );
                std::process::exit(2);
            }),
        }
    }

    /// The machine structure `--structure` names (none when absent); exits with a one-line
    /// message and code 2 for an unknown name.
    pub fn structure(&self) -> Option<rebearing::MachineStructure> {
        let name = self.structure.as_deref().unwrap_or("none");
        crate::simulation::structure_named(name).unwrap_or_else(|e| {
            eprintln!("error: {e}");
            std::process::exit(2);
        })
    }

    /// `out/name`.
    pub fn path(&self, name: &str) -> PathBuf {
        self.out.join(name)
    }

    /// Writes `panels` as the SVG `out/name` (see [`crate::plot::write_svg`]), exiting with
    /// code 2 on failure.
    pub fn write_figure(
        &self,
        name: &str,
        panels: &[crate::plot::Panel],
        columns: usize,
        panel_size: (u32, u32),
    ) -> PathBuf {
        let path = self.path(name);
        if let Err(e) = crate::plot::write_svg(&path, panels, columns, panel_size) {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
        path
    }

    /// Writes `value` as pretty JSON to `out/name`, exiting with code 2 on failure.
    pub fn write_json(&self, name: &str, value: &serde_json::Value) -> PathBuf {
        let path = self.path(name);
        write_or_exit(
            &path,
            serde_json::to_string_pretty(value).unwrap_or_default(),
        );
        path
    }
}

/// The CWRU subset's folder and manifest, for the examples that evaluate it. When it is
/// missing: a one-line message, and exit 0 for the `--quick` smoke run (a clone without the
/// data has nothing to evaluate), 2 otherwise.
pub fn cwru_subset(quick: bool) -> (PathBuf, Vec<crate::input::CwruRecord>) {
    let dir = crate::input::cwru_dir();
    match crate::input::cwru_manifest(&dir) {
        Ok(m) => (dir, m),
        Err(e) => {
            eprintln!(
                "error: the CWRU data folder {} is missing or unreadable: {e}",
                dir.display()
            );
            std::process::exit(if quick { 0 } else { 2 });
        }
    }
}

/// A record of the CWRU subset, or a one-line message and exit 2.
pub fn cwru_record_samples(dir: &Path, record: &crate::input::CwruRecord) -> Vec<f64> {
    crate::input::cwru_samples(dir, record).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    })
}

fn write_or_exit(path: &Path, text: String) {
    if let Err(e) = std::fs::write(path, text + "\n") {
        eprintln!("error: cannot write {}: {e}", path.display());
        std::process::exit(2);
    }
}

/// Prints a plain-text table with a header row.
pub fn print_table(header: &[&str], rows: &[Vec<String>]) {
    let mut widths: Vec<usize> = header.iter().map(|h| h.len()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: Vec<String>| {
        cells
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    println!("{}", line(header.iter().map(|s| s.to_string()).collect()));
    println!(
        "{}",
        widths
            .iter()
            .map(|w| "-".repeat(*w))
            .collect::<Vec<_>>()
            .join("  ")
    );
    for row in rows {
        println!("{}", line(row.clone()));
    }
}

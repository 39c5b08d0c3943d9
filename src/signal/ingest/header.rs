//! The header of a loop file: where it is, how its cells are separated, and what its column
//! names mean in stallfit's vocabulary.
//!
//! Databases name their columns in their own forms (`Angle(deg)`, `Cn`, `Time()`); this module
//! turns each into one canonical name (`alpha_deg`, `cn`, `time_s`) so that the reader finds
//! columns the same way whatever wrote the file.

/// How the cells of a data line are separated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Delimiter {
    /// Commas (CSV, with quoting).
    Comma,
    /// Semicolons (CSV as written where the comma is the decimal separator).
    Semicolon,
    /// Runs of spaces or tabs.
    Whitespace,
}

impl Delimiter {
    /// The delimiter of a data line: a semicolon if it has one (its commas are then decimal
    /// commas), else a comma if it has one, else whitespace.
    pub fn of_line(line: &str) -> Self {
        if line.contains(';') {
            Delimiter::Semicolon
        } else if line.contains(',') {
            Delimiter::Comma
        } else {
            Delimiter::Whitespace
        }
    }
}

/// Whether a line is a comment (`#` or `%` first).
pub fn is_comment(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with('#') || t.starts_with('%')
}

/// Whether a line's first cell is a number (a data line, not a header).
pub fn starts_with_number(line: &str) -> bool {
    let first = line
        .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
        .find(|s| !s.is_empty())
        .unwrap_or("");
    first.trim_matches('"').parse::<f64>().is_ok()
}

/// Splits a header line into its names, by the delimiter of the data.
pub fn split_header(line: &str, delimiter: Delimiter) -> Vec<String> {
    let line = line.trim_start_matches(['#', '%']).trim();
    let cells: Vec<&str> = match delimiter {
        Delimiter::Comma => line.split(',').collect(),
        Delimiter::Semicolon => line.split(';').collect(),
        Delimiter::Whitespace => line.split_whitespace().collect(),
    };
    cells
        .into_iter()
        .map(|c| c.trim().trim_matches('"').to_string())
        .collect()
}

/// The canonical name of a column as a database may write it, lower case:
/// `Angle(deg)` → `alpha_deg`, `Cn` → `cn`, `Time(s)` → `time_s`, `Time()` → `time_s`
/// (seconds unless a format says otherwise), `alpha (rad)` → `alpha_rad`.
/// Names stallfit does not know are kept (lower case, trimmed).
pub fn canonical_name(raw: &str) -> String {
    let lower = raw.trim().to_ascii_lowercase();
    // `name(unit)` or `name [unit]` → name and unit.
    let (name, unit) = match lower.find(['(', '[']) {
        Some(i) if lower.ends_with(')') || lower.ends_with(']') => (
            lower[..i].trim().to_string(),
            lower[i + 1..lower.len() - 1].trim().to_string(),
        ),
        _ => (lower.clone(), String::new()),
    };
    let name = name.replace([' ', '-'], "_");
    let unit = match unit.as_str() {
        "deg" | "degree" | "degrees" | "°" => "deg",
        "rad" | "radian" | "radians" => "rad",
        "s" | "sec" | "second" | "seconds" => "s",
        "" | "-" => "",
        _ => return lower,
    };
    let angle = matches!(
        name.as_str(),
        "alpha" | "angle" | "aoa" | "incidence" | "angle_of_attack"
    );
    match (name.as_str(), unit) {
        _ if angle && !unit.is_empty() => format!("alpha_{unit}"),
        ("time", "s" | "") => "time_s".into(),
        ("phase" | "cycle_angle", "deg" | "rad") => format!("{name}_{unit}"),
        (n, "") => n.to_string(),
        _ => lower,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn database_names_become_canonical() {
        for (raw, want) in [
            ("Angle(deg)", "alpha_deg"),
            ("alpha (rad)", "alpha_rad"),
            ("Cn", "cn"),
            ("Time()", "time_s"),
            ("time(s)", "time_s"),
            ("Phase[deg]", "phase_deg"),
            ("phase_deg", "phase_deg"),
            ("alpha_deg", "alpha_deg"),
            ("cycle angle (rad)", "cycle_angle_rad"),
            ("Cl(kg)", "cl(kg)"),
        ] {
            assert_eq!(canonical_name(raw), want, "{raw}");
        }
    }

    #[test]
    fn delimiters_and_data_lines() {
        assert_eq!(Delimiter::of_line("0\t9.35\t0.89"), Delimiter::Whitespace);
        assert_eq!(Delimiter::of_line("0,9.35"), Delimiter::Comma);
        assert_eq!(Delimiter::of_line("0;9,35"), Delimiter::Semicolon);
        assert!(starts_with_number("0.05\t9.5692"));
        assert!(!starts_with_number("phase_deg,cl"));
        assert!(is_comment("% Time() Angle(deg) Cn Ct Cm"));
        assert_eq!(
            split_header("% Time() Angle(deg) Cn Ct Cm", Delimiter::Whitespace),
            ["Time()", "Angle(deg)", "Cn", "Ct", "Cm"]
        );
    }
}

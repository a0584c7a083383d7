//! The paper's published numbers, compiled in from `data/table1.csv`
//! (Table 1's frequencies, with Song et al.'s FSDT and ANSYS columns) and
//! `data/paper_flutter.csv` (the critical Mach numbers the paper states
//! for its gain sets).

const TABLE1: &str = include_str!("../../../../../data/table1.csv");
const FLUTTER: &str = include_str!("../../../../../data/paper_flutter.csv");

/// The data rows of a CSV (`#` comment lines, blank lines and the header
/// skipped), cells trimmed, read by the csv crate. The files are compiled
/// in and read by a test: a row it could not read would be left out.
fn rows_of(text: &str) -> Vec<Vec<String>> {
    csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes())
        .records()
        .filter_map(|r| r.ok())
        .map(|r| r.iter().map(str::to_string).collect())
        .collect()
}

/// Table 1's published values.
pub(super) struct Table1(Vec<Vec<String>>);

impl Table1 {
    pub(super) fn load() -> Table1 {
        Table1(rows_of(TABLE1))
    }

    /// The cell of `pattern`, `source` (`paper`, `Song et al. (FSDT)`,
    /// `ANSYS`) and mode `m` as printed, `-` when the table has none.
    pub(super) fn cell(&self, pattern: &str, source: &str, m: (usize, usize)) -> String {
        self.0
            .iter()
            .find(|r| r[0] == pattern && r[1] == source && r[2] == m.0.to_string() && r[3] == m.1.to_string())
            .map(|r| r[4].clone())
            .unwrap_or_else(|| "-".into())
    }
}

/// The paper's Ma_c for the gains (Kd, Ka) as printed: `(not stated)` when
/// the paper gives the case without a number, `-` when it has no such case.
pub(super) fn flutter_mach(kd: f64, ka: f64) -> String {
    rows_of(FLUTTER)
        .iter()
        .find(|r| r.len() > 3 && r[1].parse::<f64>().ok() == Some(kd) && r[2].parse::<f64>().ok() == Some(ka))
        .map(|r| if r[3].is_empty() { "(not stated)".to_string() } else { r[3].clone() })
        .unwrap_or_else(|| "-".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compiled_in_tables_are_read_whole() {
        // Every data line of the files, counted as text (no csv reader).
        let data_lines = |t: &str| t.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()).count() - 1;
        assert_eq!(Table1::load().0.len(), data_lines(TABLE1));
        assert_eq!(rows_of(FLUTTER).len(), data_lines(FLUTTER));
        assert_eq!(Table1::load().cell("O", "paper", (3, 2)), "0.5949");
        assert_eq!(Table1::load().cell("O", "paper", (9, 9)), "-");
        assert_eq!(flutter_mach(3e5, 0.5), "4.5");
        assert_eq!(flutter_mach(1.5e5, 0.0), "(not stated)");
        assert_eq!(flutter_mach(1.0, 2.0), "-");
    }
}

//! Reading `log.csv` back into [`LogRecord`]s: the inverse of `report::csvlog` (whose numbers are written
//! in Rust's shortest round-trip form, so every value comes back as the very `f64` that was logged).

use std::path::Path;

use super::ReplayError;
use crate::report::csvlog::HEADER;
use crate::report::style::MODES;
use crate::simulation::log::{FaultSet, LogRecord};

/// The records of the `log.csv` at `path`. The header must be `surfnav run`'s, every row complete, every
/// number a number, t increasing, and q and the positions finite (the page draws them); the log has no
/// faults column, so every record's `faults` is empty. An error names the file, the line and the column.
pub fn read_log(path: &Path) -> Result<Vec<LogRecord>, ReplayError> {
    let bytes = std::fs::read(path).map_err(|error| ReplayError::Read {
        path: path.to_owned(),
        error,
    })?;
    parse(&bytes).map_err(|message| ReplayError::Log {
        path: path.to_owned(),
        message,
    })
}

fn parse(bytes: &[u8]) -> Result<Vec<LogRecord>, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(bytes);
    let header = reader
        .headers()
        .map_err(|e| format!("header: {e}"))?
        .clone();
    if header.len() != HEADER.len() || header.iter().zip(HEADER).any(|(a, b)| a != b) {
        let found = header.iter().collect::<Vec<_>>().join(",");
        let shown: String = found.chars().take(60).collect();
        return Err(format!(
            "header `{shown}…` is not surfnav's ({} columns from `t_s`, `mode`, `q1_rad`)",
            HEADER.len()
        ));
    }
    let mut records = Vec::new();
    for row in reader.records() {
        let row = row.map_err(|e| e.to_string())?;
        // The header is line 1.
        let line = row.position().map_or(0, |p| p.line());
        let record = record(&row).map_err(|message| format!("line {line}: {message}"))?;
        // t is finite (`record` checks it), so `<=` is "not after".
        if let Some(last) = records.last().map(|r: &LogRecord| r.t)
            && record.t <= last
        {
            return Err(format!(
                "line {line}: t_s = {} does not follow the previous row's {last}",
                record.t
            ));
        }
        records.push(record);
    }
    if records.is_empty() {
        return Err("no records (a header and nothing else)".to_owned());
    }
    Ok(records)
}

fn record(row: &csv::StringRecord) -> Result<LogRecord, String> {
    if row.len() != HEADER.len() {
        return Err(format!(
            "{} fields, the header has {}",
            row.len(),
            HEADER.len()
        ));
    }
    let number = |i: usize| -> Result<f64, String> {
        let text = &row[i];
        text.parse::<f64>()
            .map_err(|_| format!("{}: `{text}` is not a number", HEADER[i]))
    };
    let finite = |i: usize| -> Result<f64, String> {
        let value = number(i)?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(format!("{}: {value} is not finite", HEADER[i]))
        }
    };
    let array = |from: usize, finite_only: bool| -> Result<[f64; 6], String> {
        let mut out = [0.0; 6];
        for (k, v) in out.iter_mut().enumerate() {
            *v = if finite_only {
                finite(from + k)?
            } else {
                number(from + k)?
            };
        }
        Ok(out)
    };
    let triple = |from: usize| -> Result<[f64; 3], String> {
        Ok([finite(from)?, finite(from + 1)?, finite(from + 2)?])
    };
    let mode = MODES
        .into_iter()
        .find(|m| m.name() == &row[1])
        .ok_or_else(|| {
            format!(
                "mode: `{}` is none of approach, surface, tracking, fault",
                &row[1]
            )
        })?;
    let in_bad_region = match &row[29] {
        "0" => false,
        "1" => true,
        other => return Err(format!("{}: `{other}` is not 0 or 1", HEADER[29])),
    };
    Ok(LogRecord {
        t: finite(0)?,
        mode,
        q: array(2, true)?,
        qd: array(8, false)?,
        tau: array(14, false)?,
        faults: FaultSet::NONE,
        position: triple(20)?,
        rpy: [number(23)?, number(24)?, number(25)?],
        reference: [number(26)?, number(27)?, number(28)?],
        reference_in_bad_region: in_bad_region,
        normal_force: number(30)?,
        desired_force: number(31)?,
        lyapunov: number(32)?,
        min_clearance: number(33)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::csvlog::to_csv;
    use crate::simulation::log::LoggedMode;

    fn record(t: f64, mode: LoggedMode) -> LogRecord {
        LogRecord {
            t,
            mode,
            q: [0.1, -0.2, 0.3, 1.0 / 3.0, 0.5, -0.6],
            qd: [f64::NAN, 0.0, 1e-300, 2.0, 3.0, 4.0],
            tau: [1.0, 2.0, 3.0, 4.0, 5.0, f64::INFINITY],
            faults: FaultSet::NONE,
            position: [0.25, -0.125, std::f64::consts::PI],
            rpy: [0.0, 0.1, 0.2],
            reference: [0.3, 0.2, 0.1],
            reference_in_bad_region: mode == LoggedMode::Tracking,
            normal_force: 5.019,
            desired_force: 5.0,
            lyapunov: 1e-7,
            min_clearance: 0.00117,
        }
    }

    fn bits(r: &LogRecord) -> Vec<u64> {
        r.q.iter()
            .chain(&r.qd)
            .chain(&r.tau)
            .chain(&r.position)
            .chain(&r.rpy)
            .chain(&r.reference)
            .chain(&[r.normal_force, r.desired_force, r.lyapunov, r.min_clearance])
            .map(|v| v.to_bits())
            .collect()
    }

    #[test]
    fn what_the_report_writes_reads_back_bit_for_bit() {
        let records: Vec<_> = [
            LoggedMode::Approach,
            LoggedMode::Surface,
            LoggedMode::Tracking,
            LoggedMode::Fault,
        ]
        .into_iter()
        .enumerate()
        .map(|(i, m)| record(0.001 * i as f64, m))
        .collect();
        let back = parse(&to_csv(&records).unwrap()).unwrap();
        assert_eq!(back.len(), records.len());
        for (a, b) in records.iter().zip(&back) {
            assert_eq!(
                (a.t, a.mode, a.reference_in_bad_region),
                (b.t, b.mode, b.reference_in_bad_region)
            );
            assert_eq!(bits(a), bits(b));
        }
    }

    #[test]
    fn a_damaged_log_is_one_line_naming_the_line_and_the_column() {
        let good = String::from_utf8(
            to_csv(&[
                record(0.0, LoggedMode::Approach),
                record(0.001, LoggedMode::Approach),
            ])
            .unwrap(),
        )
        .unwrap();
        let lines: Vec<String> = good.lines().map(str::to_owned).collect();
        let damaged = |edit: &dyn Fn(&mut Vec<String>)| {
            let mut l = lines.clone();
            edit(&mut l);
            parse(l.join("\n").as_bytes()).unwrap_err()
        };
        type Edit = Box<dyn Fn(&mut Vec<String>)>;
        let cases: Vec<(Edit, &str)> = vec![
            (
                Box::new(|l| l[2] = l[2].replacen("0.3", "abc", 1)),
                "line 3: q3_rad: `abc` is not a number",
            ),
            (
                Box::new(|l| l[1] = l[1].replacen("approach", "hover", 1)),
                "line 2: mode: `hover`",
            ),
            (
                Box::new(|l| l[2] = l[2].replacen("0.1", "NaN", 1)),
                "line 3: q1_rad: NaN is not finite",
            ),
            (
                Box::new(|l| l[2] = l[2].rsplit_once(',').unwrap().0.to_owned()),
                "line 3: 33 fields",
            ),
            (Box::new(|l| l.truncate(1)), "no records"),
            (
                Box::new(|l| l[0] = l[0].replacen("t_s", "time", 1)),
                "is not surfnav's",
            ),
            (
                Box::new(|l| l.swap(1, 2)),
                "line 3: t_s = 0 does not follow",
            ),
            (Box::new(|l| l.clear()), "is not surfnav's"),
        ];
        for (edit, expected) in cases {
            let message = damaged(&*edit);
            assert!(message.contains(expected), "`{message}` lacks `{expected}`");
            assert_eq!(message.lines().count(), 1, "{message}");
        }
    }
}

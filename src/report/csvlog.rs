//! `log.csv`: every record of the run, one row each.

use crate::simulation::log::LogRecord;

/// The header: each name carries its unit (`_s`, `_rad`, `_rad_s`, `_nm`, `_m`, `_n`); `lyapunov` has
/// none (V mixes the navigation function with a kinetic-like term) and `ref_in_bad_region` is 0 or 1.
const HEADER: [&str; 34] = [
    "t_s",
    "mode",
    "q1_rad",
    "q2_rad",
    "q3_rad",
    "q4_rad",
    "q5_rad",
    "q6_rad",
    "qd1_rad_s",
    "qd2_rad_s",
    "qd3_rad_s",
    "qd4_rad_s",
    "qd5_rad_s",
    "qd6_rad_s",
    "tau1_nm",
    "tau2_nm",
    "tau3_nm",
    "tau4_nm",
    "tau5_nm",
    "tau6_nm",
    "x_m",
    "y_m",
    "z_m",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
    "ref_x_m",
    "ref_y_m",
    "ref_z_m",
    "ref_in_bad_region",
    "normal_force_n",
    "desired_force_n",
    "lyapunov",
    "min_clearance_m",
];

/// The CSV text of `records`. Numbers are written in Rust's shortest round-trip form, so parsing a
/// field gives back the very `f64` that was logged (`NaN` and `inf` included).
pub(super) fn to_csv(records: &[LogRecord]) -> Result<Vec<u8>, String> {
    let mut writer = csv::Writer::from_writer(Vec::with_capacity(records.len() * 400 + 500));
    writer.write_record(HEADER).map_err(|e| e.to_string())?;
    let mut row: Vec<String> = Vec::with_capacity(HEADER.len());
    for r in records {
        row.clear();
        row.push(r.t.to_string());
        row.push(r.mode.name().to_string());
        for value in
            r.q.iter()
                .chain(&r.qd)
                .chain(&r.tau)
                .chain(&r.position)
                .chain(&r.rpy)
                .chain(&r.reference)
        {
            row.push(value.to_string());
        }
        row.push(u8::from(r.reference_in_bad_region).to_string());
        for value in [r.normal_force, r.desired_force, r.lyapunov, r.min_clearance] {
            row.push(value.to_string());
        }
        writer.write_record(&row).map_err(|e| e.to_string())?;
    }
    writer.into_inner().map_err(|e| e.to_string())
}

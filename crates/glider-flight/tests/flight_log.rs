//! The flight-log reader on what real files hold: quoted headers, a byte-order mark, empty and
//! NaN cells, repeated and backwards time stamps, the glider's own sensor names.
use glider_flight::{ClockStep, ColumnMap, FlightLog, LogError, LogReport};

const HEADER: &str = "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,u_adcp_m_s\n";
const ROWS: &str =
    "1,0.1,-0.4,-200,1005,\n2,0.2,-0.4,-200,1005,0.3\n3,0.3,-0.4,-200,1005,\n4,0.4,-0.4,-200,1005,0.31\n";

fn read(text: &str) -> Result<(FlightLog, LogReport), LogError> {
    FlightLog::read(text.as_bytes(), "log.csv", &ColumnMap::default())
}

#[test]
fn quoted_headers_and_a_byte_order_mark_read_as_plain_ones() {
    let (plain, _) = read(&format!("{HEADER}{ROWS}")).unwrap();
    let quoted = HEADER.split(',').map(|h| format!("\"{}\"", h.trim())).collect::<Vec<_>>().join(",");
    for text in [format!("\u{feff}{HEADER}{ROWS}"), format!("{quoted}\n{ROWS}"), format!("\u{feff}{quoted}\r\n{ROWS}")]
    {
        let (log, report) = read(&text).unwrap();
        assert_eq!(log, plain);
        assert_eq!((report.rows, report.samples, report.missing_total()), (4, 4, 0));
    }
}

#[test]
fn empty_and_nan_cells_leave_the_sample_out_and_are_counted() {
    let text = format!(
        "{HEADER}{ROWS}5,,-0.4,-200,1005,\n6,0.6,NaN,-200,1005,\n7,0.7,-0.4,-200,nan,0.3\n8,0.8,-0.4,-200,1005,NaN\n9,0.9,-0.4\n"
    );
    let (log, report) = read(&text).unwrap();
    assert_eq!(log.time_s, [1.0, 2.0, 3.0, 4.0, 8.0]);
    assert_eq!(log.u_adcp_m_s.as_ref().unwrap()[4], None);
    assert_eq!((report.rows, report.samples, report.missing_total()), (9, 5, 4));
    let counts: Vec<(&str, usize)> = report.missing.iter().map(|(c, n)| (c.as_str(), *n)).collect();
    assert_eq!(
        counts,
        [("time_s", 0), ("pressure_bar", 1), ("pitch_rad", 1), ("buoyancy_change_cc", 1), ("density_kg_m3", 1)]
    );
    // Text that is not a number is still an error (a corrupt file, not a missing value).
    let e = read(&format!("{HEADER}{ROWS}5,0.5,abc,-200,1005,\n")).unwrap_err();
    assert_eq!(e.to_string(), "log.csv: line 6, column `pitch_rad`: `abc` is not a number");
    let e = read(&format!("{HEADER}1,0.1,-0.4,-200,1005,\n2,,-0.4,-200,1005,\n3,0.3,-0.4,-200,,\n")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "log.csv: 1 usable samples (need at least 3; 2 left out for empty or NaN cells, 0 for repeating a time stamp, \
         0 after the clock stepped back)"
    );
    // Reliability round 2, item 5: time going backwards said only "1 usable samples".
    let back =
        format!("{HEADER}5,0.1,-0.4,-200,1005,\n4,0.2,-0.4,-200,1005,\n3,0.3,-0.4,-200,1005,\n3,0.4,-0.4,-200,1005,\n");
    assert_eq!(
        read(&back).unwrap_err().to_string(),
        "log.csv: 1 usable samples (need at least 3; 0 left out for empty or NaN cells, 0 for repeating a time stamp, \
         3 after the clock stepped back)"
    );
}

#[test]
fn repeated_times_and_clock_steps_back_are_removed_and_reported() {
    // Line 4 repeats time 2; the clock steps back from 4 to 2.5 at line 7 (a GPS fix at the
    // surface), and samples up to time 4 (lines 7-9) overlap the earlier ones.
    let text = format!(
        "{HEADER}1,0.1,-0.4,-200,1005,\n2,0.2,-0.4,-200,1005,\n2,0.25,-0.4,-200,1005,\n3,0.3,-0.4,-200,1005,\n\
         4,0.4,-0.4,-200,1005,\n2.5,0.5,-0.4,-200,1005,\n3.5,0.6,-0.4,-200,1005,\n4,0.7,-0.4,-200,1005,\n\
         4.5,0.8,-0.4,-200,1005,\n"
    );
    let (log, report) = read(&text).unwrap();
    assert_eq!(log.time_s, [1.0, 2.0, 3.0, 4.0, 4.5]);
    assert_eq!(log.pressure_bar, [0.1, 0.2, 0.3, 0.4, 0.8]);
    assert_eq!(report.duplicate_times, 1);
    assert_eq!(report.clock_steps, [ClockStep { line: 7, before_s: 4.0, after_s: 2.5, removed: 3 }]);
    assert_eq!(report.samples, 5);
    assert!(log.observed_vertical_speed(1004.0).iter().all(|w| w.is_finite()));
}

#[test]
fn slocum_sensor_names_through_a_column_map() {
    let text = "sci_m_present_time,sci_water_pressure,m_pitch,m_ballast_pumped,rho\n\
                1,0.1,-0.4,-200,1005\n2,0.2,-0.4,-200,1005\n3,0.3,-0.4,-200,1005\n";
    let map = ColumnMap::parse(
        "time_s=sci_m_present_time,pressure_bar=sci_water_pressure,pitch_rad=m_pitch,\
         buoyancy_change_cc=m_ballast_pumped,density_kg_m3=rho",
    )
    .unwrap();
    let (log, _) = FlightLog::read(text.as_bytes(), "slocum.csv", &map).unwrap();
    assert_eq!((log.len(), log.pressure_bar[2], log.u_adcp_m_s.is_none()), (3, 0.3, true));
    // Without the map the first missing column is named as the file should have it.
    let e = FlightLog::read(text.as_bytes(), "slocum.csv", &ColumnMap::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "slocum.csv: line 1: missing column `time_s` (need time_s, pressure_bar, pitch_rad, buoyancy_change_cc, \
         density_kg_m3; u_adcp_m_s, battery_position_m optional; --columns maps other names)"
    );
    let partial = ColumnMap::parse("time_s=sci_m_present_time,pressure_bar=sci_water_press").unwrap();
    let e = FlightLog::read(text.as_bytes(), "slocum.csv", &partial).unwrap_err();
    assert!(e.to_string().starts_with("slocum.csv: line 1: missing column `sci_water_press`"), "{e}");
    for (bad, msg) in [
        (
            "depth=m_depth",
            "column mapping `depth=m_depth`: `depth` is not a log column (one of time_s, pressure_bar, pitch_rad, buoyancy_change_cc, density_kg_m3, u_adcp_m_s, battery_position_m)",
        ),
        ("time_s", "column mapping `time_s`: not name=column"),
        (
            "battery_position_m=a,battery_position_m=b",
            "column mapping `battery_position_m=b`: `battery_position_m` is mapped twice",
        ),
        ("time_s=a,time_s=b", "column mapping `time_s=b`: `time_s` is mapped twice"),
        ("time_s=a,pitch_rad=a", "column mapping `pitch_rad=a`: column `a` is mapped twice"),
    ] {
        assert_eq!(ColumnMap::parse(bad).unwrap_err().to_string(), msg);
    }
}

const BATTERY_HEADER: &str = "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,battery_position_m\n";

/// The battery column as `glider flight-log` writes it (shortest round-trip decimals) reads back
/// bit for bit, in any column order and beside the ADCP column; a log without it has `None`.
#[test]
fn the_battery_position_round_trips() {
    let battery: [f64; 6] = [0.0016093570748770803, 0.036707472612888446, -0.0254, 0.0, -0.5, 0.5];
    let mut text = String::from(BATTERY_HEADER);
    for (i, b) in battery.iter().enumerate() {
        text += &format!("{},0.{},-0.4,-200.0,1005.0,{b:?}\n", i + 1, i + 1);
    }
    let (log, report) = read(&text).unwrap();
    assert_eq!(
        log.battery_position_m.as_ref().unwrap().iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        battery.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(log.u_adcp_m_s, None);
    assert_eq!((report.rows, report.samples, report.missing_total()), (6, 6, 0));
    assert_eq!(report.missing.last().unwrap(), &("battery_position_m".to_string(), 0));
    // Another column order, an extra column and the ADCP column beside it.
    let mut shuffled = String::from(
        "battery_position_m,note,u_adcp_m_s,density_kg_m3,buoyancy_change_cc,pitch_rad,pressure_bar,time_s\n",
    );
    for (i, b) in battery.iter().enumerate() {
        shuffled += &format!("{b:?},x,,1005.0,-200.0,-0.4,0.{},{}\n", i + 1, i + 1);
    }
    let (other, _) = read(&shuffled).unwrap();
    assert_eq!(other.u_adcp_m_s, Some(vec![None; 6]));
    assert_eq!(FlightLog { u_adcp_m_s: None, ..other }, log);
    // Without the column: no battery positions, and no count for it.
    let (plain, report) = read(&format!("{HEADER}{ROWS}")).unwrap();
    assert_eq!(plain.battery_position_m, None);
    assert_eq!(report.missing.len(), 5);
}

/// An empty or NaN battery cell leaves its sample out, counted like a missing required value;
/// the samples removed for time stamps take their battery positions with them.
#[test]
fn a_sample_without_a_battery_position_is_left_out_and_counted() {
    let text = format!(
        "{BATTERY_HEADER}1,0.1,-0.4,-200,1005,0.01\n2,0.2,-0.4,-200,1005,\n3,0.3,-0.4,-200,1005,NaN\n\
         4,,-0.4,-200,1005,\n5,0.5,-0.4,-200,1005,0.02\n5,0.55,-0.4,-200,1005,0.025\n6,0.6,-0.4,-200,1005,0.03\n\
         5.5,0.7,-0.4,-200,1005,0.035\n7,0.8,-0.4,-200,1005,0.04\n"
    );
    let (log, report) = read(&text).unwrap();
    assert_eq!(log.time_s, [1.0, 5.0, 6.0, 7.0]);
    assert_eq!(log.battery_position_m, Some(vec![0.01, 0.02, 0.03, 0.04]));
    assert_eq!((report.rows, report.samples, report.missing_total(), report.duplicate_times), (9, 4, 3, 1));
    let counts: Vec<(&str, usize)> = report.missing.iter().map(|(c, n)| (c.as_str(), *n)).collect();
    assert_eq!(
        counts,
        [
            ("time_s", 0),
            ("pressure_bar", 1),
            ("pitch_rad", 0),
            ("buoyancy_change_cc", 0),
            ("density_kg_m3", 0),
            ("battery_position_m", 2)
        ]
    );
    assert_eq!(report.clock_steps, [ClockStep { line: 9, before_s: 6.0, after_s: 5.5, removed: 1 }]);
}

/// `--columns battery_position_m=<file column>` reads the battery from the file's own column,
/// and messages name that column.
#[test]
fn the_battery_column_through_a_column_map() {
    let text = "t,p,pitch,cc,rho,m_battpos_m\n1,0.1,-0.4,-200,1005,0.01\n2,0.2,-0.4,-200,1005,\n\
                3,0.3,-0.4,-200,1005,0.02\n4,0.4,-0.4,-200,1005,0.03\n";
    let map = ColumnMap::parse(
        "time_s=t,pressure_bar=p,pitch_rad=pitch,buoyancy_change_cc=cc,density_kg_m3=rho,battery_position_m=m_battpos_m",
    )
    .unwrap();
    assert_eq!(map.file_name("battery_position_m"), "m_battpos_m");
    let (log, report) = FlightLog::read(text.as_bytes(), "slocum.csv", &map).unwrap();
    assert_eq!(log.battery_position_m, Some(vec![0.01, 0.02, 0.03]));
    assert_eq!(report.missing.last().unwrap(), &("m_battpos_m".to_string(), 1));
    let bad = text.replace("0.03\n", "3.0\n");
    let e = FlightLog::read(bad.as_bytes(), "slocum.csv", &map).unwrap_err();
    assert_eq!(
        e.to_string(),
        "slocum.csv: line 5, column `m_battpos_m`: `3.0` is a battery position outside -0.5..=0.5 m"
    );
    // The canonical name is not looked for once the column is mapped to another.
    let canonical = text.replace("m_battpos_m", "battery_position_m");
    let (log, _) = FlightLog::read(canonical.as_bytes(), "slocum.csv", &map).unwrap();
    assert_eq!(log.battery_position_m, None);
}

/// Battery cells that are out of range, not finite or not numbers are errors naming the file,
/// the line and the column.
#[test]
fn bad_battery_positions_are_errors() {
    let rows = "1,0.1,-0.4,-200,1005,0.01\n2,0.2,-0.4,-200,1005,0.02\n";
    for (cell, expected) in [
        ("0.50001", "`0.50001` is a battery position outside -0.5..=0.5 m"),
        ("-0.7", "`-0.7` is a battery position outside -0.5..=0.5 m"),
        ("12.5", "`12.5` is a battery position outside -0.5..=0.5 m"),
        ("inf", "`inf` is not finite"),
        ("-Infinity", "`-Infinity` is not finite"),
        ("abc", "`abc` is not a number"),
        ("0.01 in", "`0.01 in` is not a number"),
    ] {
        let text = format!("{BATTERY_HEADER}{rows}3,0.3,-0.4,-200,1005,{cell}\n");
        let e = read(&text).unwrap_err();
        assert_eq!(e.to_string(), format!("log.csv: line 4, column `battery_position_m`: {expected}"));
        assert!(matches!(e, LogError::BadValue { line: 4, .. }), "{e:?}");
    }
}

/// Reliability round 2, item 4: values beyond what a log can hold are errors naming the line
/// and the column: a time stamp of 1e308 (it removed every later sample as a clock step), a
/// pressure of 1e308 bar (accepted), a buoyancy change of 1e308 cc ("no convergence after 200
/// iterations") and densities that are no water's.
#[test]
fn values_beyond_a_log_s_ranges_are_errors() {
    for (row, column, expected) in [
        (
            "1e308,0.3,-0.4,-200,1005,",
            "time_s",
            "`1e308` is not a time in s (|t| must be at most 1e10 s, the year 2286 in Unix time)",
        ),
        (
            "-2e10,0.3,-0.4,-200,1005,",
            "time_s",
            "`-2e10` is not a time in s (|t| must be at most 1e10 s, the year 2286 in Unix time)",
        ),
        (
            "3,1e308,-0.4,-200,1005,",
            "pressure_bar",
            "`1e308` is not a pressure in bar (must be in -1..=1100 bar; the deepest ocean is 1100 bar)",
        ),
        (
            "3,1100.5,-0.4,-200,1005,",
            "pressure_bar",
            "`1100.5` is not a pressure in bar (must be in -1..=1100 bar; the deepest ocean is 1100 bar)",
        ),
        (
            "3,-1.5,-0.4,-200,1005,",
            "pressure_bar",
            "`-1.5` is not a pressure in bar (must be in -1..=1100 bar; the deepest ocean is 1100 bar)",
        ),
        (
            "3,0.3,-0.4,1e308,1005,",
            "buoyancy_change_cc",
            "`1e308` is not a buoyancy change in cm^3 (must be in -10000..=10000 cc; pumps move a few hundred)",
        ),
        ("3,0.3,-0.4,-200,1e308,", "density_kg_m3", "`1e308` is not a water density (must be in 500..=2000 kg/m^3)"),
        ("3,0.3,-0.4,-200,1.005,", "density_kg_m3", "`1.005` is not a water density (must be in 500..=2000 kg/m^3)"),
    ] {
        let text = format!("{HEADER}1,0.1,-0.4,-200,1005,\n2,0.2,-0.4,-200,1005,\n{row}\n");
        let e = read(&text).unwrap_err();
        assert_eq!(e.to_string(), format!("log.csv: line 4, column `{column}`: {expected}"));
    }
    // The ends of the ranges are values.
    let text = format!("{HEADER}-1e10,-1,-0.4,-1e4,500,\n0,0.2,-0.4,0,1005,\n1e10,1100,-0.4,1e4,2000,\n");
    assert_eq!(read(&text).unwrap().0.len(), 3);
}

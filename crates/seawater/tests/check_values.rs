//! The GSW check values (`gsw_cv_v3_0`, TEOS-10; see tests/data/README.md): three casts, the
//! third in the Baltic Sea, each function within the check file's own computation accuracy
//! (`*_ca`).
use seawater::{UPS, rho_t_exact, sa_from_sp, sp_from_c};

/// `SP_from_C_ca`, `SA_from_SP_ca` and `rho_t_exact_ca` of the check file.
const SP_CA: f64 = 1.29719346375623e-10;
const SA_CA: f64 = 1.3001510978938313e-10;
const RHO_CA: f64 = 2.944489096989855e-10;

struct Row {
    cast: u32,
    lon: f64,
    lat: f64,
    p: f64,
    t: f64,
    c: f64,
    sp: f64,
    sa: f64,
    sa_from_sp: f64,
    rho: f64,
}

fn rows() -> Vec<Row> {
    let text = include_str!("data/gsw_check_values.csv");
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            Row {
                cast: f[0] as u32,
                lon: f[1],
                lat: f[2],
                p: f[3],
                t: f[4],
                c: f[5],
                sp: f[6],
                sa: f[7],
                sa_from_sp: f[8],
                rho: f[9],
            }
        })
        .collect()
}

#[test]
fn practical_salinity_from_conductivity() {
    let rows = rows();
    assert_eq!(rows.len(), 98);
    for r in &rows {
        let sp = sp_from_c(r.c, r.t, r.p).unwrap();
        assert!((sp - r.sp).abs() <= SP_CA, "cast {} p {}: {sp} vs {}", r.cast, r.p, r.sp);
    }
}

#[test]
fn in_situ_density_from_the_gibbs_function() {
    for r in &rows() {
        let rho = rho_t_exact(r.sa, r.t, r.p).unwrap();
        assert!((rho - r.rho).abs() <= RHO_CA, "cast {} p {}: {rho} vs {}", r.cast, r.p, r.rho);
    }
}

#[test]
fn absolute_salinity_baltic_exact_open_ocean_without_the_anomaly() {
    for r in &rows() {
        let sa = sa_from_sp(r.sp, r.lon, r.lat).unwrap();
        if r.cast == 3 {
            // 20 E, 59 N: the Baltic formula, as GSW's SA_from_SP uses there.
            assert!((sa - r.sa_from_sp).abs() <= SA_CA, "p {}: {sa} vs {}", r.p, r.sa_from_sp);
        } else {
            // Open ocean: Reference Salinity; GSW adds the atlas anomaly delta S_A, which the
            // check values put at 0.00018 .. 0.017 g/kg for these casts (not included here).
            assert_eq!(sa, UPS * r.sp);
        }
    }
}

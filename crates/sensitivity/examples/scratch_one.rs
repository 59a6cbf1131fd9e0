#![allow(missing_docs)]
use ballast_actuator::{Schedule, Stage, TwinEngines};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, Vehicle};
use sensitivity::Experiment;
fn main() {
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
    let s = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    let f0 = twin_fills(&v, &engines, &s).unwrap();
    let stages = vec![
        Stage { t_start: 0.0, fore_cmd: f0.0 - 0.3, aft_cmd: f0.1 + 0.3, max_rate: 0.004 },
        Stage { t_start: 60.0, fore_cmd: f0.0 + 0.2, aft_cmd: f0.1 - 0.2, max_rate: 0.006 },
        Stage { t_start: 110.0, fore_cmd: f0.0 - 0.1, aft_cmd: f0.1 + 0.1, max_rate: 0.003 },
        Stage { t_start: 170.0, fore_cmd: f0.0 + 0.1, aft_cmd: f0.1 + 0.1, max_rate: 0.005 },
    ];
    let sched = Schedule::new(stages, 1.0, "bench").unwrap();
    let exp = Experiment::new(v, h, engines);
    let f = exp.information(&sched, &s.twin_state(), f0, 250.0).unwrap();
    println!("{}", f.matrix[(0, 0)]);
}

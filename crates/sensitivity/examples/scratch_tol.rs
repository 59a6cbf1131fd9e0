#![allow(missing_docs)]
use ballast_actuator::{Schedule, Stage, TwinEngines};
use glider_model::integrate::{Dop853, Dopri5};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, Vehicle};
use sensitivity::{AOptimal, DesignCriterion, Experiment};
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
    let y0 = s.twin_state();
    let base = Experiment::new(v, h, engines);
    let fref =
        base.clone().with_integrator(Dopri5::new(1e-12, 1e-14).unwrap()).information(&sched, &y0, f0, 250.0).unwrap();
    let aref = AOptimal.cost(&fref).unwrap();
    for (rt, at) in [(1e-8, 1e-9), (1e-7, 1e-8), (1e-6, 1e-9), (3e-7, 3e-9)] {
        for which in 0..2 {
        let f = if which == 0 { base.clone().with_integrator(Dopri5::new(rt, at).unwrap()).information(&sched, &y0, f0, 250.0).unwrap() } else { base.clone().with_integrator(Dop853::new(rt, at).unwrap()).information(&sched, &y0, f0, 250.0).unwrap() };
        let rel_entry = (0..36).map(|k| { let (i,j)=(k/6,k%6); (f.matrix[(i,j)] - fref.matrix[(i,j)]).abs() / fref.matrix[(i,j)].abs() }).fold(0.0f64, f64::max);
        let a = AOptimal.cost(&f).unwrap();
        let t = std::time::Instant::now();
        for _ in 0..20 { if which == 0 { base.clone().with_integrator(Dopri5::new(rt, at).unwrap()).information(&sched, &y0, f0, 250.0).unwrap(); } else { base.clone().with_integrator(Dop853::new(rt, at).unwrap()).information(&sched, &y0, f0, 250.0).unwrap(); } }
        println!("{} rtol {rt:e} atol {at:e}: max entry-rel {rel_entry:.2e}  A rel {:.2e}  {:.2} ms", ["dopri5","dop853"][which], (a-aref).abs()/aref, t.elapsed().as_secs_f64()*50.0);
        }
    }
}

"""gliderflight 1.2.1 reference calibrations.
usage: gf_calibrate.py <processed|raw> <dynamic|steady> [max_CPUs]
writes /tmp/gfref/cal-<name>-<kind>[-cpu<N>].json
"""
import sys, time, json, numpy as np
sys.path.insert(0, '/tmp/gfref')
from common import *
import gliderflight, scipy

name, kind = sys.argv[1], sys.argv[2]
ncpu = int(sys.argv[3]) if len(sys.argv) > 3 else None

def make_counting(base):
    class Counting(base):
        def cost_function(self, x, *a, **k):
            t0 = time.perf_counter()
            c = base.cost_function(self, x, *a, **k)
            self.evals.append(dict(x=[float(v) for v in x], cost=float(c), secs=time.perf_counter() - t0))
            return c
    Counting.__name__ = 'Counting' + base.__name__
    return Counting
CountingDynamic = make_counting(gliderflight.DynamicCalibrate)
CountingSteady = make_counting(gliderflight.SteadyStateCalibrate)
globals()['CountingDynamicCalibrate'] = CountingDynamic   # picklable by reference
globals()['CountingSteadyStateCalibrate'] = CountingSteady
CountingDynamic.__qualname__ = 'CountingDynamicCalibrate'
CountingSteady.__qualname__ = 'CountingSteadyStateCalibrate'

d = load(name)
win = window(d)
if kind == 'dynamic':
    m = CountingDynamic(rho0=RHO0, k1=K1, k2=K2, max_CPUs=ncpu)
else:
    m = CountingSteady(rho0=RHO0)
m.evals = []
m.define(**PARAMS)
m.set_input_data(d['time'], d['pressure'], d['pitch'], d['buoyancy_change'], d['density'])
m.set_mask(~win)          # mask True = excluded from the cost (error.compress(~mask))
t0 = time.perf_counter()
res = m.calibrate('Cd0', 'mg')
wall = time.perf_counter() - t0
# re-solve at the result and evaluate the window rms
m.define(Cd0=res['Cd0'], mg=res['mg'])
r = m.solve(m.input_data)
w_mod = r.U * np.sin(m.input_data['pitch'] + r.alpha)
err = (w_mod - m.input_data['dhdt'])[win]
rms = float(np.sqrt(np.nanmean(err**2)))
out = dict(name=name, kind=kind, max_CPUs=ncpu, Cd0=float(res['Cd0']), mg=float(res['mg']),
           Cd0_repr=repr(float(res['Cd0'])), mg_repr=repr(float(res['mg'])),
           calibrate_wall_s=wall, n_cost_evals=len(m.evals), rms_window=rms,
           rms_window_wg=float(np.sqrt(np.nanmean((r.w - m.input_data['dhdt'])[win]**2))),
           n_window=int(win.sum()), n_samples=int(win.size),
           xtol=m.xtol, k1=getattr(m, 'k1', None), k2=getattr(m, 'k2', None),
           versions=dict(gliderflight=getattr(gliderflight, '__version__', '1.2.1'), numpy=np.__version__, scipy=scipy.__version__),
           evals=m.evals)
fn = f"/tmp/gfref/cal-{name}-{kind}" + (f"-cpu{ncpu}" if ncpu else "") + ".json"
json.dump(out, open(fn, 'w'), indent=1)
print({k: v for k, v in out.items() if k != 'evals'})

"""The Python pipeline users run today on a Slocum deployment, timed: dbdreader 0.6.3 reads the
files (get_CTD_sync), gsw 3.6 makes the in-situ density, gliderflight 1.2.1's
SteadyStateCalibrate fits C_d0 and m_g on all samples, then m_g dive by dive with that C_d0
(each dive's samples given alone, the fast way). Not a test dependency; run by hand:

    python deployment_pipeline.py DIR        # DIR from `cargo xtask make-deployment --out DIR`

and compare with `glider flight-fit --dbd DIR/*.[de]bd --cache-dir DIR/cache --lon 15 --lat 54
--pitch-scale 0.86 --pitch-offset -0.004 --fit cd0 --per profile --per-param mg --set ah=3.8,cd1=10.5
--initial mg=70,vg=0.0697211155,cd0=0.15 --rho0 1004`.
"""
import json
import sys
import time

import dbdreader
import gliderflight
import gsw
import numpy as np

folder = sys.argv[1]
t0 = time.perf_counter()
dbd = dbdreader.MultiDBD(pattern=f"{folder}/*.[de]bd", cacheDir=f"{folder}/cache")
t, C, T, P, pitch, vb = dbd.get_CTD_sync("m_pitch", "m_ballast_pumped")
t_read = time.perf_counter()
p_dbar = P * 10
SA = gsw.SA_from_SP(gsw.SP_from_C(C * 10, T, p_dbar), p_dbar, 15.0, 54.0)
rho = gsw.rho(SA, gsw.CT_from_t(SA, T, p_dbar), p_dbar)
pitch = 0.86 * pitch - 0.004
t_density = time.perf_counter()
window = (p_dbar >= 10) & (p_dbar <= 35)
# Dives: a new one each time the glider leaves the top 2 m after having been deeper.
shallow = p_dbar < 2
starts = [0] + [i + 1 for i in np.flatnonzero(shallow[:-1] & ~shallow[1:])]
starts = [s for k, s in enumerate(starts) if k == 0 or not shallow[starts[k - 1]:s].all()] + [len(t)]


def model(sel):
    m = gliderflight.SteadyStateCalibrate(rho0=1004)
    m.define(ah=3.8, Cd1=10.5, Cd0=0.15, mg=70.0, Vg=70.0 / 1004)
    # Pressure in bar: gliderflight 1.2.1 documents Pa, but its dh/dt takes bar (Pa gives 1e5 times the speed).
    m.set_input_data(t[sel], P[sel], pitch[sel], vb[sel], rho[sel])
    m.set_mask(~window[sel])
    return m


all_samples = np.arange(len(t))
shared = model(all_samples).calibrate("Cd0", "mg")
t_shared = time.perf_counter()
mg_dive = []
for a, b in zip(starts[:-1], starts[1:]):
    sel = np.arange(a, b)
    if window[sel].sum() < 10:
        continue
    m = model(sel)
    m.define(Cd0=shared["Cd0"])
    mg_dive.append(float(m.calibrate("mg")["mg"]))
t_end = time.perf_counter()
print(json.dumps(dict(files=len(dbd.filenames), samples=int(len(t)), dives=len(mg_dive), cd0=float(shared["Cd0"]), mg=float(shared["mg"]),
                      mg_dive_mean=float(np.mean(mg_dive)), mg_dive_sd=float(np.std(mg_dive, ddof=1)), read_s=t_read - t0,
                      density_s=t_density - t_read, shared_fit_s=t_shared - t_density, per_dive_s=t_end - t_shared,
                      total_s=t_end - t0)))

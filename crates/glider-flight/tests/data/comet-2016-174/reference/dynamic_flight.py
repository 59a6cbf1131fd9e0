"""Independent high-accuracy integration of the forced dynamic Slocum model with the logged
inputs (pitch, density, pressure, pump volume) linear between samples and the forces and the
inverse mass matrix computed from them at every time (not interpolated themselves).
scipy solve_ivp DOP853, rtol 1e-11, atol 1e-13, max_step 0.1 s, interval by interval.
Surface: u = w = 0 on every interval with an end shallower than 0.05 bar; start at rest."""
import math, sys, json, time
import numpy as np, pandas as pd
from scipy.integrate import solve_ivp

G, EPS, S, AR = 9.81, 5e-10, 0.1, 7.0
OMEGA = 43 * np.pi / 180
AW = 2 * np.pi * AR / (2 + np.sqrt(AR**2 * (1 + np.tan(OMEGA)**2) + 4))
Cd0, mg, Vg, ah, Cd1, k1, k2 = 0.15, 70.1, 70 / 1004, 3.8, 10.5, 0.2, 0.92

df = pd.read_csv(sys.argv[1], float_precision="round_trip")
t = df.time_s.values; p = df.pressure_bar.values * 1e5; pitch = df.pitch_rad.values
rho = df.density_kg_m3.values; dv = df.buoyancy_change_cc.values * 1e-6
surf = df.pressure_bar.values < 0.05
u = np.zeros(t.size); w = np.zeros(t.size)
a, b = 1 / (mg * (1 + k1)), 1 / (mg * (1 + k2))
t0c = time.time()
for i in range(t.size - 1):
    if surf[i] or surf[i + 1]:
        continue
    ta, tb = t[i], t[i + 1]
    def rhs(tt, y, i=i, ta=ta, tb=tb):
        s = (tt - ta) / (tb - ta)
        th = pitch[i] + s * (pitch[i + 1] - pitch[i]); r = rho[i] + s * (rho[i + 1] - rho[i])
        pp = p[i] + s * (p[i + 1] - p[i]); v = dv[i] + s * (dv[i + 1] - dv[i])
        B = G * (r * (Vg * (1 - EPS * pp) + v) - mg)
        uu, ww = y
        U2 = uu * uu + ww * ww
        gam = math.atan2(ww, uu); al = gam - th
        q = 0.5 * r * S * U2
        L = q * (AW + ah) * al; D = q * (Cd0 + Cd1 * al * al)
        Fx = -math.cos(gam) * D + math.sin(gam) * L
        Fz = -math.cos(gam) * L - math.sin(gam) * D + B
        sn, cs = math.sin(th), math.cos(th)
        m11 = a * cs * cs + b * sn * sn; m12 = (a - b) * cs * sn; m22 = a * sn * sn + b * cs * cs
        return [m11 * Fx + m12 * Fz, m12 * Fx + m22 * Fz]
    sol = solve_ivp(rhs, (ta, tb), [u[i], w[i]], method="DOP853", rtol=1e-11, atol=1e-13, max_step=0.1)
    u[i + 1], w[i + 1] = sol.y[0, -1], sol.y[1, -1]
pd.DataFrame({"time_s": t, "u": u, "w": w}).to_csv(sys.argv[2], index=False, float_format="%r")
print("seconds", time.time() - t0c)

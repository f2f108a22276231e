import numpy as np
from fmpy import simulate_fmu

t = np.arange(0.0, 10.0 + 1e-9, 1e-3)                    # s
alpha = 15.0 + 15.0 * np.sin(2 * np.pi * 0.5 * t)         # deg, pitch oscillation through stall
signal = np.array(list(zip(t, alpha, np.gradient(alpha, t), np.full_like(t, 30.0), np.zeros_like(t))),
                  dtype=[("time", float), ("alpha_deg", float), ("q_deg_s", float), ("airspeed_m_s", float), ("canard_deg", float)])
res = simulate_fmu("target/fmu/hialpha_aero.fmu", stop_time=10.0, step_size=1e-3, input=signal,
                   start_values={"model": 1}, output=["alpha_deg", "cl", "cd", "cm", "x_sep"])
print(f"cl from {res['cl'].min():.3f} to {res['cl'].max():.3f}; x_sep down to {res['x_sep'].min():.3f}")

"""Load the reference vehicle, plot the slats trim envelope, solve and plot an
inbound transition. Needs: pip install ./crates/py matplotlib

    python examples/slats_envelope_and_inbound.py   # writes slats_envelope.png, inbound.png
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import tailsit

vehicle = tailsit.Vehicle.reference("slats")
grid = tailsit.trim_grid(vehicle, v_step=0.5, gamma_step=2.0)
v, g = grid["airspeed_m_s"], np.radians(grid["gamma_deg"])
feasible = grid["feasible"] == 1
fig, ax = plt.subplots(figsize=(6, 7))
ax.scatter((v * np.cos(g))[feasible], (v * np.sin(g))[feasible], s=4, c=grid["theta_deg"][feasible], cmap="viridis")
env = tailsit.trim_envelope(vehicle, v_step=0.5, gamma_step=2.0)
for name, color in [("line_full_throttle", "red"), ("line_zero_thrust", "blue"), ("line_immersed_wing_stall", "black")]:
    for s in env[name]:
        (v0, g0, v1, g1) = s
        ax.plot([v0 * np.cos(np.radians(g0)), v1 * np.cos(np.radians(g1))], [v0 * np.sin(np.radians(g0)), v1 * np.sin(np.radians(g1))], color=color, lw=1.5)
ax.set_xlabel("V cos(gamma), m/s")
ax.set_ylabel("V sin(gamma), m/s")
ax.set_aspect("equal")
ax.set_title("Feasible trims with slats (colour: pitch attitude)")
fig.savefig("slats_envelope.png", dpi=120)

r = tailsit.transition(vehicle, "inbound", "flat")
print(f"inbound, flat weights: {r['status']}, t_f {r['t_f_s']:.2f} s, highest climb {r['h_m'].max():.2f} m")
fig, axs = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
axs[0].plot(r["time_s"], r["h_m"]); axs[0].set_ylabel("H, m")
axs[1].plot(r["time_s"], np.degrees(r["theta_rad"])); axs[1].set_ylabel("theta, deg")
axs[2].plot(r["time_s"], r["throttle_v"]); axs[2].set_ylabel("throttle, V"); axs[2].set_xlabel("time, s")
fig.savefig("inbound.png", dpi=120)

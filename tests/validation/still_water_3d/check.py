#!/usr/bin/python3
"""Still water in a 3D box tank (cases/still_water_3d.toml, the default scheme): averaged over the last 0.5 s,
the pressure near the floor and at mid-depth within 3% of the hydrostatic rho g (h - z), the x force on the end
wall within 3% of rho g h^2 / 2 times its width, no particle lost; the RMS fluid speed reported. Plots the
sensors against the hydrostatic values (still_water_3d.png in --out; with --images DIR also there)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

args = v.arguments(__doc__)
case, folder = v.run_case(args, "cases/still_water_3d.toml")
summary = v.mps_results.read_summary(folder)
d = v.mps_results.read_sensors(folder)
rho, g = case["fluid"]["density"], -case["fluid"]["gravity"][2]
l0 = case["particles"]["spacing"]
block = case["geometry"]["fluid"][0]
h = block["max"][2] - block["min"][2]
width = block["max"][1] - block["min"][1]
t = d["t"]
last = t >= t[-1] - 0.5 - 1e-9
c = v.Checks(f"3D still water: {summary['particles']['fluid']} fluid particles, h = {h} m, l0 = {l0} m, "
             f"dt = {case['time']['dt']} s, scheme {summary['scheme']}, averages over t = {t[-1] - 0.5:.2f}.."
             f"{t[-1]:.2f} s")
c.check("run completed", summary["status"], summary["status"] == "completed", "completed")
c.check("particles lost", summary["particles_lost"], summary["particles_lost"] == 0, "0")
sensors = {s["name"]: s for s in case["sensor"]}
expected = {}
for name in ("p_bottom", "p_mid"):
    expected[name] = rho * g * (h - sensors[name]["position"][2])
expected["wall_p"] = rho * g * (h - sensors["wall_p"]["point"][2])
expected["F_end"] = rho * g * h * h / 2 * width
for name, target in expected.items():
    mean = d[name][last].mean()
    err = (mean - target) / target
    unit = "N" if name.startswith("F") else "Pa"
    c.check(f"{name}: mean / hydrostatic", f"{mean:.1f} / {target:.1f} {unit} ({100 * err:+.1f}%)", abs(err) <= 0.03,
            "within 3%")
rms = d["rms_speed"][last].mean()
c.report("RMS fluid speed over the last 0.5 s", f"{rms:.4f} m/s ({100 * rms / (g * h) ** 0.5:.2f}% of sqrt(g h))")
c.report("largest fluid speed over the last 0.5 s", f"{d['max_speed'][last].max():.3f} m/s")
c.report("microseconds per particle-step", f"{summary['microseconds_per_particle_step']:.2f}")

plt = v.pyplot()
fig, ax = plt.subplots(1, 3, figsize=(14, 4))
for name, color in (("p_bottom", "C0"), ("p_mid", "C1"), ("wall_p", "C2")):
    ax[0].plot(t, d[name], color=color, lw=0.8, label=f"{name} (mps)")
    ax[0].axhline(expected[name], color=color, ls="--", lw=0.8, label=f"{name} hydrostatic")
ax[0].set_xlabel("t [s]"), ax[0].set_ylabel("pressure [Pa]"), ax[0].set_title("pressures"), ax[0].legend(fontsize=7)
ax[1].plot(t, d["F_end"], lw=0.8, label="F_end (mps)")
ax[1].axhline(expected["F_end"], color="k", ls="--", lw=0.8, label="rho g h^2 / 2 x width")
ax[1].set_xlabel("t [s]"), ax[1].set_ylabel("force [N]"), ax[1].set_title("end wall force"), ax[1].legend(fontsize=7)
ax[2].plot(t, d["rms_speed"], lw=0.8, label="RMS fluid speed")
ax[2].plot(t, d["max_speed"], lw=0.6, label="largest fluid speed")
ax[2].set_xlabel("t [s]"), ax[2].set_ylabel("speed [m/s]"), ax[2].set_title("fluid speed"), ax[2].legend(fontsize=7)
for a in ax:
    a.axvspan(t[-1] - 0.5, t[-1], color="0.92", zorder=0)
fig.suptitle(f"3D still water ({case['case']['name']}), {summary['scheme']}, h = {h} m, l0 = {l0} m, "
             f"dt = {case['time']['dt']} s, c_s = {case['pressure']['c_s']} m/s,\n{v.surface_condition(case)}, "
             f"gradient reference: {case['pressure'].get('gradient_reference', 'minimum')}; shaded: averaged",
             fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(folder, "still_water_3d.png"), dpi=110)
v.publish(args.images, os.path.join(folder, "still_water_3d.png"), "still_water_3d.png")
c.finish()

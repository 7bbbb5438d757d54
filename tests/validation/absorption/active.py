#!/usr/bin/python3
"""Active absorption at the piston (issue 28): the wall case (cases/wave_impact_wall.toml, P-PND-DF-HG, the wall
4.5 m from the piston) run for 20 s without and with `absorption = true` on the piston, the floor carried 0.4 m
behind it in both (the corrected paddle travels further back than the sine's 0.05 m), and two gauges added at 0.5
and 1.0 m from the piston (kd = 1.6 at the wave's k, away from the two-gauge method's singular spacings).

The piston's reflection coefficient, by Goda & Suzuki's two-gauge method with complex amplitudes referred to one
clock (validation.py two_gauge): in window A, after the wave front has passed the gauges and before the wall's
reflection reaches them ([x_2 / c_g + 2 T, (2 x_w - x_2) / c_g]), the wave running towards the wall is the paddle's
own, a_G; in window B, after the piston's reflection of the wall's would be back at the gauges
((2 x_w + x_2) / c_g + T) to the end, the wave towards the wall is a_G plus what the piston sent back of the wave
running towards it, a_P. So K_p = |a_W(B) - a_G| / |a_P(B)|: 1 for a paddle that reflects as a wall does, 0 for one
that absorbs all. Also the loads per wave at the wall (tools/python/wave_loads.py) over the clean standing wave
([6.4, 10] s, before the piston's reflection is back at the wall) and over [12, 20] s, and the number of waves at the
wall from 6.4 s whose peak force is within 10% of the clean window's mean (in a row from the first, and in all).

The absorbing run's loads over its clean waves ([12, 20] s) are reported against linear standing-wave theory and
Sainflou's, with H_i the measured amplitude towards the wall doubled.

Checks: nothing lost in either run; the paddle's own wave kept (|a_G| with absorption within 5% of the run
without); K_p with absorption at most 0.25 and at most half of the run without."""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

sys.path.insert(0, os.path.join(v.ROOT, "tools", "python"))
import wave_loads  # noqa: E402

args = v.arguments(__doc__)
root = args.out
os.makedirs(root, exist_ok=True)
with open(os.path.join(v.ROOT, "cases", "wave_impact_wall.toml")) as f:
    text = f.read()
X1, X2, WALL = 0.5, 1.0, 4.5
for name, x in (("Ga", X1), ("Gb", X2)):
    text += f'\n[[sensor]]\nname = "{name}"\ntype = "water_level"\nx = {x}\ndatum = 0.3\n'
case = os.path.join(root, "wave_impact_wall_gauges.toml")
with open(case, "w") as f:
    f.write(text)
FLOOR = "geometry.wall[0].points=[[-0.4, 0.0], [4.5, 0.0]]"
END = 20.0

c = v.Checks("active absorption at the piston: the wall case without and with it")
results = {}
for name, sets in (("reflecting", []), ("absorbing", ["geometry.wall[2].motion.absorption=true"])):
    args.out = os.path.join(root, name)
    v.run_case(args, case, [FLOOR, f"time.end={END}", "time.output_interval=1.0"] + sets)
    summary, d = v.mps_results.read_summary(args.out), v.mps_results.read_sensors(args.out)
    maker = summary["wave_makers"][0]
    period, cg, k = maker["period"], maker["group_velocity"], 2 * math.pi / maker["wavelength"]
    c.check(f"{name}: completed, nothing lost", f"{summary['status']}, {summary['particles_lost']} lost",
            summary["status"] == "completed" and summary["particles_lost"] == 0, "completed, 0 lost")
    a_start, a_end = X2 / cg + 2 * period, (2 * WALL - X2) / cg
    b_start, b_end = (2 * WALL + X2) / cg + period, min(END, summary["simulated_time"])
    ag, _, na = v.two_gauge(d["t"], d["Ga"], d["Gb"], period, X2 - X1, k, a_start, a_end)
    aw, ap, nb = v.two_gauge(d["t"], d["Ga"], d["Gb"], period, X2 - X1, k, b_start, b_end)
    kp = abs(aw - ag) / abs(ap)
    facts, _, hydrostatic, rows, _ = wave_loads.analyse(args.out)
    clean = [r for r in rows if 6.4 <= r["start"] and r["end"] <= 10.0]
    late = [r for r in rows if 12.0 <= r["start"] and r["end"] <= END]
    mean_clean = float(np.mean([r["peak_dynamic_force"] for r in clean])) if clean else float("nan")
    after = [r for r in rows if r["start"] >= 6.4]
    near = [abs(r["peak_dynamic_force"] - mean_clean) <= 0.1 * abs(mean_clean) for r in after]
    kept = next((i for i, ok in enumerate(near) if not ok), len(near))
    within = sum(near)
    results[name] = dict(ag=ag, aw=aw, ap=ap, kp=kp, d=d, rows=rows, mean_clean=mean_clean, kept=kept, within=within,
                         late=[r["peak_dynamic_force"] for r in late], period=period)
    c.report(f"{name}: the paddle's wave a_G at {X1} m over [{a_start:.1f}, {a_start + na * period:.1f}] s "
             f"({na} periods) [m]", f"{abs(ag):.4f}")
    c.report(f"{name}: over [{b_start:.1f}, {b_start + nb * period:.1f}] s ({nb} periods) towards the wall and "
             "towards the piston [m]", f"{abs(aw):.4f}, {abs(ap):.4f}: K_p = {kp:.3f}")
    lf = results[name]["late"]
    c.report(f"{name}: the peak dynamic wall force per wave [N/m], clean standing wave [6.4, 10] s and [12, 20] s",
             f"{mean_clean:.1f} ({len(clean)} waves); {np.mean(lf):.1f} +- {np.std(lf):.1f} ({len(lf)} waves)"
             if lf else f"{mean_clean:.1f}; none later")
    c.report(f"{name}: waves at the wall from 6.4 s within 10% of the clean standing wave's peak force, one after "
             "the other from the first, and in all", f"{kept}, {within} of {len(after)}")
r0, r1 = results["reflecting"], results["absorbing"]
# the loads of the absorbing run's clean waves against standing-wave theory, the incident height measured (twice
# the two-gauge amplitude of the wave running towards the wall over window B)
facts, _, hydrostatic, rows, stats = wave_loads.analyse(os.path.join(root, "absorbing"), start=12.0, end=END)
if rows:
    rho, g, h, T = facts["rho"], facts["g"], facts["depth"], facts["period"]
    H = 2 * abs(r1["aw"])
    lin_f = wave_loads.linear_standing_force(H, h, T, rho, g)
    sf = wave_loads.sainflou(H, h, T, rho, g)
    crest, trough = stats["peak_dynamic_force"]["mean"], stats["trough_dynamic_force"]["mean"]
    low = min(facts["probes"], key=lambda n: facts["probes"][n])
    z, still = facts["probes"][low] - h, rho * g * (h - facts["probes"][low])
    crest_p = stats[f"peak_{low}"]["mean"] - still
    lin_p = wave_loads.linear_standing_pressure(H, h, T, z, rho, g)
    sf_p = sf["crest"]["profile"](z) - still
    sf_crest, sf_trough = sf["crest"]["force"] - hydrostatic, sf["trough"]["force"] - hydrostatic

    def against(x, ref):
        return f"{x:.1f} against linear {ref[0]:.1f} ({100 * (x - ref[0]) / abs(ref[0]):+.0f}%), Sainflou " \
               f"{ref[1]:.1f} ({100 * (x - ref[1]) / abs(ref[1]):+.0f}%)"
    c.report(f"absorbing, [12, {END:g}] s ({len(rows)} waves), H_i = {H:.4f} m (two gauges): crest dynamic force "
             "[N/m]", against(crest, (lin_f, sf_crest)))
    c.report("absorbing: trough dynamic force [N/m]", against(trough, (-lin_f, sf_trough)))
    c.report("absorbing: force amplitude (crest - trough) / 2 [N/m]",
             against(0.5 * (crest - trough), (lin_f, 0.5 * (sf_crest - sf_trough))))
    c.report(f"absorbing: {low} crest dynamic pressure [Pa]", against(crest_p, (lin_p, sf_p)))
    c.report("absorbing: impulse per wave [N s/m], resultant height at peak [m]",
             f"{stats['impulse']['mean']:.1f} +/- {stats['impulse']['std']:.1f}, "
             f"{stats['resultant_height']['mean']:.3f}")
c.check("the paddle's own wave kept", f"{100 * (abs(r1['ag']) - abs(r0['ag'])) / abs(r0['ag']):+.1f}%",
        abs(abs(r1["ag"]) - abs(r0["ag"])) <= 0.05 * abs(r0["ag"]), "within 5%")
c.check("the piston's reflection coefficient with absorption", f"{r0['kp']:.3f} -> {r1['kp']:.3f}",
        r1["kp"] <= 0.25 and r1["kp"] <= 0.5 * r0["kp"], "at most 0.25 and half of the reflecting piston's")

plt = v.pyplot()
fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
for name, style in (("reflecting", "tab:gray"), ("absorbing", "tab:blue")):
    d = results[name]["d"]
    axes[0].plot(d["t"], d["G1"], color=style, lw=0.8, label=f"{name} piston")
    axes[1].plot(d["t"], wave_loads.lowpass(d["t"], d["Fx_wall"], 10.0), color=style, lw=0.8,
                 label=f"{name} piston")
for ax in axes:
    for t0, label in ((6.4, "the standing wave set up"), (10.0, "the piston's reflection back at the wall")):
        ax.axvline(t0, color="k", ls=":", lw=0.8)
        ax.text(t0, 1.0, " " + label, transform=ax.get_xaxis_transform(), fontsize=7, va="top")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
axes[0].set_ylabel("G1 elevation [m]")
axes[1].set_ylabel("wall force Fx, low-passed at 10 Hz [N/m]")
axes[1].set_xlabel("t [s]")
import mps_plots  # noqa: E402
fig.suptitle(f"wave_impact_wall, 20 s, {mps_plots.settings_line(v.mps_results.read_summary(os.path.join(root, 'absorbing')))}"
             f"\nactive absorption at the piston: its reflection coefficient K_p {r0['kp']:.2f} without, "
             f"{r1['kp']:.2f} with", fontsize=10)
fig.tight_layout()
path = os.path.join(root, "absorption_active.png")
fig.savefig(path, dpi=110)
v.publish(args.images, path, "absorption_active.png")
c.finish()

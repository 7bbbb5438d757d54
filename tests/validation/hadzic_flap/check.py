#!/usr/bin/python3
"""The flap of the Hadzic et al. (2005) experiment without the box (cases/hadzic_flap.toml: depth 0.40 m, flap
hinged on the floor moved by data/hadzic2005/flap_angle.csv, l0 = 0.005 m, P-PND-DF-HG, 10 s), against the
measured elevation at x = 1.16 m (data/hadzic2005/experiment.csv): the largest crest-to-trough height within 10% of
the measured one and the main crest (the highest) within 0.05 s of the measured one; the run's checks. It checks the
wave before any body is in its way. Plots both gauges against the measurements (hadzic_flap.png in --out; with
--images DIR also DIR/hadzic_flap_elevation_cs<c_s>_<free_surface.pressure>.png, the name docs/validation.md
uses)."""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402


def measured(series):
    with open(os.path.join(v.ROOT, "data", "hadzic2005", "experiment.csv")) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))][1:]
    t = np.array([float(r[1]) for r in rows if r[0] == series])
    x = np.array([float(r[2]) for r in rows if r[0] == series])
    return t, x


def largest_wave(t, eta):
    """The largest crest-to-trough height of a record, by the zero up-crossing rule of the flume checks (period 1 s
    for the smoothing and 5 mm of hysteresis), and the time of its highest sample."""
    waves = v.waves(t, eta, 1.0, 0.005)
    height = max((w[2] for w in waves), default=float("nan"))
    ok = np.isfinite(eta)
    return height, float(np.asarray(t)[ok][np.nanargmax(np.asarray(eta)[ok])])


args = v.arguments(__doc__)
case, folder = v.run_case(args, "cases/hadzic_flap.toml")
summary = v.mps_results.read_summary(folder)
d = v.mps_results.read_sensors(folder)
c = v.Checks(f"Hadzic flap without the box: l0 = {case['particles']['spacing']} m, dt = {case['time']['dt']} s, "
             f"scheme {summary['scheme']}")
v.check_run_holds(c, summary, d)
t_m, eta_m = measured("wave_gauge_x1.16")
# the simulated record over the measured one's span, on the same footing
span = (d["t"] >= t_m[0]) & (d["t"] <= t_m[-1])
h_m, crest_m = largest_wave(t_m, eta_m)
h_s, crest_s = largest_wave(d["t"][span], d["G1"][span])
err = (h_s - h_m) / h_m
c.check("x = 1.16 m: largest crest-to-trough height [m]", f"{h_s:.4f} / {h_m:.4f} ({100 * err:+.1f}%)",
        abs(err) <= 0.10, "within 10% of the measured")
c.check("x = 1.16 m: time of the main crest [s]", f"{crest_s:.3f} / {crest_m:.3f} ({crest_s - crest_m:+.3f})",
        abs(crest_s - crest_m) <= 0.05, "within 0.05 s of the measured")
t2, eta2 = measured("wave_gauge_x2.66")
span2 = (d["t"] >= t2[0]) & (d["t"] <= t2[-1])
h2_m, crest2_m = largest_wave(t2, eta2)
h2_s, crest2_s = largest_wave(d["t"][span2], d["G2"][span2])
c.report("x = 2.66 m: largest crest-to-trough height [m]",
         f"{h2_s:.4f} / {h2_m:.4f} ({100 * (h2_s - h2_m) / h2_m:+.1f}%)" if np.isfinite(h2_s) else
         f"no whole wave in the run (it ends at {d['t'][-1]:.2f} s) / {h2_m:.4f}")
c.report("x = 2.66 m: time of the main crest [s]", f"{crest2_s:.3f} / {crest2_m:.3f} ({crest2_s - crest2_m:+.3f})")

plt = v.pyplot()
fig, axes = plt.subplots(2, 1, figsize=(11, 5.5), sharex=True)
for ax, name, x, (tm, em) in ((axes[0], "G1", 1.16, (t_m, eta_m)), (axes[1], "G2", 2.66, (t2, eta2))):
    ax.plot(d["t"], d[name], lw=0.8, label=f"MPS {summary['scheme']}")
    ax.plot(tm, em, "k.", ms=3, label="measured (Hadzic et al. 2005)")
    ax.set_ylabel("elevation [m]")
    ax.set_title(f"x = {x} m", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
axes[1].set_xlabel("t [s]")
fig.suptitle(f"Hadzic tank without the box (cases/hadzic_flap.toml): wave elevation, {summary['scheme']}, "
             f"l0 = {case['particles']['spacing']} m, dt = {case['time']['dt']} s,\n"
             f"c_s = {case['pressure']['c_s']} m/s, {v.surface_condition(case)}", fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(args.out, "hadzic_flap.png"), dpi=110)
# docs/validation.md shows the case as shipped (c_s = 1 m/s, extrapolated) and with other settings beside it
# (`--set 'free_surface.pressure="zero"'`, `--set pressure.c_s=2`), each under its own name
condition = case.get("free_surface", {}).get("pressure", "zero")
v.publish(args.images, os.path.join(args.out, "hadzic_flap.png"),
          f"hadzic_flap_elevation_cs{case['pressure']['c_s']:g}_{condition}.png")
c.finish()

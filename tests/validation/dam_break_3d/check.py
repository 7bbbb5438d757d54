#!/usr/bin/python3
"""SPHERIC Test 2, the 3D dam break on a box obstacle (cases/dam_break_3d.toml, l0 = 0.02 m, P-PND-DF-HG, 6 s)
against the MARIN measurements (data/spheric_test2/measured.csv), with issue 29's targets: P1's first impact (the
time it reaches 10% of its peak) within 0.03 s of the measured 0.394 s, its means over 1.0-1.5 s and 2-4 s within
20% of the measured, the returning wave's rise at about 4.8 s within 0.2 s; H4 within 0.03 m RMS over 0-6 s, H2's
first arrival within 0.05 s of the measured and its mean over 1.0-1.5 s within 15%; nothing lost through a wall.
--quick (CI): l0 = 0.05 m to 1 s (the block clipped at the end wall, where 1.228 m is not a whole number of l0):
the run holds (completed, nothing lost, none through a wall), P1 and H2 dry before the water can reach them
(0.3 s) and wet by 1 s; the arrival times are printed beside the measured but not held to the 0.03 s and 0.05 s
of the fine run (at 11 particles over the water's depth the front is late: docs/validation.md). Plots P1, P3, H2
and H4 against the measured (dam_break_3d.png in --out; with --images DIR also there)."""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

args = v.arguments(__doc__, quick=True)
quick = ["particles.spacing=0.05", "time.dt=2.5e-3", "time.end=1.0", "geometry.fluid[0].clip_to_walls=true",
         "time.output_interval=0.1"] if args.quick else []
case, folder = v.run_case(args, "cases/dam_break_3d.toml", quick)
summary = v.mps_results.read_summary(folder)
d = v.mps_results.read_sensors(folder)
with open(os.path.join(v.ROOT, "data", "spheric_test2", "measured.csv")) as f:
    rows = list(csv.DictReader(f))
m = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
t, tm = d["t"], m["t_s"]
l0 = case["particles"]["spacing"]
c = v.Checks(f"SPHERIC Test 2 (3D dam break, obstacle): {summary['particles']['fluid']} fluid particles, l0 = {l0} m, "
             f"dt = {case['time']['dt']} s, scheme {summary['scheme']}, to {case['time']['end']} s")
c.check("run completed", summary["status"], summary["status"] == "completed", "completed")
lost = summary["checks"]["lost"]
c.check("fluid lost through a wall", lost["through_walls"], lost["through_walls"] == 0, "0")
c.report("particles lost", summary["particles_lost"])
c.report("largest fluid speed", f"{summary['checks']['fastest_fluid_particle']['speed']:.3f} m/s")


def rise(time, p, fraction=0.1, after=0.0):
    """The first time a record reaches `fraction` of its peak (after `after`)."""
    ok = time >= after
    peak = np.nanmax(p[ok])
    return float(time[ok][np.argmax(p[ok] >= fraction * peak)]), float(peak)


def first_wet(time, h, depth=0.01):
    wet = np.isfinite(h) & (h > depth)
    return float(time[np.argmax(wet)]) if wet.any() else float("nan")


def mean(time, x, a, b):
    s = (time >= a) & (time <= b)
    return float(np.nanmean(x[s]))


p1_rise, p1_peak = rise(t, d["P1"])
p1_rise_m, p1_peak_m = rise(tm, m["P1_Pa"])
h2_wet, h2_wet_m = first_wet(t, d["H2"]), first_wet(tm, m["H2_m"])
if args.quick:
    early = t <= 0.3
    c.check("P1 and H2 before 0.3 s (the water cannot be there yet)",
            f"P1 {np.nanmax(np.abs(d['P1'][early])):.0f} Pa, H2 wet: {bool(np.isfinite(d['H2'][early]).any())}",
            np.nanmax(np.abs(d["P1"][early])) == 0 and not np.isfinite(d["H2"][early]).any(), "dry")
    c.check("P1 and H2 wet by 1 s", f"P1 peak {p1_peak:.0f} Pa, H2 first wet at {h2_wet:.3f} s",
            p1_peak > 0 and np.isfinite(h2_wet), "both")
    c.report("P1 first impact (10% of its peak) / measured", f"{p1_rise:.3f} / {p1_rise_m:.3f} s ({p1_rise - p1_rise_m:+.3f})")
    c.report("H2 first arrival / measured", f"{h2_wet:.3f} / {h2_wet_m:.3f} s ({h2_wet - h2_wet_m:+.3f})")
else:
    c.check("P1 first impact (10% of its peak) / measured", f"{p1_rise:.3f} / {p1_rise_m:.3f} s ({p1_rise - p1_rise_m:+.3f})",
            abs(p1_rise - p1_rise_m) <= 0.03, "within 0.03 s")
    for a, b in ((1.0, 1.5), (2.0, 4.0)):
        s, sm = mean(t, d["P1"], a, b), mean(tm, m["P1_Pa"], a, b)
        c.check(f"P1 mean over {a}-{b} s / measured", f"{s:.0f} / {sm:.0f} Pa ({100 * (s - sm) / sm:+.1f}%)",
                abs(s - sm) <= 0.2 * abs(sm), "within 20%")
    back, _ = rise(t, d["P1"], 0.5, after=4.0)
    back_m, _ = rise(tm, m["P1_Pa"], 0.5, after=4.0)
    c.check("P1's second rise (half its peak after 4 s) / measured", f"{back:.2f} / {back_m:.2f} s",
            abs(back - back_m) <= 0.2, "within 0.2 s")
    h4 = np.interp(tm[tm <= t[-1]], t, d["H4"])
    rms = float(np.sqrt(np.nanmean((h4 - m["H4_m"][tm <= t[-1]]) ** 2)))
    c.check("H4 RMS difference over the run", f"{rms:.4f} m", rms <= 0.03, "<= 0.03 m")
    c.check("H2 first arrival / measured", f"{h2_wet:.3f} / {h2_wet_m:.3f} s ({h2_wet - h2_wet_m:+.3f})",
            abs(h2_wet - h2_wet_m) <= 0.05, "within 0.05 s")
    s, sm = mean(t, d["H2"], 1.0, 1.5), mean(tm, m["H2_m"], 1.0, 1.5)
    c.check("H2 mean over 1.0-1.5 s / measured", f"{s:.3f} / {sm:.3f} m ({100 * (s - sm) / sm:+.1f}%)",
            abs(s - sm) <= 0.15 * sm, "within 15%")
c.report("microseconds per particle-step", f"{summary['microseconds_per_particle_step']:.2f}")

plt = v.pyplot()
fig, ax = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
for a, name, col, unit in ((ax[0, 0], "P1", "P1_Pa", "Pa"), (ax[0, 1], "P3", "P3_Pa", "Pa"),
                           (ax[1, 0], "H2", "H2_m", "m"), (ax[1, 1], "H4", "H4_m", "m")):
    keep = tm <= t[-1] + 0.5
    a.plot(tm[keep], m[col][keep], color="0.5", lw=0.8, label="measured (MARIN)")
    a.plot(t, d[name], color="C0", lw=0.9, label="mps")
    a.set_ylabel(f"{name} [{unit}]"), a.set_title(name), a.legend(fontsize=8)
for a in ax[1]:
    a.set_xlabel("t [s]")
fig.suptitle(f"SPHERIC Test 2 ({case['case']['name']}), {summary['scheme']}, l0 = {l0} m, dt = {case['time']['dt']} s, "
             f"c_s = {case['pressure']['c_s']} m/s, {v.surface_condition(case)}", fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(folder, "dam_break_3d.png"), dpi=110)
if not args.quick:
    v.publish(args.images, os.path.join(folder, "dam_break_3d.png"), "dam_break_3d.png")
c.finish()

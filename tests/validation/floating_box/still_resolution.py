#!/usr/bin/python3
"""The box at rest and the still tank's own noise at two resolutions (issue 27, item 2): the Hadzic box of
tests/validation/floating_box/still_box.toml (0.10 m x 0.05 m, 3.4 kg/m, in a 2 m tank 0.20 m deep, P-PND-DF-HG,
extrapolated surface, settled by damping over 0.5 s), 5 s at rest, at l0 = 5 mm (the case) and 3.5 mm, each with
delta_t = l0 / c_s = 5 ms and C_r = c_s dt / l0 = 0.2 kept (dt = l0 / 10 s/m, c_s = l0 / 5 ms: 1.0 and 0.7 m/s);
and the same tank without the box, with gauges at x = 0.95 and 1.05 m (the box's sides), whose difference over
0.1 m is the slope of the surface where the box floats (the angle a box that followed the surface would roll to).

Targets (issue 27, set before the first run): the largest |roll| over 5 s under 1 deg; or, where it is not, the
roll falling with l0 (its largest value and its RMS over [1, 5] s both smaller at 3.5 mm than at 5 mm) together
with the tank's own surface slope at the box's place (its RMS over [1, 5] s, no box), which is what shows the
floor to be the tank's noise. Also printed: each record's share of its power between 1.5 and 2.5 Hz (the box's
roll resonance, about 0.5 to 0.6 s), the mean draft over [1, 5] s (0.034 m), the gauge at x = 0.5 m.
Writes still_box_resolution.png into --out (and --images DIR). About 40 minutes on one core."""
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

CASE = "tests/validation/floating_box/still_box.toml"
args = v.arguments(__doc__)
root = args.out
os.makedirs(root, exist_ok=True)
SPACINGS = [0.005, 0.0035]
GAUGES = """
[[sensor]]
name = "g095"
type = "water_level"
x = 0.95

[[sensor]]
name = "g105"
type = "water_level"
x = 1.05
"""


def resolution(l0):
    """The --set of a resolution: dt = l0 / 10 s/m, c_s = l0 / 5 ms (C_r = 0.2, delta_t = 5 ms)."""
    return [f"particles.spacing={l0}", f"time.dt={l0 / 10:.6g}", f"pressure.c_s={l0 / 0.005:.6g}"]


with open(os.path.join(v.ROOT, CASE)) as f:
    text = f.read()
# the tank alone: the case without its body and the body's sensors (everything from [[body]] to the gauge)
bare = re.sub(r"\n\[\[body\]\].*?(?=\n\[\[sensor\]\]\nname = \"level\")", "\n", text, flags=re.S) + GAUGES
assert "[[body]]" not in bare and 'name = "level"' in bare
bare_path = os.path.join(root, "still_tank.toml")
with open(bare_path, "w") as f:
    f.write(bare)

runs = {}
for l0 in SPACINGS:
    for name, case in (("box", CASE), ("tank", bare_path)):
        args.out = os.path.join(root, f"{name}_l0_{l0 * 1e3:g}mm")
        resolved, folder = v.run_case(args, case, resolution(l0))
        runs[(name, l0)] = (v.mps_results.read_summary(folder), v.mps_results.read_sensors(folder))


def window(d, start, end=None):
    return (d["t"] >= start) & (d["t"] <= (end if end is not None else d["t"][-1]) + 1e-9)


def band_share(t, x, low=1.5, high=2.5):
    """The share of the record's power (its mean removed) between low and high [Hz]."""
    x = x - x.mean()
    power = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(len(x), float(np.median(np.diff(t))))
    return float(power[(f >= low) & (f <= high)].sum() / power[1:].sum())


c = v.Checks("the still box and the still tank at two resolutions (delta_t = 5 ms, C_r = 0.2)")
facts = {}
for l0 in SPACINGS:
    summary, d = runs[("box", l0)]
    tank_summary, e = runs[("tank", l0)]
    for label, s in (("box", summary), ("tank", tank_summary)):
        c.check(f"l0 = {l0 * 1e3:g} mm, {label}: completed, nothing lost",
                f"{s['status']}, {s['particles_lost']} lost, {s['wall_seconds']:.0f} s",
                s["status"] == "completed" and s["particles_lost"] == 0, "completed, 0")
    late, late_e = window(d, 1.0), window(e, 1.0)
    slope = np.degrees(np.arctan((e["g105"] - e["g095"]) / 0.1))
    facts[l0] = dict(roll_max=float(np.abs(d["roll"]).max()), roll_rms=float(np.sqrt(np.mean(d["roll"][late] ** 2))),
                     slope_rms=float(np.sqrt(np.mean(slope[late_e] ** 2))), slope_max=float(np.abs(slope[late_e]).max()),
                     roll_band=band_share(d["t"][late], d["roll"][late]),
                     slope_band=band_share(e["t"][late_e], slope[late_e]),
                     draft=float(0.034 - d["heave"][late].mean()),
                     level_box=float(np.std(d["level"][late])), level_tank=float(np.std(e["level"][late_e])),
                     slope=slope)
    f = facts[l0]
    c.report(f"l0 = {l0 * 1e3:g} mm: box roll, largest over 5 s and RMS over [1, 5] s [deg]",
             f"{f['roll_max']:.2f}, {f['roll_rms']:.2f} ({100 * f['roll_band']:.0f}% of its power in 1.5-2.5 Hz)")
    c.report(f"l0 = {l0 * 1e3:g} mm: no box, the surface slope at x = 1 m, RMS and largest over [1, 5] s [deg]",
             f"{f['slope_rms']:.2f}, {f['slope_max']:.2f} ({100 * f['slope_band']:.0f}% in 1.5-2.5 Hz)")
    c.report(f"l0 = {l0 * 1e3:g} mm: box draft over [1, 5] s [m]; gauge at 0.5 m, std with and without the box [mm]",
             f"{f['draft']:.4f} ({100 * (f['draft'] / 0.034 - 1):+.1f}%); {1e3 * f['level_box']:.1f}, "
             f"{1e3 * f['level_tank']:.1f}")
coarse, fine = facts[SPACINGS[0]], facts[SPACINGS[1]]
under = coarse["roll_max"] < 1
falling = fine["roll_max"] < coarse["roll_max"] and fine["roll_rms"] < coarse["roll_rms"]
c.check("the box at rest: largest |roll| over 5 s at the case's l0 = 5 mm [deg]", f"{coarse['roll_max']:.2f}",
        under or falling, "under 1, or falling with l0 (next row)")
c.check("or: the roll falls with l0, largest and RMS, 5 -> 3.5 mm [deg]",
        f"{coarse['roll_max']:.2f} -> {fine['roll_max']:.2f}, {coarse['roll_rms']:.2f} -> {fine['roll_rms']:.2f}",
        under or falling, "both smaller at 3.5 mm")
c.report("the tank's own surface slope at the box's place, RMS, 5 -> 3.5 mm [deg]",
         f"{coarse['slope_rms']:.2f} -> {fine['slope_rms']:.2f}")

plt = v.pyplot()
fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
for l0 in SPACINGS:
    d = runs[("box", l0)][1]
    e = runs[("tank", l0)][1]
    axes[0].plot(d["t"], d["roll"], lw=0.8, label=f"l0 = {l0 * 1e3:g} mm (largest {facts[l0]['roll_max']:.2f} deg)")
    axes[1].plot(e["t"], facts[l0]["slope"], lw=0.8,
                 label=f"l0 = {l0 * 1e3:g} mm (RMS over [1, 5] s {facts[l0]['slope_rms']:.2f} deg)")
for ax in axes:
    ax.axhline(1, color="k", ls="--", lw=0.6)
    ax.axhline(-1, color="k", ls="--", lw=0.6, label="1 deg")
    ax.legend(fontsize=8)
axes[0].set_ylabel("box roll [deg]")
axes[0].set_title("the box at rest", fontsize=9)
axes[1].set_ylabel("surface slope at x = 1 m [deg]")
axes[1].set_title("the same tank without the box: atan((eta(1.05 m) - eta(0.95 m)) / 0.1 m)", fontsize=9)
axes[1].set_xlabel("t [s]")
fig.suptitle("Hadzic box in still water (tests/validation/floating_box/still_box.toml), P-PND-DF-HG, extrapolated "
             "surface,\ndelta_t = l0 / c_s = 5 ms, C_r = 0.2 (c_s = 1.0 and 0.7 m/s)", fontsize=10)
fig.tight_layout()
path = os.path.join(root, "still_box_resolution.png")
fig.savefig(path, dpi=110)
plt.close(fig)
v.publish(args.images, path, "still_box_resolution.png")
c.finish()

#!/usr/bin/python3
"""A 3D piston against the 2D one (issue 29): the same piston flume, 2.04 m of water 0.30 m deep in front of a
piston (law = "wave", H = 0.05 m, T = 1.3 s, a ramp of one period) and a vertical end wall, at l0 = 0.02 m and
dt = 2e-3 s with the default scheme, run once in 2D and once in 3D as a narrow tank 0.1 m wide (5 particles
across; its paddle a box obstacle from one side wall to the other), 6 s each. With walls on both sides and no
motion across it, the 3D flow is the 2D one: the gauges at 0.5 and 1.0 m from the paddle must read the same waves
(the end wall's reflection is in both alike). Targets (set before the first run): each gauge's mean
crest-to-trough height over its waves from a period after the front's arrival to the end within 10% of the 2D
run's, its zero up-crossings within 0.05 s of the 2D run's, nothing lost. Plots both
gauges (piston_3d.png in --out; with --images DIR also DIR/piston_3d.png)."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

COMMON = """
[particles]
spacing = 0.02
[time]
dt = 2.0e-3
end = 6.0
output_interval = 0.5
"""
MOTION = 'motion = { type = "translation", law = "wave", height = 0.05, period = 1.3, ramp = 1.3 }'
CASE_2D = COMMON + f"""
[case]
name = "piston_2d"
[[geometry.wall]]
name = "floor"
type = "polyline"
points = [[-0.1, 0.0], [2.2, 0.0]]
[[geometry.wall]]
name = "end"
type = "polyline"
points = [[2.2, 0.0], [2.2, 0.5]]
[[geometry.wall]]
name = "paddle"
type = "polyline"
points = [[0.16, 0.5], [0.16, 0.0]]
{MOTION}
[[geometry.fluid]]
min = [0.16, 0.0]
max = [2.2, 0.3]
[[sensor]]
name = "G1"
type = "water_level"
x = 0.66
datum = 0.3
[[sensor]]
name = "G2"
type = "water_level"
x = 1.16
datum = 0.3
"""
CASE_3D = COMMON + f"""
[case]
name = "piston_3d"
dimension = 3
[[geometry.wall]]
name = "tank"
type = "box"
min = [0.0, 0.0, 0.0]
max = [2.2, 0.1, 0.5]
[[geometry.wall]]
name = "paddle"
type = "obstacle"
min = [0.1, 0.0, 0.0]
max = [0.16, 0.1, 0.5]
{MOTION}
[[geometry.fluid]]
type = "box"
min = [0.16, 0.0, 0.0]
max = [2.2, 0.1, 0.3]
[[sensor]]
name = "G1"
type = "water_level"
position = [0.66, 0.05]
datum = 0.3
[[sensor]]
name = "G2"
type = "water_level"
position = [1.16, 0.05]
datum = 0.3
"""

args = v.arguments(__doc__)
root = args.out
os.makedirs(root, exist_ok=True)
runs = {}
for name, text in (("2d", CASE_2D), ("3d", CASE_3D)):
    path = os.path.join(root, f"piston_{name}.toml")
    with open(path, "w") as f:
        f.write(text)
    args.out = os.path.join(root, name)
    case, folder = v.run_case(args, path)
    runs[name] = (case, v.mps_results.read_summary(folder), v.mps_results.read_sensors(folder))

period, height = 1.3, 0.05
c = v.Checks("3D piston against the 2D one: l0 = 0.02 m, dt = 2e-3 s, the tank 0.1 m wide in 3D")
for name, (case, summary, d) in runs.items():
    c.check(f"{name}: run completed, nothing lost", f"{summary['status']}, {summary['particles_lost']} lost",
            summary["status"] == "completed" and summary["particles_lost"] == 0, "completed, 0")
    c.report(f"{name}: wall seconds", f"{summary['wall_seconds']:.0f} s")
c_g = runs["2d"][1]["wave_makers"][0]["group_velocity"]
for gauge, x in (("G1", 0.5), ("G2", 1.0)):
    # the waves from the front's arrival plus a period to the end
    start, end = x / c_g + period, 6.0
    found = {}
    for name, (_, _, d) in runs.items():
        w = v.waves_between(d["t"], d[gauge], period, 0.05 * height, start, end)
        found[name] = w
    h2 = np.mean([w[2] for w in found["2d"]]) if found["2d"] else float("nan")
    h3 = np.mean([w[2] for w in found["3d"]]) if found["3d"] else float("nan")
    err = (h3 - h2) / h2
    c.check(f"{gauge} ({x} m from the paddle): mean height over [{start:.2f}, {end:.2f}] s, 3D / 2D [m]",
            f"{h3:.4f} / {h2:.4f} ({100 * err:+.1f}%; {len(found['3d'])} and {len(found['2d'])} waves)",
            abs(err) <= 0.10, "within 10%")
    up2 = [w[0] for w in found["2d"]]
    up3 = [w[0] for w in found["3d"]]
    n = min(len(up2), len(up3))
    lag = max((abs(a - b) for a, b in zip(up2[:n], up3[:n])), default=float("nan"))
    c.check(f"{gauge}: largest difference of the zero up-crossings [s]", f"{lag:.3f} over {n}", lag <= 0.05,
            "within 0.05 s")

plt = v.pyplot()
fig, axes = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True)
for ax, (gauge, x) in zip(axes, (("G1", 0.5), ("G2", 1.0))):
    for name, style in (("2d", "k-"), ("3d", "C1-")):
        d = runs[name][2]
        ax.plot(d["t"], d[gauge], style, lw=0.9, label=f"{name.upper()}")
    ax.set_ylabel("elevation [m]")
    ax.set_title(f"{gauge}, {x} m in front of the paddle", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
axes[1].set_xlabel("t [s]")
scheme = runs["3d"][1]["scheme"]
fig.suptitle(f"piston waves, 2D and 3D (a tank 0.1 m wide): H = 0.05 m, T = 1.3 s, depth 0.3 m, {scheme}, "
             f"l0 = 0.02 m, dt = 2e-3 s,\nc_s = {runs['3d'][0]['pressure']['c_s']} m/s, "
             f"{v.surface_condition(runs['3d'][0])}", fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(root, "piston_3d.png"), dpi=110)
v.publish(args.images, os.path.join(root, "piston_3d.png"), "piston_3d.png")
c.finish()

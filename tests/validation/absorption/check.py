#!/usr/bin/python3
"""Passive absorption (issue 28): the piston flume (cases/wave_flume.toml) ended by a vertical wall at x = 10 m
instead of its beach (a flume that reflects: a beach alone sends back 5% of this wave, too little for a zone to
show, docs/validation.md), run for 22 s without and with a damping zone in front of the wall ([[damping_zone]]
from 7.5 to 10.0 m, 1.3 wavelengths, the default rate of 10 1/s), and the reflection coefficient K_r = a_R / a_I
measured at the wave's frequency by the two-gauge method of Goda & Suzuki (1976) with gauges at 6.0 and 6.5 m
(kd = 1.6, away from the method's singular spacings, multiples of L / 2): B_1, B_2 the complex Fourier amplitudes of
the two records at 1 / T over whole periods of the window, a_I = (B_1 e^{ik d} - B_2) / (2 i sin kd) and
a_R = (B_2 - B_1 e^{-ik d}) / (2 i sin kd). The window: from when the wall's reflection of the wave front reaches
the gauges ((2 x_w - x) / c_g) plus a period to when the piston's reflection of it would ((2 x_w + x) / c_g), or
the end. The zone must bring K_r to at most half of the run's without it and keep the incident wave (a_I within 5%
of the run without it)."""
import math
import os
import sys


sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

args = v.arguments(__doc__)
root = args.out
os.makedirs(root, exist_ok=True)
with open(os.path.join(v.ROOT, "cases", "wave_flume.toml")) as f:
    text = f.read()
text += """
[[sensor]]
name = "WG6.5"
type = "water_level"
x = 6.5
datum = 0.3
"""
# the beach replaced by a vertical wall at x = 10 m, the water ending there
WALL_X = 10.0
for old, new in (("points = [[-0.1, 0.0], [8.0, 0.0], [13.0, 0.5]]",
                  f"points = [[-0.1, 0.0], [{WALL_X}, 0.0]]\n\n[[geometry.wall]]\nname = \"end\"\ntype = "
                  f"\"polyline\"\npoints = [[{WALL_X}, 0.0], [{WALL_X}, 0.5]]"),
                 ("max = [11.0, 0.3]", f"max = [{WALL_X}, 0.3]")):
    if old not in text:
        sys.exit(f"cases/wave_flume.toml no longer has '{old}': update this check")
    text = text.replace(old, new)
case = os.path.join(root, "wave_flume_gauges.toml")
with open(case, "w") as f:
    f.write(text)
ZONE = 'damping_zone=[{name = "front_of_wall", start = [7.5, 0.0], end = [10.0, 0.0]}]'


c = v.Checks("passive absorption: the piston flume's reflection coefficient without and with a damping zone")
results = {}
for name, sets in (("no_zone", []), ("zone", [ZONE])):
    args.out = os.path.join(root, name)
    v.run_case(args, case, sets + ["time.end=22.0", "time.output_interval=2.0"])
    summary, d = v.mps_results.read_summary(args.out), v.mps_results.read_sensors(args.out)
    maker = summary["wave_makers"][0]
    period, cg, k = maker["period"], maker["group_velocity"], 2 * math.pi / maker["wavelength"]
    shore, x = WALL_X, 6.0
    start = (2 * shore - x) / cg + period
    end = min((2 * shore + x) / cg, summary["simulated_time"])
    a_i, a_r, n = v.two_gauge(d["t"], d["WG6"], d["WG6.5"], period, 0.5, k, start, end)
    a_i, a_r = abs(a_i), abs(a_r)
    results[name] = (a_i, a_r)
    c.check(f"{name}: completed, nothing lost", f"{summary['status']}, {summary['particles_lost']} lost",
            summary["status"] == "completed" and summary["particles_lost"] == 0, "completed, 0 lost")
    c.report(f"{name}: incident and reflected amplitude at 6 m over [{start:.1f}, {start + n * period:.1f}] s "
             f"({n} periods) [m]", f"{a_i:.4f}, {a_r:.4f}: K_r = {a_r / a_i:.3f}")
(ai0, ar0), (ai1, ar1) = results["no_zone"], results["zone"]
c.check("the zone lowers the reflection coefficient", f"{ar0 / ai0:.3f} -> {ar1 / ai1:.3f}",
        ar1 / ai1 <= 0.5 * ar0 / ai0, "to at most half")
c.check("the zone keeps the incident wave", f"{100 * (ai1 - ai0) / ai0:+.1f}%", abs(ai1 - ai0) <= 0.05 * ai0,
        "within 5%")
c.finish()

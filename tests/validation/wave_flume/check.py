#!/usr/bin/python3
"""The piston wave flume (cases/wave_flume.toml) against linear piston theory: the mean crest-to-trough height at
WG2 (2 m from the piston) over the waves between the wave train's arrival and the return of the beach's reflection
within 5% of the theory, their period within 2% of the piston's, H(WG6) / H(WG2) at least 0.85 (aim 0.95), no
particle lost, and the run's checks (speed, walls). Waves are counted by zero up-crossings (validation.py,
`waves`). With --quick: the same case at l0 = 0.02 m (the tolerances unchanged), for CI."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

args = v.arguments(__doc__, quick=True)
sets = ["particles.spacing=0.02", "time.output_interval=1.0"] if args.quick else []
case, folder = v.run_case(args, "cases/wave_flume.toml", sets)
summary = v.mps_results.read_summary(folder)
d = v.mps_results.read_sensors(folder)
theory, rows = v.flume_gauges(case, summary, d)
g = {r["name"]: r for r in rows}

c = v.Checks(f"wave flume: {summary['particles']['fluid']} fluid particles, l0 = {case['particles']['spacing']} m, "
             f"dt = {case['time']['dt']} s, scheme {summary['scheme']}; piston theory H = {theory['height']:.4f} m, "
             f"T = {theory['period']} s, L = {theory['wavelength']:.3f} m, c_g = {theory['group_velocity']:.3f} m/s")
v.check_run_holds(c, summary, d)
c.check("particles lost", summary["particles_lost"], summary["particles_lost"] == 0, "0")
for r in rows:
    c.report(f"{r['name']} (x = {r['x']:g} m): waves in [{r['start']:.2f}, {r['end']:.2f}] s, mean H, mean T",
             f"{len(r['waves'])}, {r['height']:.4f} m, {r['period']:.3f} s")
wg2 = g["WG2"]
err = (wg2["height"] - theory["height"]) / theory["height"]
c.check("WG2: mean H against linear piston theory", f"{wg2['height']:.4f} m ({100 * err:+.1f}%)", abs(err) <= 0.05,
        "within 5%")
perr = (wg2["period"] - theory["period"]) / theory["period"]
c.check("WG2: mean period against the piston's", f"{wg2['period']:.4f} s ({100 * perr:+.2f}%)", abs(perr) <= 0.02,
        "within 2%")
ratio = g["WG6"]["height"] / wg2["height"]
c.check("H(WG6) / H(WG2)", f"{ratio:.3f}", ratio >= 0.85, ">= 0.85 (aim 0.95)")
v.plot_flume(os.path.join(folder, "wave_flume.png"),
             f"wave flume, {summary['scheme']}, l0 = {case['particles']['spacing']} m, dt = {case['time']['dt']} s",
             d, theory, rows)
c.finish()

#!/usr/bin/python3
"""The flap wave flume (cases/flap_flume.toml): the mean crest-to-trough height at WG2 within 8% of the target the
flap's stroke was set for by linear flap theory, the period within 2%, no particle lost, and the run's checks. With
--quick: the same case at l0 = 0.02 m (the tolerances unchanged), for CI."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

args = v.arguments(__doc__, quick=True)
sets = ["particles.spacing=0.02", "time.output_interval=1.0"] if args.quick else []
case, folder = v.run_case(args, "cases/flap_flume.toml", sets)
summary = v.mps_results.read_summary(folder)
d = v.mps_results.read_sensors(folder)
theory, rows = v.flume_gauges(case, summary, d)
g = {r["name"]: r for r in rows}

c = v.Checks(f"flap flume: {summary['particles']['fluid']} fluid particles, l0 = {case['particles']['spacing']} m, "
             f"dt = {case['time']['dt']} s, scheme {summary['scheme']}; target H = {theory['height']:.4f} m, T = "
             f"{theory['period']} s, flap angle amplitude {theory['angle_amplitude'] * 57.29577951308232:.2f} deg")
v.check_run_holds(c, summary, d)
c.check("particles lost", summary["particles_lost"], summary["particles_lost"] == 0, "0")
for r in rows:
    c.report(f"{r['name']} (x = {r['x']:g} m): waves in [{r['start']:.2f}, {r['end']:.2f}] s, mean H, mean T",
             f"{len(r['waves'])}, {r['height']:.4f} m, {r['period']:.3f} s")
wg2 = g["WG2"]
err = (wg2["height"] - theory["height"]) / theory["height"]
c.check("WG2: mean H against the flap theory's target", f"{wg2['height']:.4f} m ({100 * err:+.1f}%)", abs(err) <= 0.08,
        "within 8%")
perr = (wg2["period"] - theory["period"]) / theory["period"]
c.check("WG2: mean period against the flap's", f"{wg2['period']:.4f} s ({100 * perr:+.2f}%)", abs(perr) <= 0.02,
        "within 2%")
c.report("H(WG6) / H(WG2)", f"{g['WG6']['height'] / wg2['height']:.3f}")
v.plot_flume(os.path.join(folder, "flap_flume.png"),
             f"flap flume, {summary['scheme']}, l0 = {case['particles']['spacing']} m, dt = {case['time']['dt']} s",
             d, theory, rows)
c.finish()

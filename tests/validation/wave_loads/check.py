#!/usr/bin/python3
"""Wave loads on the wall of the paper's wall case (cases/wave_impact_wall.toml) against standing-wave theory
(issue 28), with tools/loads (tools/python/wave_loads.py).

The window: the wall sees the standing wave of the incident wave and its own reflection from the arrival of the
wave front (x_wall / c_g after the start) until the waves the piston reflects back arrive (3 x_wall / c_g); the
waves between two periods after the front and that time (or the end of the run) are compared. The incident height
is the wave maker's by linear theory (`summary.json`'s wave_makers: H = 0.0954 m for the shipped case; the piston
flume with the same piston and depth measures +0.5% on it, docs/validation.md), not G1's: at 2.643 m G1 sees the
wall's reflection from 5.3 s on, too soon after the front for a clean incident wave.

  --quick (CI)  the case at l0 = 0.02 m for 6 s: the loads table is written, and its hydrostatic part is right
                before the waves arrive (the mean force over [0.5, 2.5] s within 3% of rho g h^2 / 2, the moment
                within 3% of -rho g h^3 / 6, the resultant at h / 3)
  full          the shipped case with P-PND-DF-HG and O-PND, and P-PND-DF-HG with a wave of H = 0.03 m (H/h = 0.1):
                per-wave peaks, impulse, resultant height and probe pressures in the window; P-PND-DF-HG's crest
                pressure at the lowest probe and crest force within 20% of Sainflou's (second order), the small
                wave's within 10% of linear theory; the same printed for O-PND."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402
import wave_loads as wl  # noqa: E402  (tools/python is on the path through validation)

CASE = "cases/wave_impact_wall.toml"
args = v.arguments(__doc__, quick=True)
root = args.out
c = v.Checks("wave loads on the wall of the paper's wall case")


def analyse(folder, start=0.0, end=None):
    facts, d, hydrostatic, rows, stats = wl.analyse(folder, start=start, end=end)
    wl.write_tables(folder, folder, facts, hydrostatic, rows, stats, 10.0, [start, end])
    return facts, d, hydrostatic, rows, stats


if args.quick:
    args.out = os.path.join(root, "coarse")
    v.run_case(args, CASE, ["particles.spacing=0.02", "time.end=6.0", "time.output_interval=0",
                            "output.snapshots=false"])
    facts, d, hydrostatic, rows, stats = analyse(args.out)
    c.check("loads table written: waves at the wall", f"{len(rows)} in loads.csv",
            len(rows) >= 1 and os.path.exists(os.path.join(args.out, "loads.json")), "at least 1")
    rho, g, h = facts["rho"], facts["g"], facts["depth"]
    still = (d["t"] >= 0.5) & (d["t"] <= 2.5)
    force = float(np.mean(d["Fx_wall"][still]))
    moment = float(np.mean(d["M_wall"][still]))
    c.check("still water before the waves: mean wall force [N/m]",
            f"{force:.1f} / {hydrostatic:.1f} ({100 * (force - hydrostatic) / hydrostatic:+.2f}%)",
            abs(force - hydrostatic) <= 0.03 * hydrostatic, "rho g h^2 / 2 within 3%")
    m_exact = -rho * g * h ** 3 / 6
    c.check("still water: mean moment about the foot [N m/m]",
            f"{moment:.2f} / {m_exact:.2f} ({100 * (moment - m_exact) / m_exact:+.2f}%)",
            abs(moment - m_exact) <= 0.03 * abs(m_exact), "-rho g h^3 / 6 within 3%")
    height = -moment / force
    c.check("still water: the resultant's height [m]", f"{height:.4f} / {h / 3:.4f}",
            abs(height - h / 3) <= 0.03 * h / 3, "h / 3 within 3%")
    c.finish()

RUNS = [("P-PND-DF-HG", "P-PND-DF-HG", []), ("O-PND", "O-PND", ["pressure.scheme=O-PND"]),
        ("small_wave", "P-PND-DF-HG, H = 0.03 m", ["geometry.wall[2].motion.amplitude=0.015874"])]
for name, label, sets in RUNS:
    args.out = os.path.join(root, name)
    # to the return of the piston's reflection (3 x_wall / c_g = 11.3 s): the clean waves at the wall
    v.run_case(args, CASE, sets + ["time.output_interval=1.0", "time.end=11.3"])
    summary = v.mps_results.read_summary(args.out)
    maker = summary["wave_makers"][0]
    facts = wl.run_facts(args.out, "Fx_wall", "M_wall")
    x_wall = 4.5
    start = x_wall / maker["group_velocity"] + 2 * maker["period"]
    end = min(3 * x_wall / maker["group_velocity"], summary["simulated_time"])
    facts, d, hydrostatic, rows, stats = analyse(args.out, start, end)
    H, h, T = maker["height"], facts["depth"], maker["period"]
    rho, g = facts["rho"], facts["g"]
    c.report(f"{name}: waves in the window [{start:.2f}, {end:.2f}] s", f"{len(rows)}")
    if not rows:
        c.check(f"{name}: waves at the wall in the window", "none", False, "at least 1")
        continue
    lowest = min(facts["probes"], key=lambda n: facts["probes"][n])
    z_low = facts["probes"][lowest] - h  # up from the still level
    crest_p = stats[f"peak_{lowest}"]["mean"] - rho * g * (h - facts["probes"][lowest])
    crest_f = stats["peak_dynamic_force"]["mean"]
    trough_f = stats["trough_dynamic_force"]["mean"]
    linear_p = wl.linear_standing_pressure(H, h, T, z_low, rho, g)
    linear_f = wl.linear_standing_force(H, h, T, rho, g)
    sf = wl.sainflou(H, h, T, rho, g)
    sainflou_p = sf["crest"]["profile"](z_low) - rho * g * (h - facts["probes"][lowest])
    sainflou_f = sf["crest"]["force"] - hydrostatic
    c.report(f"{name}: peak force raw / low-passed, mean +/- std, largest [N/m]",
             f"{stats['peak_force_raw']['mean']:.1f} / {stats['peak_force']['mean']:.1f} +/- "
             f"{stats['peak_force']['std']:.1f}, {stats['peak_force']['max']:.1f}")
    c.report(f"{name}: impulse per wave [N s/m], resultant height at peak [m]",
             f"{stats['impulse']['mean']:.1f} +/- {stats['impulse']['std']:.1f}, "
             f"{stats['resultant_height']['mean']:.3f}")
    c.report(f"{name}: crest / trough dynamic force [N/m]; linear {linear_f:.1f}, Sainflou crest "
             f"{sainflou_f:.1f} trough {sf['trough']['force'] - hydrostatic:.1f}",
             f"{crest_f:.1f} / {trough_f:.1f}")
    c.report(f"{name}: {lowest} crest dynamic pressure [Pa]; linear {linear_p:.0f}, Sainflou {sainflou_p:.0f}",
             f"{crest_p:.0f}")
    if name == "P-PND-DF-HG":
        c.check(f"{name}: {lowest} crest against Sainflou", f"{100 * (crest_p - sainflou_p) / sainflou_p:+.1f}%",
                abs(crest_p - sainflou_p) <= 0.2 * sainflou_p, "within 20%")
        c.check(f"{name}: crest force against Sainflou", f"{100 * (crest_f - sainflou_f) / sainflou_f:+.1f}%",
                abs(crest_f - sainflou_f) <= 0.2 * sainflou_f, "within 20%")
    elif name == "small_wave":
        amplitude_p = 0.5 * (stats[f"peak_{lowest}"]["mean"] - np.mean([r[f"trough_{lowest}"] for r in rows]))
        amplitude_f = 0.5 * (crest_f - trough_f)
        c.check(f"{name}: {lowest} dynamic amplitude against linear",
                f"{amplitude_p:.0f} / {linear_p:.0f} ({100 * (amplitude_p - linear_p) / linear_p:+.1f}%)",
                abs(amplitude_p - linear_p) <= 0.1 * linear_p, "within 10%")
        c.check(f"{name}: force amplitude against linear",
                f"{amplitude_f:.1f} / {linear_f:.1f} ({100 * (amplitude_f - linear_f) / linear_f:+.1f}%)",
                abs(amplitude_f - linear_f) <= 0.1 * linear_f, "within 10%")
    else:
        c.report(f"{name}: {lowest} crest against Sainflou; crest force against Sainflou",
                 f"{100 * (crest_p - sainflou_p) / sainflou_p:+.1f}%, {100 * (crest_f - sainflou_f) / sainflou_f:+.1f}%")
c.finish()

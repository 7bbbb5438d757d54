#!/usr/bin/python3
"""Wave loads on a vertical wall as a wave-load report gives them, from mps run folders (issue 28).

  wave_loads.py RUN [RUN ...] [--out DIR] [--force Fx_wall] [--moment M_wall] [--cutoff HZ]

For each run: the waves at the wall are cut from the force record (zero up-crossings of the low-passed dynamic
force F - F_hs, F_hs = rho g h^2 / 2 the still-water force), and for each wave: the peak force, raw and low-passed,
and its time; the impulse of the force over the wave (the integral of F - F_hs over its positive part); the moment
about the wall's foot and the height of the resultant, -M / F, at the peak; the peak pressure of every wall
pressure sensor on that wall, raw and low-passed, and the pressure profile at the moment of peak force. Then the
mean, standard deviation and largest over the waves. Writes loads.csv (a row per wave) and loads.json (the
statistics, the settings they were computed with) into each run folder, or into --out/<run name>, and the plots
loads.png (force and moment against t, every run overlaid, the waves' peaks marked) and profile.png (the pressure
profile at peak force against hydrostatics and standing-wave theory) into --out (default: the first run's
folder).

The low-pass filter: a 4th-order Butterworth applied forwards and backwards (zero phase, scipy.signal.filtfilt),
cut off at --cutoff Hz (default 10 Hz, some 13 times the frequency of the paper's 1.3 s waves): the solver's
single-particle pressure spikes last one or a few steps (2 ms at dt = 2e-3 s) and are not loads; a non-breaking
standing wave's load has nothing above a few harmonics of the wave.

Theory (the functions below, tested against values computed by hand in tests/tools/wave_loads_test.py):
linear standing waves of incident height H on a vertical wall in depth h, p(z) = rho g H cosh(k (h + z)) /
cosh(k h) about the hydrostatic pressure and F = rho g H tanh(k h) / k per unit width (z up from the still level);
and Sainflou's (1928) second-order clapotis as the Shore Protection Manual (USACE 1984, chapter 7) and Goda
(2000, Random Seas and Design of Maritime Structures) give it: the mean level at the wall rises by
delta_0 = (pi H^2 / L) coth(k h),
the crest reaches H + delta_0 above the still level and the trough H - delta_0 below it, and the pressure is
linear between the surface, the still level and the floor, with p_floor = rho g h +/- rho g H / cosh(k h)."""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mps_results  # noqa: E402

RHO_DEFAULT, G_DEFAULT = 1000.0, 9.81


# --- theory -----------------------------------------------------------------------------------------------

def wavenumber(period, depth, g=G_DEFAULT):
    """k of linear waves: (2 pi / T)^2 = g k tanh(k h), by Newton's method from the deep-water value."""
    omega = 2 * math.pi / period
    k = max(omega * omega / g, omega / math.sqrt(g * depth))
    for _ in range(100):
        f = g * k * math.tanh(k * depth) - omega * omega
        th = math.tanh(k * depth)
        df = g * th + g * k * depth * (1 - th * th)  # 1 / cosh^2 = 1 - tanh^2 (no overflow in deep water)
        step = f / df
        k -= step
        if abs(step) < 1e-14 * k:
            break
    return k


def linear_standing_pressure(height, depth, period, z, rho=RHO_DEFAULT, g=G_DEFAULT):
    """Amplitude of the dynamic pressure on the wall at z (up from the still level, -h <= z <= 0) under a linear
    standing wave of incident height H: rho g H cosh(k (h + z)) / cosh(k h) [Pa]."""
    k = wavenumber(period, depth, g)
    return rho * g * height * math.cosh(k * (depth + z)) / math.cosh(k * depth)


def linear_standing_force(height, depth, period, rho=RHO_DEFAULT, g=G_DEFAULT):
    """Amplitude of the dynamic force per unit width: rho g H tanh(k h) / k [N/m]."""
    k = wavenumber(period, depth, g)
    return rho * g * height * math.tanh(k * depth) / k


def sainflou(height, depth, period, rho=RHO_DEFAULT, g=G_DEFAULT):
    """Sainflou's clapotis (Shore Protection Manual 1984, chapter 7; Goda 2000): the surface and the total pressure profile on the wall
    with the crest and with the trough at it. Returns a dict: delta_0 [m]; for "crest" and "trough" the surface
    z_s [m] and a function p(z) [Pa] of z up from the still level, the total force [N/m] and its moment about the
    foot [N m/m] (positive: the water pushes the wall over)."""
    k = wavenumber(period, depth, g)
    length = 2 * math.pi / k
    delta = math.pi * height ** 2 / length / math.tanh(k * depth)
    p_dynamic = rho * g * height / math.cosh(k * depth)
    out = {"delta_0": delta, "wavelength": length}
    for phase, sign in (("crest", 1), ("trough", -1)):
        surface = sign * height + delta  # z of the surface at the wall
        floor = rho * g * depth + sign * p_dynamic
        if sign > 0:
            # 0 at the surface, p1 at the still level, p_floor at the floor; p1 = (p_floor)(H + d0) / (h + H + d0)
            still = floor * (height + delta) / (depth + height + delta)
            points = [(surface, 0.0), (0.0, still), (-depth, floor)]
        else:
            # the trough below the still level: linear from 0 at the surface to p_floor at the floor
            points = [(surface, 0.0), (-depth, floor)]

        def profile(z, points=points):
            zs = [p[0] for p in points][::-1]
            ps = [p[1] for p in points][::-1]
            return float(np.interp(z, zs, ps)) if z <= points[0][0] else 0.0

        zs = np.linspace(-depth, surface, 4001)
        ps = np.array([profile(z) for z in zs])
        force = float(np.trapz(ps, zs))
        moment = float(np.trapz(ps * (zs + depth), zs))
        out[phase] = {"surface": surface, "profile": profile, "force": force, "moment": moment}
    return out


# --- signals ------------------------------------------------------------------------------------------------

def lowpass(t, x, cutoff):
    """x low-passed at `cutoff` Hz by a 4th-order Butterworth forwards and backwards (zero phase); NaN samples are
    bridged by linear interpolation first."""
    from scipy.signal import butter, filtfilt
    x = np.asarray(x, dtype=float)
    ok = np.isfinite(x)
    if not ok.all():
        x = np.interp(t, t[ok], x[ok])
    fs = 1.0 / float(np.median(np.diff(t)))
    if cutoff >= 0.5 * fs:
        return x.copy()
    b, a = butter(4, cutoff / (0.5 * fs))
    return filtfilt(b, a, x, padlen=min(len(x) - 1, 3 * max(len(a), len(b))))


def up_crossings(t, x, hysteresis):
    """Times where x rises through 0 after it has been below -hysteresis, counted once it gets above +hysteresis
    (linear interpolation of the crossing)."""
    out, armed, last = [], False, None
    for k in range(1, len(t)):
        if x[k] < -hysteresis:
            armed = True
        if x[k - 1] < 0 <= x[k]:
            last = t[k - 1] + (t[k] - t[k - 1]) * (-x[k - 1]) / (x[k] - x[k - 1])
        if armed and x[k] > hysteresis and last is not None:
            out.append(last)
            armed = False
    return out


def wave_loads(t, force, moment, pressures, hydrostatic, cutoff, hysteresis_fraction=0.1, start=0.0, end=None):
    """One row per wave at the wall. `force`, `moment` [N/m, N m/m] and `pressures` {name: (height above the foot,
    series [Pa])} against t [s]; `hydrostatic` the still-water force [N/m]. A wave runs from one up-crossing of the
    low-passed dynamic force to the next (hysteresis: `hysteresis_fraction` of the low-passed dynamic force's
    largest magnitude); only the waves between `start` and `end` are kept."""
    t = np.asarray(t, dtype=float)
    end = t[-1] if end is None else end
    dynamic = np.asarray(force, dtype=float) - hydrostatic
    smooth = lowpass(t, dynamic, cutoff)
    smooth_moment = lowpass(t, moment, cutoff)
    smooth_p = {n: lowpass(t, s, cutoff) for n, (_, s) in pressures.items()}
    crossings = up_crossings(t, smooth, hysteresis_fraction * float(np.nanmax(np.abs(smooth))))
    rows = []
    for a, b in zip(crossings, crossings[1:]):
        if a < start or b > end:
            continue
        inside = (t >= a) & (t < b)
        if inside.sum() < 3:
            continue
        ti = t[inside]
        k_raw = int(np.nanargmax(np.where(inside, dynamic, -np.inf)))
        k = int(np.argmax(np.where(inside, smooth, -np.inf)))
        positive = np.clip(dynamic[inside], 0, None)
        row = {"start": a, "end": b, "period": b - a,
               "peak_time": float(t[k]),
               "peak_force_raw": float(dynamic[k_raw] + hydrostatic),
               "peak_force": float(smooth[k] + hydrostatic),
               "peak_dynamic_force": float(smooth[k]),
               "trough_dynamic_force": float(np.min(smooth[inside])),
               "impulse": float(np.trapz(positive, ti)),
               "moment_at_peak": float(smooth_moment[k]),
               "resultant_height": float(-smooth_moment[k] / (smooth[k] + hydrostatic))}
        for name in pressures:
            raw = np.asarray(pressures[name][1], dtype=float)
            row[f"peak_{name}_raw"] = float(np.nanmax(raw[inside]))
            row[f"peak_{name}"] = float(np.max(smooth_p[name][inside]))
            row[f"trough_{name}"] = float(np.min(smooth_p[name][inside]))
            row[f"{name}_at_peak"] = float(smooth_p[name][k])
        rows.append(row)
    return rows


def statistics(rows, keys):
    """Mean, standard deviation (ddof 0) and largest of each key over the rows."""
    out = {}
    for key in keys:
        values = np.array([r[key] for r in rows], dtype=float)
        if len(values):
            out[key] = {"mean": float(values.mean()), "std": float(values.std()), "max": float(values.max()),
                        "waves": int(len(values))}
    return out


# --- runs ---------------------------------------------------------------------------------------------------

def wall_of(settings, name):
    for w in settings["geometry"]["wall"]:
        if w.get("name") == name:
            return w
    raise SystemExit(f"no wall named {name} in the run's case")


def run_facts(folder, force_name, moment_name):
    """What the loads of a run need from its case: rho, g, the still depth at the wall, the wave maker's period and
    linear height, the wall and its wall-pressure sensors (name, height above the wall's foot)."""
    summary = mps_results.read_summary(folder)
    s = summary["settings"]
    sensors = {x["name"]: x for x in s["sensor"]}
    if force_name not in sensors:
        raise SystemExit(f"{folder}: no sensor named {force_name}")
    wall_name = sensors[force_name]["wall"]
    wall = wall_of(s, wall_name)
    foot = min(p[1] for p in wall["points"]) if "points" in wall else wall["min"][1]
    level = max(f["max"][1] for f in s["geometry"]["fluid"])
    rho = s["fluid"]["density"]
    g = math.hypot(*s["fluid"]["gravity"])
    maker = summary["wave_makers"][0] if summary.get("wave_makers") else {}
    probes = {n: x["height"] - foot for n, x in sensors.items()
              if x["type"] == "wall_pressure" and x["wall"] == wall_name}
    return {"summary": summary, "rho": rho, "g": g, "depth": level - foot, "period": maker.get("period"),
            "height": maker.get("height"), "wall": wall_name, "probes": probes,
            "force": force_name, "moment": moment_name if moment_name in sensors else None}


def analyse(folder, force_name="Fx_wall", moment_name="M_wall", cutoff=10.0, start=0.0, end=None):
    facts = run_facts(folder, force_name, moment_name)
    d = mps_results.read_sensors(folder)
    hydrostatic = 0.5 * facts["rho"] * facts["g"] * facts["depth"] ** 2
    moment = d[facts["moment"]] if facts["moment"] else np.zeros_like(d["t"])
    pressures = {n: (h, d[n]) for n, h in sorted(facts["probes"].items(), key=lambda item: item[1])}
    rows = wave_loads(d["t"], d[force_name], moment, pressures, hydrostatic, cutoff, start=start, end=end)
    keys = ["peak_force_raw", "peak_force", "peak_dynamic_force", "trough_dynamic_force", "impulse",
            "moment_at_peak", "resultant_height", "period"]
    keys += [f"peak_{n}_raw" for n in pressures] + [f"peak_{n}" for n in pressures]
    return facts, d, hydrostatic, rows, statistics(rows, keys)


def write_tables(folder, out, facts, hydrostatic, rows, stats, cutoff, window):
    os.makedirs(out, exist_ok=True)
    if rows:
        with open(os.path.join(out, "loads.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    doc = {"run": os.path.abspath(folder), "case": facts["summary"].get("case"),
           "scheme": facts["summary"].get("scheme"), "wall": facts["wall"], "force_sensor": facts["force"],
           "moment_sensor": facts["moment"], "hydrostatic_force": hydrostatic, "depth": facts["depth"],
           "lowpass": {"filter": "4th-order Butterworth, forwards and backwards (zero phase)", "cutoff_hz": cutoff},
           "sample_interval": float(np.median(np.diff(mps_results.read_sensors(folder)["t"]))),
           "window": window, "units": {"force": "N/m", "moment": "N m/m", "impulse": "N s/m", "pressure": "Pa",
                                         "height": "m above the wall's foot", "time": "s"},
           "probes": facts["probes"], "statistics": stats}
    with open(os.path.join(out, "loads.json"), "w") as f:
        json.dump(doc, f, indent=1)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+")
    p.add_argument("--out", help="folder of the plots (and of the tables, one folder per run); default: the runs")
    p.add_argument("--force", default="Fx_wall")
    p.add_argument("--moment", default="M_wall")
    p.add_argument("--cutoff", type=float, default=10.0, help="low-pass cut-off [Hz] (default 10)")
    p.add_argument("--from", dest="start", type=float, default=0.0, help="keep the waves after this time [s]")
    p.add_argument("--to", dest="end", type=float, default=None, help="keep the waves before this time [s]")
    a = p.parse_args()
    results = []
    for folder in a.runs:
        facts, d, hydrostatic, rows, stats = analyse(folder, a.force, a.moment, a.cutoff, a.start, a.end)
        out = os.path.join(a.out, os.path.basename(os.path.normpath(folder))) if a.out else folder
        write_tables(folder, out, facts, hydrostatic, rows, stats, a.cutoff, [a.start, a.end])
        results.append((folder, facts, d, hydrostatic, rows, stats))
        s = stats.get("peak_force", {})
        print(f"{folder}: {len(rows)} waves; peak force {s.get('mean', float('nan')):.1f} +/- "
              f"{s.get('std', float('nan')):.1f} N/m (largest {s.get('max', float('nan')):.1f}; "
              f"hydrostatic {hydrostatic:.1f}); tables in {out}")
    plots(a.out or a.runs[0], results, a.cutoff)
    return 0


def settings_note(results):
    """The settings of the runs plotted, as mps_plots states them (one run: its scheme, dt, l0, its source term's
    coefficient and the surface condition; several: what they share, with dt when they share it)."""
    import mps_plots
    summaries = [r[1]["summary"] for r in results]
    several = len({x.get("scheme") for x in summaries}) > 1
    note = mps_plots.settings_line(summaries[0], every_scheme=several)
    dts = {x.get("settings", {}).get("time", {}).get("dt") for x in summaries}
    if several and len(dts) == 1 and None not in dts:
        note = f"dt = {dts.pop():g} s, " + note
    return note


def plots(out, results, cutoff):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(out, exist_ok=True)
    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    for folder, facts, d, hydrostatic, rows, stats in results:
        label = facts["summary"].get("scheme", os.path.basename(folder))
        line = axes[0].plot(d["t"], lowpass(d["t"], d[facts["force"]], cutoff), lw=0.8, label=label)[0]
        axes[0].plot([r["peak_time"] for r in rows], [r["peak_force"] for r in rows], "v", ms=4,
                     color=line.get_color())
        if facts["moment"]:
            axes[1].plot(d["t"], lowpass(d["t"], d[facts["moment"]], cutoff), lw=0.8, label=label)
    first = results[0][1]
    axes[0].axhline(results[0][3], color="0.5", lw=0.6, ls="--", label="hydrostatic")
    axes[0].set_ylabel(f"{first['force']} [N/m]")
    axes[1].set_ylabel(f"{first['moment']} about the foot [N m/m]")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, lw=0.3, color="0.85")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    case = first["summary"].get("case", "")
    fig.suptitle(f"{case}: wave force and moment on '{first['wall']}' per unit width, low-passed at {cutoff:g} Hz "
                 f"(peaks marked)\n{settings_note(results)}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "loads.png"), dpi=110)
    plt.close(fig)
    # the pressure profile at the moment of peak force (mean over the waves) against hydrostatics and theory
    fig, ax = plt.subplots(figsize=(6.5, 6))
    for folder, facts, d, hydrostatic, rows, stats in results:
        if not rows or not facts["probes"]:
            continue
        names = sorted(facts["probes"], key=lambda n: facts["probes"][n])
        z = [facts["probes"][n] for n in names]
        p = [np.mean([r[f"{n}_at_peak"] for r in rows]) for n in names]
        ax.plot(p, z, "o-", ms=3, lw=0.8, label=f"{facts['summary'].get('scheme', '')} (mean of {len(rows)} waves)")
    depth, rho, g = first["depth"], first["rho"], first["g"]
    zz = np.linspace(0, depth, 50)
    ax.plot(rho * g * (depth - zz), zz, color="0.5", ls="--", lw=0.8, label="hydrostatic")
    if first["period"] and first["height"]:
        lin = [rho * g * (depth - h) + linear_standing_pressure(first["height"], depth, first["period"], h - depth,
                                                                 rho, g) for h in zz]
        ax.plot(lin, zz, color="k", lw=0.8, label=f"linear standing wave, H = {first['height']:.4g} m")
        sf = sainflou(first["height"], depth, first["period"], rho, g)
        top = depth + sf["crest"]["surface"]
        zs = np.linspace(0, top, 80)
        ax.plot([sf["crest"]["profile"](h - depth) for h in zs], zs, color="k", ls=":", lw=1.0,
                label="Sainflou, crest at the wall")
    ax.set_xlabel("pressure [Pa]")
    ax.set_ylabel("height above the wall's foot [m]")
    import textwrap
    ax.set_title(f"{first['summary'].get('case', '')}: the pressure on '{first['wall']}' at peak force\n" +
                 textwrap.fill(settings_note(results), 75), fontsize=9)
    ax.grid(True, lw=0.3, color="0.85")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "profile.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())

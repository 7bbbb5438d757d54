"""Shared helpers of the validation scripts: run a case with the solver, record checks, report and plot."""
import argparse
import os
import subprocess
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "python"))
DATA = os.path.join(ROOT, "data")  # measured data the project carries (each folder has a README on its source)
IMAGES = os.path.join(ROOT, "docs", "images")  # the plots docs/validation.md shows, under the names it uses

import mps_results  # noqa: E402  (after the path is set)


def arguments(description, quick=False):
    p = argparse.ArgumentParser(description=description)
    if quick:
        p.add_argument("--quick", action="store_true", help="the coarse version for CI")
    p.add_argument("--mps", default=os.path.join(ROOT, "build", "mps"), help="the solver executable")
    p.add_argument("--out", required=True, help="folder for the run and the plots")
    p.add_argument("--threads", default="", help="threads of each run (default: mps's choice, all cores, or one "
                   "while another process keeps a core busy: results are the same bits either way)")
    p.add_argument("--set", action="append", default=[], help="extra case override key=value")
    p.add_argument("--reuse", action="store_true", help="check an existing run folder without running")
    p.add_argument("--images", metavar="DIR",
                   help="also write the plots into DIR under the names docs/validation.md uses (docs/images to "
                        "refresh the docs' copies; not by default, so that CI never writes into the source tree)")
    return p.parse_args()


def publish(images, path, name):
    """Copies the plot `path` into the folder `images` as `name` (the name docs/validation.md shows it under),
    when `images` is given; says so."""
    if not images:
        return
    import shutil
    os.makedirs(images, exist_ok=True)
    target = os.path.join(images, name)
    shutil.copyfile(path, target)
    print(f"plot written to {target}", flush=True)


def thread_args(args):
    """`--threads N` when the script was given it; else nothing, so that mps chooses (all cores, or one on a
    machine where another process keeps a core busy: two threads forced there ran 5 to 20 times slower)."""
    return ["--threads", str(args.threads)] if getattr(args, "threads", "") else []


def run_case(args, case, sets=()):
    """Runs `case` into args.out (unless --reuse) and returns (resolved case dict, folder)."""
    folder = args.out
    if not args.reuse:
        cmd = [args.mps, "run", os.path.join(ROOT, case), "--out", folder, "--overwrite", "--quiet", *thread_args(args)]
        for s in list(sets) + args.set:
            cmd += ["--set", s]
        print("running:", " ".join(cmd), flush=True)
        done = subprocess.run(cmd)
        if done.returncode not in (0, 1):
            sys.exit(f"the solver exited with {done.returncode}")
    with open(os.path.join(folder, "case.toml"), "rb") as f:
        return tomllib.load(f), folder


def surface_condition(case):
    """How a resolved case puts the free surface's P = 0, for plot titles."""
    where = case.get("free_surface", {}).get("pressure", "zero")
    if where == "zero":
        return "P = 0 at the surface particles"
    return f"P = 0 l0/2 beyond the surface particles ({where})"


class Checks:
    """Collects named checks with their figures; `finish` prints them and exits non-zero on any failure."""

    def __init__(self, title):
        self.title = title
        self.rows = []

    def check(self, name, value, ok, target):
        self.rows.append((name, value, bool(ok), target))
        return ok

    def report(self, name, value):
        self.rows.append((name, value, None, ""))

    def finish(self):
        print(f"\n{self.title}")
        failed = 0
        for name, value, ok, target in self.rows:
            mark = "    " if ok is None else ("ok  " if ok else "FAIL")
            print(f"  {mark} {name:<58} {value:<22} {target}")
            failed += ok is False
        print(f"  {'all checks pass' if failed == 0 else f'{failed} check(s) FAILED'}\n", flush=True)
        sys.exit(1 if failed else 0)


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def read_table(path):
    """A CSV data file of data/: '#' comment lines, one header line, then numbers."""
    import numpy as np
    with open(path) as f:
        rows = [line for line in f if line.strip() and not line.startswith("#")]
    return np.array([[float(x) for x in r.split(",")] for r in rows[1:]])


def snapshot_pressure_top(folder, times):
    """The 99th percentile of the fluid pressure [Pa] over the snapshots nearest to `times` [s] (at least 1): the
    top of snapshot_panels' colour scale unless it is given."""
    import numpy as np
    snaps = mps_results.snapshots(folder)
    stamps = np.array([t for t, _ in snaps])
    picked = [snaps[int(np.argmin(np.abs(stamps - t)))] for t in times]
    fluid_p = [mps_results.read_vtu(p) for _, p in picked]
    return max(1.0, max(float(np.percentile(s["pressure"][s["kind"] == 0], 99)) for s in fluid_p))


def snapshot_panels(folder, times, title, path, xlim=None, ylim=None, columns=4, vmax=None):
    """The particles of the snapshots nearest to `times` [s], fluid coloured by pressure, walls in grey, one panel
    each, into the PNG `path`. The colour scale runs from 0 to `vmax` [Pa] (default: the 99th percentile of these
    snapshots' fluid pressure; give the same vmax to plots that are to be compared), the colour bar's ends marking
    the pressures beyond it."""
    import numpy as np
    plt = pyplot()
    snaps = mps_results.snapshots(folder)
    stamps = np.array([t for t, _ in snaps])
    rows = (len(times) + columns - 1) // columns
    # panels as wide as the region is: square tanks side by side, long flumes one above the other
    aspect = (ylim[1] - ylim[0]) / (xlim[1] - xlim[0]) if xlim and ylim else 1.0
    width = 3.4 if aspect > 0.5 else 12.0 / columns
    fig, axes = plt.subplots(rows, columns, figsize=(width * columns, (width * aspect + 0.9) * rows + 0.6),
                             squeeze=False)
    picked = [snaps[int(np.argmin(np.abs(stamps - t)))] for t in times]
    fluid_p = [mps_results.read_vtu(p) for _, p in picked]
    top = vmax if vmax is not None else max(1.0, max(float(np.percentile(s["pressure"][s["kind"] == 0], 99))
                                                  for s in fluid_p))
    for ax, (t, _), s in zip(axes.flat, picked, fluid_p):
        x = s["points"]
        solid = s["kind"] != 0
        ax.scatter(x[solid, 0], x[solid, 1], s=0.4, c="0.6", linewidths=0)
        f = ~solid
        im = ax.scatter(x[f, 0], x[f, 1], s=0.6, c=s["pressure"][f], cmap="viridis", vmin=0, vmax=top, linewidths=0)
        ax.set_title(f"t = {t:.2f} s", fontsize=9)
        ax.set_aspect("equal")
        if xlim:
            ax.set_xlim(*xlim)
        if ylim:
            ax.set_ylim(*ylim)
        ax.set_xlabel("x [m]", fontsize=8), ax.set_ylabel("y [m]", fontsize=8), ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(picked):]:
        ax.axis("off")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.9, 1))
    bar = fig.add_axes((0.915, 0.15, 0.015, 0.7))
    fig.colorbar(im, cax=bar, label="p [Pa] (fluid; walls grey)", extend="both")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def front_against_martin_moyce(case, sensors):
    """The dam-break front against Martin & Moyce (1952) for T in [2, 3]: (largest relative difference, rows of
    (T, Z simulated, Z measured)), with T = t sqrt(2 g / a), Z = front / a and a the column's width."""
    import numpy as np
    g = -case["fluid"]["gravity"][1]
    block = case["geometry"]["fluid"][0]
    a = block["max"][0] - block["min"][0]
    T = sensors["t"] * np.sqrt(2 * g / a)
    Z = sensors["front"] / a
    rows = [(Tm, float(np.interp(Tm, T, Z)), Zm)
            for Tm, Zm in read_table(os.path.join(DATA, "martin_moyce_1952", "surge_front.csv")) if 2.0 <= Tm <= 3.0]
    return max(abs(zs - zm) / zm for _, zs, zm in rows), rows


def check_run_holds(c, summary, sensors, label="", speed_sensor="max_speed", settle=0.05):
    """The checks of a run that must hold whatever the case (issue 13): it completed; no fluid particle was faster
    than the speed bound after the first `settle` seconds (from the case's fluid_speed max sensor); no fluid particle
    crossed into a wall; at most 1% of the fluid was lost, and none of it through a wall."""
    import numpy as np
    checks = summary["checks"]
    prefix = f"{label}: " if label else ""
    c.check(f"{prefix}run completed", f"{summary['status']} at t = {summary['simulated_time']:.4g} s",
            summary["status"] == "completed", "completed")
    late = sensors["t"] > settle
    fastest = float(np.nanmax(sensors[speed_sensor][late])) if late.any() else float("nan")
    at = float(sensors["t"][late][np.nanargmax(sensors[speed_sensor][late])]) if late.any() else float("nan")
    bound = checks["speed_bound"]
    c.check(f"{prefix}largest fluid speed after t = {settle} s", f"{fastest:.2f} m/s at t = {at:.3f} s",
            fastest <= bound, f"<= {bound:.2f} m/s (3 sqrt(2 g H))")
    c.check(f"{prefix}fluid particles that crossed into a wall", checks["wall_entries"], checks["wall_entries"] == 0,
            "0")
    fluid, lost = summary["particles"]["fluid"], summary["particles_lost"]
    c.check(f"{prefix}fluid lost", f"{lost} ({100 * lost / fluid:.2f}%)", lost <= 0.01 * fluid, "<= 1%")
    c.check(f"{prefix}fluid lost through a wall (the rest went over the walls)", checks["lost"]["through_walls"],
            checks["lost"]["through_walls"] == 0, "0")


def waves(t, eta, period, hysteresis, smooth=1 / 20):
    """The waves of a gauge record, counted by zero up-crossings: the record (NaN samples dropped) is smoothed by a
    centred moving average over `smooth` times the period, an up-crossing is where the smoothed record rises through
    zero after it has been below -`hysteresis` [m] and before it gets above +`hysteresis` (particle jitter makes
    spurious short waves otherwise), and each wave runs from one up-crossing to the next. Its height is the largest
    minus the smallest raw sample between them, its period the time between them. Returns (start, end, height)."""
    import numpy as np
    ok = np.isfinite(eta)
    t, eta = np.asarray(t)[ok], np.asarray(eta)[ok]
    if len(t) < 3:
        return []
    step = float(np.median(np.diff(t)))
    width = max(1, int(round(smooth * period / step)))
    smoothed = np.convolve(eta, np.ones(width) / width, mode="same")
    crossings, armed, last_zero = [], False, None
    for k in range(1, len(t)):
        if smoothed[k] < -hysteresis:
            armed = True
        if smoothed[k - 1] < 0 <= smoothed[k]:
            # where the smoothed record passes zero, by linear interpolation
            last_zero = t[k - 1] + (t[k] - t[k - 1]) * (-smoothed[k - 1]) / (smoothed[k] - smoothed[k - 1])
        if armed and smoothed[k] > hysteresis and last_zero is not None:
            crossings.append(last_zero)
            armed = False
    out = []
    for a, b in zip(crossings, crossings[1:]):
        inside = (t >= a) & (t < b)
        if inside.any():
            out.append((a, b, float(eta[inside].max() - eta[inside].min())))
    return out


def waves_between(t, eta, period, hysteresis, start, end):
    """The waves of `waves` that lie within [start, end] [s]."""
    return [w for w in waves(t, eta, period, hysteresis) if w[0] >= start and w[1] <= end]


def two_gauge(t, eta1, eta2, period, spacing, k, start, end):
    """The complex amplitudes (a_I, a_R, periods) of the waves at the frequency 1 / period running towards +x
    and towards -x at the first of two gauges `spacing` apart along +x, by Goda & Suzuki's (1976) two-gauge
    method over the whole periods of [start, end): B_1, B_2 the records' complex Fourier amplitudes (against
    exp(-i omega t), so that amplitudes from different windows compare in phase), a_I = (B_1 e^{ik d} - B_2) /
    (2 i sin kd), a_R = (B_2 - B_1 e^{-ik d}) / (2 i sin kd)."""
    import cmath
    import math
    import numpy as np
    ok = np.isfinite(eta1) & np.isfinite(eta2)
    n = int((end - start) // period)  # whole periods
    w = ok & (t >= start) & (t < start + n * period)
    omega = 2 * math.pi / period
    phase = np.exp(-1j * omega * t[w])
    b1 = 2 * np.mean((eta1[w] - eta1[w].mean()) * phase)
    b2 = 2 * np.mean((eta2[w] - eta2[w].mean()) * phase)
    s = 2j * math.sin(k * spacing)
    return (b1 * cmath.exp(1j * k * spacing) - b2) / s, (b2 - b1 * cmath.exp(-1j * k * spacing)) / s, n


def flume_gauges(case, summary, sensors, hysteresis_fraction=0.05):
    """The regular waves at each water_level gauge of a flume whose first wave maker has a period: the waves that
    lie between one period after the wave group's front reaches the gauge (x / c_g) and the return of the beach's
    reflection from the shoreline (the still water's far end, x_s: (2 x_s - x) / c_g) or the end of the run.
    Returns (theory, rows) with theory the summary's wave maker and one row per gauge: name, x, window, waves, mean
    height, mean period."""
    import numpy as np
    theory = summary["wave_makers"][0]
    period, cg, height = theory["period"], theory["group_velocity"], theory["height"]
    shore = max(block["max"][0] for block in case["geometry"]["fluid"])
    t = sensors["t"]
    rows = []
    for s in case["sensor"]:
        if s["type"] != "water_level":
            continue
        x = s["x"]
        start, end = x / cg + period, min(float(t[-1]), (2 * shore - x) / cg)
        w = waves_between(t, sensors[s["name"]], period, hysteresis_fraction * height, start, end)
        rows.append(dict(name=s["name"], x=x, start=start, end=end, waves=w,
                         height=float(np.mean([h for _, _, h in w])) if w else float("nan"),
                         period=float(np.mean([b - a for a, b, _ in w])) if w else float("nan")))
    return theory, rows


def plot_flume(path, title, sensors, theory, rows):
    """The gauges' records with their counted windows shaded and the linear theory's crest and trough marked."""
    plt = pyplot()
    fig, axes = plt.subplots(len(rows), 1, figsize=(11, 2.3 * len(rows)), sharex=True, squeeze=False)
    for ax, r in zip(axes[:, 0], rows):
        ax.plot(sensors["t"], sensors[r["name"]], lw=0.8, label=f"{r['name']} (x = {r['x']:g} m)")
        ax.axvspan(r["start"], r["end"], color="0.92", zorder=0, label="waves counted")
        for sign in (1, -1):
            ax.axhline(sign * theory["height"] / 2, color="r", ls="--", lw=0.7,
                       label=f"linear theory H = {theory['height']:.4f} m" if sign > 0 else None)
        ax.set_ylabel("elevation [m]")
        ax.legend(fontsize=7, loc="lower left", ncol=3)
        ax.set_title(f"{r['name']}: mean H = {r['height']:.4f} m over {len(r['waves'])} waves, mean T = "
                     f"{r['period']:.3f} s", fontsize=9)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def check_flume(args, case_file, name, maker, theory_facts, height_tolerance, min_ratio=None):
    """The flume checks of wave_flume and flap_flume: runs `case_file` (at l0 = 0.02 m with --quick), checks that
    the run holds and loses nothing, reports every gauge's waves, checks the mean height at WG2 against the wave
    maker's linear theory within `height_tolerance` and its period within 2%, and H(WG6) / H(WG2) against
    `min_ratio` (reported only when None); plots the gauges into the run folder as <name>.png. `maker` names the
    theory in the messages ("piston", "flap"); `theory_facts(theory)` returns the header's words on it."""
    sets = ["particles.spacing=0.02", "time.output_interval=1.0"] if args.quick else []
    case, folder = run_case(args, case_file, sets)
    summary = mps_results.read_summary(folder)
    d = mps_results.read_sensors(folder)
    theory, rows = flume_gauges(case, summary, d)
    g = {r["name"]: r for r in rows}
    title = name.replace("_", " ")
    c = Checks(f"{title}: {summary['particles']['fluid']} fluid particles, l0 = {case['particles']['spacing']} m, "
               f"dt = {case['time']['dt']} s, scheme {summary['scheme']}; {theory_facts(theory)}")
    check_run_holds(c, summary, d)
    c.check("particles lost", summary["particles_lost"], summary["particles_lost"] == 0, "0")
    for r in rows:
        c.report(f"{r['name']} (x = {r['x']:g} m): waves in [{r['start']:.2f}, {r['end']:.2f}] s, mean H, mean T",
                 f"{len(r['waves'])}, {r['height']:.4f} m, {r['period']:.3f} s")
    wg2 = g["WG2"]
    err = (wg2["height"] - theory["height"]) / theory["height"]
    c.check(f"WG2: mean H against linear {maker} theory", f"{wg2['height']:.4f} m ({100 * err:+.1f}%)",
            abs(err) <= height_tolerance, f"within {100 * height_tolerance:g}%")
    perr = (wg2["period"] - theory["period"]) / theory["period"]
    c.check(f"WG2: mean period against the {maker}'s", f"{wg2['period']:.4f} s ({100 * perr:+.2f}%)",
            abs(perr) <= 0.02, "within 2%")
    ratio = g["WG6"]["height"] / wg2["height"]
    if min_ratio is None:
        c.report("H(WG6) / H(WG2)", f"{ratio:.3f}")
    else:
        c.check("H(WG6) / H(WG2)", f"{ratio:.3f}", ratio >= min_ratio, f">= {min_ratio:g} (aim 0.95)")
    plot_flume(os.path.join(folder, f"{name}.png"),
               f"{title}, {summary['scheme']}, l0 = {case['particles']['spacing']} m, dt = {case['time']['dt']} s, "
               f"c_s = {case['pressure']['c_s']} m/s, {surface_condition(case)}", d, theory, rows)
    publish(getattr(args, "images", None), os.path.join(folder, f"{name}.png"), f"{name}.png")
    c.finish()

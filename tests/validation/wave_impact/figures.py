#!/usr/bin/python3
"""The paper's wave-impact figures (Cheng, Bellezi & Amaro Jr., section 3.1, Figs. 2 to 6) and its findings, from two
studies run with `mps study`: cases/wave_impact_wall.toml with the six schemes at dt = 2e-3 s and 2e-4 s (10 s each),
and cases/wave_flume.toml with the six schemes at 2e-3 s and O-PND and P-PND-DF-HG at 2e-4 s (the wave height
along a long flume). Writes into --out, and the plots also into --images (default docs/images: the plots
docs/validation.md shows, under the same names; with --quick only when --images is given):
  wave_impact_p1_pnd.png, wave_impact_p1_pnd_df.png, wave_impact_p1_pnd_df_hg.png   P1 against time, O- against
                                          P-, at both time steps (the paper's Figs. 2 to 4)
  wave_impact_pressure_<scheme>.png, wave_impact_pressure_<scheme>_dt2e-4.png   the pressure field at t = 6.70 s,
                                          O-PND and P-PND-DF-HG at 2e-3 and 2e-4 s, on one colour scale (Fig. 5)
  wave_impact_g1.png                      G1 for O-PND, P-PND, P-PND-DF, P-PND-DF-HG (Fig. 6)
  wave_flume_schemes.png                  H at the flume's gauges, every scheme (a gauge whose counted period is
                                          off by over 10% drawn as a cross: not a wave height)
  figures.csv, and the table printed: per scheme and dt the P1 oscillation index, the mean crest-to-trough height at
  G1 over the incident waves (between the train's arrival and the return of the wall's reflection) and over the
  last three (the standing wave), the mean peak P1 per wave, the flume's H at each gauge, its period and
  H(WG6) / H(WG2), and the wall seconds.
It then checks what the paper says: the O- schemes' P1 oscillation grows when dt is cut, the P- schemes' does not
(at most x2); P-PND-DF-HG keeps the flume's wave (H(WG6) / H(WG2) at least that of every scheme without the
corrected gradient). Hours on 2 cores; --quick
runs only dt = 2e-3 s (a smoke test), --reuse analyses existing study folders, --keep runs only what has not
completed there, --only wall or --only flume runs and draws one of the two studies (the table and figures.csv take
whatever runs of the other are in --out)."""
import csv
import os
import subprocess
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

import argparse  # noqa: E402

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--mps", default=os.path.join(v.ROOT, "build", "mps"))
p.add_argument("--out", required=True)
p.add_argument("--threads", default="", help="threads of each run (default: mps's choice)")
p.add_argument("--quick", action="store_true", help="dt = 2e-3 s only")
p.add_argument("--reuse", action="store_true")
p.add_argument("--keep", action="store_true", help="keep the runs in --out that completed, resume those that "
               "stopped with a checkpoint, and run only the others (an interrupted study goes on where it stopped)")
p.add_argument("--images", metavar="DIR", help="where the plots also go under the names docs/validation.md uses "
               "(default: docs/images; none with --quick unless given)")
p.add_argument("--no-images", action="store_true", help="write the plots into --out only")
p.add_argument("--only", choices=("wall", "flume"), help="run, draw and check only this study (the wall case's or "
               "the flume's); the other's runs in --out, if any, still fill the table")
args = p.parse_args()
WALL_PART, FLUME_PART = args.only in (None, "wall"), args.only in (None, "flume")
images = None if args.no_images else (args.images or (None if args.quick else v.IMAGES))

SCHEMES = ["O-PND", "P-PND", "O-PND-DF", "P-PND-DF", "O-PND-DF-HG", "P-PND-DF-HG"]
DTS = ["2e-3"] if args.quick else ["2e-3", "2e-4"]
WALL, FLUME = os.path.join(args.out, "wave_impact_wall"), os.path.join(args.out, "wave_flume")


def completed(folder):
    try:
        return v.mps_results.read_summary(folder)["status"] == "completed"
    except (OSError, KeyError, ValueError):
        return False


def study(case, folder, schemes, dts, sensor, extra=()):
    if args.reuse:
        return
    for dt in dts:
        if args.keep:  # an interrupted run with a checkpoint goes on from it
            for s in schemes:
                run = os.path.join(folder, f"{s}_dt{dt}")
                if not completed(run) and os.path.exists(os.path.join(run, "checkpoint.mps")):
                    cmd = [args.mps, "resume", run, *v.thread_args(args), "--quiet"]
                    print("resuming:", " ".join(cmd), flush=True)
                    subprocess.run(cmd)
        todo = [s for s in schemes if not (args.keep and completed(os.path.join(folder, f"{s}_dt{dt}")))]
        if len(todo) < len(schemes):
            print(f"kept (completed): {', '.join(f'{s}_dt{dt}' for s in schemes if s not in todo) or '-'}", flush=True)
        if not todo:
            continue
        cmd = [args.mps, "study", os.path.join(v.ROOT, case), "--schemes", ",".join(todo), "--dt", dt,
               "--sensor", sensor, "--out", folder, "--overwrite", *v.thread_args(args), "--quiet", *extra]
        print("running:", " ".join(cmd), flush=True)
        subprocess.run(cmd)


if WALL_PART:
    study("cases/wave_impact_wall.toml", WALL, SCHEMES, DTS, "P1")
if FLUME_PART:
    study("cases/wave_flume.toml", FLUME, SCHEMES, ["2e-3"], "WG2", ["--set", "time.output_interval=1.0"])
if FLUME_PART and not args.quick:
    study("cases/wave_flume.toml", os.path.join(FLUME, "small_dt"), ["O-PND", "P-PND-DF-HG"], ["2e-4"], "WG2",
          ["--set", "time.output_interval=1.0"])


def load(folder):
    if not os.path.exists(os.path.join(folder, "summary.json")):
        return None
    with open(os.path.join(folder, "case.toml"), "rb") as f:
        case = tomllib.load(f)
    return case, v.mps_results.read_summary(folder), v.mps_results.read_sensors(folder)


wall = {(s, dt): load(os.path.join(WALL, f"{s}_dt{dt}")) for s in SCHEMES for dt in DTS}
flume = {(s, "2e-3"): load(os.path.join(FLUME, f"{s}_dt2e-3")) for s in SCHEMES}
for s in ("O-PND", "P-PND-DF-HG"):
    flume[(s, "2e-4")] = load(os.path.join(FLUME, "small_dt", f"{s}_dt2e-4"))
# the wall case and the flume have the same piston (A = 0.05048 m, T = 1.3 s, depth 0.30 m): one theory
theory = next(r[1]["wave_makers"][0] for r in [*wall.values(), *flume.values()] if r is not None)
period, height = theory["period"], theory["height"]


def oscillation_index(t, x, start=1.0, window=0.2):
    """RMS of the signal minus its centred moving average over `window` [s], over t >= start (as mps study)."""
    sel = t >= start
    t, x = t[sel], x[sel]
    width = max(1, int(round(window / np.median(np.diff(t)))))
    smooth = np.convolve(x, np.ones(width) / width, mode="same")
    core = slice(width, len(x) - width)
    return float(np.sqrt(np.mean((x - smooth)[core] ** 2)))


rows = []
for (s, dt), r in wall.items():
    row = dict(scheme=s, dt=dt, status="missing")
    rows.append(row)
    f = flume.get((s, dt))
    if f is not None:
        _, fr = v.flume_gauges(*f)
        g = {x["name"]: x for x in fr}
        row.update({f"H_{k}": g[k]["height"] for k in g}, flume_period=g["WG2"]["period"],
                   flume_ratio=g["WG6"]["height"] / g["WG2"]["height"], flume_seconds=f[1]["wall_seconds"],
                   flume_status=f[1]["status"] + (f" at t = {f[1]['simulated_time']:.3g} s"
                                                  if f[1]["status"] != "completed" else ""))
    if r is None:
        continue
    case, summary, d = r
    t = d["t"]
    w = v.waves(t, d["G1"], period, 0.05 * height)
    # the incident waves: those that lie between the wave train's arrival at G1 and the return of the wall's
    # reflection (group fronts at c_g); the last three: the standing wave in front of the wall
    x_g1 = next(x["x"] for x in case["sensor"] if x["name"] == "G1")
    x_wall = max(block["max"][0] for block in case["geometry"]["fluid"])
    cg = theory["group_velocity"]
    first = [h for a, b, h in w if a >= x_g1 / cg and b <= (2 * x_wall - x_g1) / cg]
    last = [h for _, _, h in w][-3:]
    peaks = [float(d["P1"][(t >= a) & (t < b)].max()) for a, b, _ in w]
    row.update(status=summary["status"], p1_index=oscillation_index(t, d["P1"]),
               g1_first=float(np.mean(first)) if first else float("nan"),
               g1_last=float(np.mean(last)) if last else float("nan"),
               p1_peak=float(np.mean(peaks)) if peaks else float("nan"), wall_seconds=summary["wall_seconds"])
keys = ["scheme", "dt", "status", "p1_index", "g1_first", "g1_last", "p1_peak", "flume_status", "H_WG2", "H_WG4",
        "H_WG6", "flume_period", "flume_ratio", "wall_seconds", "flume_seconds"]
with open(os.path.join(args.out, "figures.csv"), "w", newline="") as f:
    writer = csv.DictWriter(f, fieldnames=keys)
    writer.writeheader()
    for r in rows:
        writer.writerow({k: r.get(k, "") for k in keys})


def fmt(x, spec):
    return format(x, spec) if isinstance(x, float) and np.isfinite(x) else "-"


print(f"\nwave impact on a wall and the flume, linear theory H = {height:.4f} m, T = {period} s")
print("| scheme | dt [s] | P1 index [Pa] | G1 H, incident [m] | G1 H, last 3 waves [m] | P1 peak per wave [Pa] | "
      "flume run | flume H WG2 / WG4 / WG6 [m] | flume T [s] | WG6/WG2 | wall s (wall, flume) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['scheme']} | {r['dt']} | {fmt(r.get('p1_index'), '.1f')} | {fmt(r.get('g1_first'), '.4f')} | "
          f"{fmt(r.get('g1_last'), '.4f')} | {fmt(r.get('p1_peak'), '.0f')} | {r.get('flume_status', '-')} | "
          f"{fmt(r.get('H_WG2'), '.4f')} / "
          f"{fmt(r.get('H_WG4'), '.4f')} / {fmt(r.get('H_WG6'), '.4f')} | {fmt(r.get('flume_period'), '.3f')} | "
          f"{fmt(r.get('flume_ratio'), '.3f')} | {fmt(r.get('wall_seconds'), '.0f')}, {fmt(r.get('flume_seconds'), '.0f')} |")

plt = v.pyplot()
_resolved = next(r[0] for r in [*wall.values(), *flume.values()] if r is not None)
settings = (f"gamma = {_resolved['pressure']['gamma']}, c_s = {_resolved['pressure']['c_s']} m/s, NPCD, "
            f"{v.surface_condition(_resolved)}")
if WALL_PART:
    for number, (o, pp) in zip((2, 3, 4), (("O-PND", "P-PND"), ("O-PND-DF", "P-PND-DF"), ("O-PND-DF-HG", "P-PND-DF-HG"))):
        fig, axes = plt.subplots(len(DTS), 1, figsize=(11, 3.2 * len(DTS)), squeeze=False, sharex=True)
        for ax, dt in zip(axes[:, 0], DTS):
            for s, style in ((o, "-"), (pp, "-")):
                if wall.get((s, dt)):
                    d = wall[(s, dt)][2]
                    ax.plot(d["t"], d["P1"], style, lw=0.6, label=s)
            if ax.lines:
                ax.legend(fontsize=8)
            else:
                ax.text(0.5, 0.5, "not run", transform=ax.transAxes, ha="center", va="center")
            ax.set_ylabel("P1 [Pa]"), ax.set_title(f"dt = {dt} s", fontsize=9)
        axes[-1, 0].set_xlabel("t [s]")
        fig.suptitle(f"wave impact on the wall (cases/wave_impact_wall.toml, reconstructed tank), P1 0.10 m above the "
                     f"floor: {o} and {pp},\nl0 = 0.01 m, {settings}", fontsize=10)
        fig.tight_layout()
        name = f"wave_impact_p1_{pp[2:].lower().replace('-', '_')}.png"
        fig.savefig(os.path.join(args.out, name), dpi=110)
        plt.close(fig)
        v.publish(images, os.path.join(args.out, name), name)
    # Fig. 5: the pressure field at t = 6.70 s, the four snapshots on one colour scale (the largest of their 99th
    # percentiles), so that the schemes and time steps compare colour for colour
    fields = [(s, dt, os.path.join(WALL, f"{s}_dt{dt}")) for dt in DTS for s in ("O-PND", "P-PND-DF-HG")]
    fields = [f for f in fields if os.path.exists(os.path.join(f[2], "particles.pvd"))]
    top = max((v.snapshot_pressure_top(folder, [6.7]) for _, _, folder in fields), default=1.0)
    for s, dt, folder in fields:
        name = f"wave_impact_pressure_{s}.png" if dt == "2e-3" else f"wave_impact_pressure_{s}_dt{dt}.png"
        v.snapshot_panels(folder, [6.7], f"wave impact on the wall (cases/wave_impact_wall.toml), {s}, dt = {dt} s,\n"
                          f"{settings}: pressure at t = 6.70 s (one colour scale for the four snapshots)",
                          os.path.join(args.out, name), xlim=(-0.1, 4.6), ylim=(-0.03, 0.55), columns=1, vmax=top)
        v.publish(images, os.path.join(args.out, name), name)
    # Fig. 6: G1
    fig, ax = plt.subplots(1, 1, figsize=(11, 3.6))
    for s in ("O-PND", "P-PND", "P-PND-DF", "P-PND-DF-HG"):
        if wall.get((s, "2e-3")):
            d = wall[(s, "2e-3")][2]
            ax.plot(d["t"], d["G1"], lw=0.8, label=s)
    for sign in (1, -1):
        ax.axhline(sign * height / 2, color="k", ls="--", lw=0.7, label=f"linear theory H = {height:.4f} m" if sign > 0 else None)
    ax.set_xlabel("t [s]"), ax.set_ylabel("elevation at G1 [m]"), ax.legend(fontsize=8, ncol=5)
    ax.set_title("wave impact on the wall (cases/wave_impact_wall.toml): elevation at G1, 2.643 m from the piston, "
                 f"dt = 2e-3 s, l0 = 0.01 m,\n{settings}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "wave_impact_g1.png"), dpi=110)
    plt.close(fig)
    v.publish(images, os.path.join(args.out, "wave_impact_g1.png"), "wave_impact_g1.png")
if FLUME_PART:
    # the flume's gauges
    fig, ax = plt.subplots(1, 1, figsize=(11, 6.5))
    for (s, dt), f in flume.items():
        if f is None:
            continue
        _, fr = v.flume_gauges(*f)
        # a gauge whose counted waves are off the wave maker's period by over 10% counted the surface's jitter or
        # merged waves, not the waves, and so do the gauges beyond it (the waves that reach them are those of the
        # same record: O-PND at 2e-4 s, whose WG6 happens to count 4 "waves" at 1.38 s): their mean H is drawn apart
        # (a cross, not joined), and the legend says so
        wave, ok_so_far = [], True
        for x in sorted(fr, key=lambda g: g["x"]):
            ok_so_far = ok_so_far and bool(abs(x["period"] / period - 1) <= 0.1)
            wave.append(ok_so_far)
        fr = sorted(fr, key=lambda g: g["x"])
        line, = ax.plot([x["x"] for x, ok in zip(fr, wave) if ok], [x["height"] for x, ok in zip(fr, wave) if ok],
                        "o-" if dt == "2e-3" else "s--",
                        label=f"{s}, dt = {dt} s" + ("" if all(wave) else " (x: not wave heights)"))
        if not all(wave):
            ax.plot([x["x"] for x, ok in zip(fr, wave) if not ok], [x["height"] for x, ok in zip(fr, wave) if not ok],
                    "x", color=line.get_color(), ms=8)
    ax.axhline(height, color="k", ls="--", lw=0.8, label="linear piston theory")
    ax.set_xlabel("x [m] (from the piston)"), ax.set_ylabel("mean wave height H [m]")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    ax.set_title(f"wave flume (cases/wave_flume.toml): the mean wave height along the flume, l0 = 0.01 m,\n{settings}"
                 "\n(x: a gauge whose counted mean period is off the wave maker's by over 10%, there or nearer the "
                 "piston: not a wave height)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "wave_flume_schemes.png"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    v.publish(images, os.path.join(args.out, "wave_flume_schemes.png"), "wave_flume_schemes.png")


if WALL_PART:
    # the wall loads per wave (issue 28; tools/loads, tools/python/wave_loads.py): the six schemes at 2e-3 s, the waves
    # between two periods after the wave front reaches the wall and the return of the piston's reflection (or the end)
    import wave_loads as wl  # noqa: E402  (tools/python is on the path through validation)

    x_wall = 4.5
    loads, load_rows = [], []
    for s in SCHEMES:
        if wall.get((s, "2e-3")) is None:
            continue
        folder = os.path.join(WALL, f"{s}_dt2e-3")
        summary = wall[(s, "2e-3")][1]
        start = x_wall / theory["group_velocity"] + 2 * period
        end = min(3 * x_wall / theory["group_velocity"], summary["simulated_time"])
        facts, d, hydrostatic, lrows, stats = wl.analyse(folder, start=start, end=end)
        wl.write_tables(folder, os.path.join(args.out, "wave_loads", f"{s}_dt2e-3"), facts, hydrostatic, lrows, stats,
                        10.0, [start, end])
        loads.append((folder, facts, d, hydrostatic, lrows, stats))
        load_rows.append((s, start, end, lrows, stats))
    if loads:
        wl.plots(os.path.join(args.out, "wave_loads"), loads, 10.0)
        v.publish(images, os.path.join(args.out, "wave_loads", "loads.png"), "wave_loads_schemes.png")
        v.publish(images, os.path.join(args.out, "wave_loads", "profile.png"), "wave_loads_profile_schemes.png")
        print("\nwall loads per wave, dt = 2e-3 s (tables in " + os.path.join(args.out, "wave_loads") + "):")
        print("| scheme | window [s] | waves | peak force raw / low-passed [N/m] | impulse [N s/m] | resultant height [m] "
              "| P1 peak raw / low-passed [Pa] |")
        print("|---|---|---|---|---|---|---|")

        def ms(stats, key, f=".1f"):
            x = stats.get(key)
            return f"{x['mean']:{f}} +/- {x['std']:{f}}" if x else "-"
        for s, start, end, lrows, stats in load_rows:
            print(f"| {s} | [{start:.2f}, {end:.2f}] | {len(lrows)} | {ms(stats, 'peak_force_raw')} / "
                  f"{ms(stats, 'peak_force')} | {ms(stats, 'impulse', '.2f')} | {ms(stats, 'resultant_height', '.3f')} | "
                  f"{ms(stats, 'peak_P1_raw', '.0f')} / {ms(stats, 'peak_P1', '.0f')} |")

c = v.Checks("the paper's findings on the wave-impact case")
by = {(r["scheme"], r["dt"]): r for r in rows}
if WALL_PART and not args.quick:
    for s in ("O-PND", "O-PND-DF", "O-PND-DF-HG"):
        growth = by[(s, "2e-4")].get("p1_index", float("nan")) / by[(s, "2e-3")].get("p1_index", float("nan"))
        c.check(f"{s}: P1 index at 2e-4 / at 2e-3 (the paper: it grows)", fmt(growth, ".2f"), growth > 1, "> 1")
    for s in ("P-PND", "P-PND-DF", "P-PND-DF-HG"):
        growth = by[(s, "2e-4")].get("p1_index", float("nan")) / by[(s, "2e-3")].get("p1_index", float("nan"))
        c.check(f"{s}: P1 index at 2e-4 / at 2e-3 (the paper: about the same)", fmt(growth, ".2f"), growth <= 2, "<= 2")
if WALL_PART:
    for r in rows:
        c.check(f"{r['scheme']} dt = {r['dt']} runs the wave-impact case to its end", r["status"],
                r["status"] == "completed", "completed")
if FLUME_PART:
    for (s, dt), f in flume.items():
        status = f[1]["status"] if f is not None else "missing"
        c.check(f"{s} dt = {dt} runs the flume to its end", status, status == "completed", "completed")
    ratio_hg = by[("P-PND-DF-HG", "2e-3")].get("flume_ratio", float("nan"))
    others = {s: by[(s, "2e-3")].get("flume_ratio", float("nan")) for s in ("O-PND", "P-PND", "O-PND-DF", "P-PND-DF")}
    finite = {s: x for s, x in others.items() if np.isfinite(x)}
    best = max(finite.values()) if finite else float("nan")
    c.check("flume: H(WG6) / H(WG2), P-PND-DF-HG against the best scheme without the corrected gradient (the paper: "
            "HG keeps the wave)", f"{fmt(ratio_hg, '.3f')} / {fmt(best, '.3f')} (" +
            ", ".join(f"{s} {fmt(x, '.3f')}" for s, x in others.items()) + ")",
            bool(np.isfinite(ratio_hg) and np.isfinite(best) and ratio_hg >= best), "P-PND-DF-HG >= the others")
c.finish()

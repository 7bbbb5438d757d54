#!/usr/bin/python3
"""Who carries still water's weight: from a run's last snapshots (positions, pressures, kinds, surface flags), the
mean over the fluid particles of -dP/dz / (rho g) by four pressure gradients computed from the same field as the
solver computes them (the neighbours that carry pressure, fluid and first-layer wall, within the gradient radius;
w = r_e / r - 1; surface particles zeroth order when the corrected form is used):
  zeroth-minimum   d / n0 sum_j (P_j - Phat_i) r_ij / r_ij^2 w_ij, Phat_i the minimum over i and its neighbours
  zeroth-own       the same with Phat_i = P_i
  corrected-minimum  C_i sum_j (P_j - Phat_i) r_ij / r_ij^2 w_ij, C_i = [sum_j w_ij r_ij r_ij^T / r_ij^2]^-1
  corrected-own    the same with Phat_i = P_i: exact for a linear field
Water on average at rest needs the run's own gradient to carry its weight (1.00). Then by layers of 2 l0 from the
floor: the particles, the surface particles among them, the run's gradient and the pressure's own (corrected,
own reference; zeroth order on the surface particles, as the run takes them), and the reference term's share
(the run's minus the own), so that one sees where the weight is held other than by the pressure's slope.
Usage: weight_budget.py RUN [RUN ...] (3D runs; the last --snapshots snapshots of each)."""
import argparse
import os
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "tools", "python"))
import mps_results  # noqa: E402

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("runs", nargs="+")
p.add_argument("--snapshots", type=int, default=5)
args = p.parse_args()
VARIANTS = ("zeroth-minimum", "zeroth-own", "corrected-minimum", "corrected-own")

for folder in args.runs:
    with open(os.path.join(folder, "case.toml"), "rb") as f:
        case = tomllib.load(f)
    l0 = case["particles"]["spacing"]
    rho, g = case["fluid"]["density"], -case["fluid"]["gravity"][-1]
    re = case["particles"].get("gradient_radius", 2.1) * l0
    dim = len(case["fluid"]["gravity"])
    # n0 of the full lattice at the gradient radius, as the solver takes it
    k = int(np.ceil(re / l0))
    grid = np.stack(np.meshgrid(*[np.arange(-k, k + 1)] * dim, indexing="ij"), -1).reshape(-1, dim) * l0
    dist = np.linalg.norm(grid, axis=1)
    inside = (dist > 0) & (dist < re)
    n0 = float((re / dist[inside] - 1).sum())
    snaps = mps_results.snapshots(folder)[-args.snapshots:]
    ratios = {v: [] for v in VARIANTS}
    layers = {}  # layer index -> [surface flag, run's -dP/dz, own -dP/dz] per particle and snapshot
    reference = case.get("pressure", {}).get("gradient_reference", "minimum")
    gradient = case.get("pressure", {}).get("gradient", "corrected")
    run_variant = f"{gradient}-{reference}"
    for _, path in snaps:
        d = mps_results.read_vtu(path)
        x, pressure, kind, surface = d["points"][:, :dim], d["pressure"], d["kind"], d["free_surface"]
        carry = kind != 2  # dummies carry no pressure
        xc, pc = x[carry], pressure[carry]
        sums = {v: [] for v in VARIANTS}
        for i in np.where(kind == 0)[0]:
            value = {}
            r = xc - x[i]
            r2 = (r * r).sum(1)
            m = (r2 < re * re) & (r2 > 0)
            rr, pj, r2m = r[m], pc[m], r2[m]
            w = re / np.sqrt(r2m) - 1
            moment = (w[:, None, None] * rr[:, :, None] * rr[:, None, :] / r2m[:, None, None]).sum(0)
            for ref_name, ref in (("minimum", min(pressure[i], pj.min())), ("own", pressure[i])):
                s = (((pj - ref) / r2m * w)[:, None] * rr).sum(0)
                zeroth = dim / n0 * s
                value[f"zeroth-{ref_name}"] = zeroth[-1]
                value[f"corrected-{ref_name}"] = zeroth[-1] if surface[i] else np.linalg.solve(moment, s)[-1]
            for v in VARIANTS:
                sums[v].append(value[v])
            own = value["corrected-own" if gradient == "corrected" else "zeroth-own"]
            layers.setdefault(int(x[i, -1] // (2 * l0)), []).append((surface[i], -value[run_variant] / (rho * g),
                                                                     -own / (rho * g)))
        for v in VARIANTS:
            ratios[v].append(-float(np.mean(sums[v])) / (rho * g))
    print(f"{folder}: the run's gradient {run_variant}; mean -dP/dz / (rho g) over the fluid at t = "
          + ", ".join(f"{t:g}" for t, _ in snaps) + " s")
    for v in VARIANTS:
        print(f"  {v:18s} {np.mean(ratios[v]):.3f}  ({', '.join(f'{a:.3f}' for a in ratios[v])})")
    print("  by layer (mean -dP/dz / (rho g) of each layer's particles; the reference term's share is the run's "
          "minus the own):")
    for k in sorted(layers):
        a = np.array(layers[k], dtype=float)
        print(f"    z {2 * k * l0:.3f} to {2 * (k + 1) * l0:.3f} m: {len(a) / len(snaps):6.0f} particles "
              f"({100 * a[:, 0].mean():3.0f}% surface), the run's {a[:, 1].mean():.3f}, the pressure's own "
              f"{a[:, 2].mean():.3f}, the reference term {a[:, 1].mean() - a[:, 2].mean():+.3f}")

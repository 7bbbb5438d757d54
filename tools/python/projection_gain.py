#!/usr/bin/python3
"""The gain of the divergence-free projection on a run's particle snapshots (docs/validation.md, "What threw
particles out of the dam break").

The divergence-free source terms solve L P = k rho / dt D u* and correct u = u* - dt / rho G P, so that the
divergence left after the correction is (I - k K) D u*, with K = D G L^-1: D the divergence (radius 2.1 l0), G the
pressure gradient (2.1 l0, consistent form; the high-order one with --corrected), L the PPE Laplacian (4 l0) on the
unknowns, Dirichlet on the free surface, dummies left out, only fluid particles moved. k = 1 for the original DF
term (rho / dt) and k = C_r = c_s dt / l0 for the proposed one (rho c_s / l0). A projection applied every step
shrinks a mode of K only if k lambda < 2; the script prints the largest real eigenvalues of K per snapshot.

    /usr/bin/python3 tools/python/projection_gain.py RUN_DIR [--every N] [--corrected] [--divergence-radius R]

Needs numpy and scipy (python3-numpy, python3-scipy; tools/setup installs them)."""
import argparse
import os
import sys
import tomllib

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mps_results  # noqa: E402


def lattice_reference(radius):
    """n0 and lambda (in l0^2) of a fully surrounded particle of the square lattice, radius in l0."""
    n, s = 0.0, 0.0
    reach = int(np.ceil(radius)) + 1
    for a in range(-reach, reach + 1):
        for b in range(-reach, reach + 1):
            r = np.hypot(a, b)
            if 0 < r < radius:
                w = radius / r - 1
                n, s = n + w, s + r * r * w
    return n, s / n


def pair_operator(x, pairs, radius, l0, scale, accept):
    """Matrices (x and y components) of scale * sum_j (f_j - f_i) r_ij / |r_ij|^2 w_ij over accepted pairs."""
    n = len(x)
    i, j = pairs[:, 0], pairs[:, 1]
    keep = accept[i] & accept[j]
    i, j = i[keep], j[keep]
    rij = x[j] - x[i]
    r2 = (rij ** 2).sum(1)
    r = np.sqrt(r2)
    c = ((radius * l0 / r - 1) / r2)[:, None] * rij * scale
    rows, cols = np.r_[i, i, j, j], np.r_[j, i, i, j]
    vals = np.r_[c, -c, -c, c]
    return [sp.coo_matrix((vals[:, k], (rows, cols)), shape=(n, n)).tocsr() for k in range(2)]


def gain(path, l0, compressibility, corrected=False, divergence_radius=2.1, how_many=4):
    """The largest real eigenvalues of K for one snapshot; `compressibility` is alpha rho / dt^2 [m^-2]."""
    d = mps_results.read_vtu(path)
    x, kind = d["points"][:, :2], d["kind"]
    n = len(x)
    carrier, fluid = kind != 2, kind == 0
    unknown = carrier & (d["free_surface"] == 0)
    n0_2, _ = lattice_reference(2.1)
    n0_4, lam = lattice_reference(4.0)
    n0_div, _ = lattice_reference(divergence_radius)
    tree = cKDTree(x)
    # L: 2d / (lambda n0) sum_j (P_j - P_i) w_ij over pressure carriers (4 l0)
    p4 = tree.query_pairs(4.0 * l0, output_type="ndarray")
    i, j = p4[:, 0], p4[:, 1]
    keep = carrier[i] & carrier[j]
    i, j = i[keep], j[keep]
    w = 4.0 / (lam * l0 * l0 * n0_4) * (4.0 * l0 / np.linalg.norm(x[j] - x[i], axis=1) - 1)
    diagonal = np.zeros(n)
    np.add.at(diagonal, i, w)
    np.add.at(diagonal, j, w)
    diagonal += compressibility
    L = sp.coo_matrix((np.r_[w, w, -diagonal], (np.r_[i, j, np.arange(n)], np.r_[j, i, np.arange(n)])),
                      shape=(n, n)).tocsr()
    # G at fluid particles (pressure carriers, 2.1 l0), consistent form; corrected: C_i times the sum where the
    # moment matrix passes the solver's eigenvalue test (0.85 n0 / d), zeroth order elsewhere
    p2 = tree.query_pairs(2.1 * l0, output_type="ndarray")
    Gx, Gy = pair_operator(x, p2, 2.1, l0, 1.0, carrier)
    if corrected:
        i, j = p2[:, 0], p2[:, 1]
        keep = carrier[i] & carrier[j]
        i, j = i[keep], j[keep]
        rij = x[j] - x[i]
        r2 = (rij ** 2).sum(1)
        wr = (2.1 * l0 / np.sqrt(r2) - 1) / r2
        M = np.zeros((n, 2, 2))
        for a in range(2):
            for b in range(2):
                np.add.at(M[:, a, b], i, wr * rij[:, a] * rij[:, b])
                np.add.at(M[:, a, b], j, wr * rij[:, a] * rij[:, b])
        lowest = np.linalg.eigvalsh(M)[:, 0]
        use = fluid & (lowest >= 0.85 * n0_2 / 2)
        C = np.zeros((n, 2, 2))
        C[use] = np.linalg.inv(M[use])
        C[~use] = np.eye(2) * 2 / n0_2
        Gx, Gy = (sp.diags(C[:, 0, 0]) @ Gx + sp.diags(C[:, 0, 1]) @ Gy,
                  sp.diags(C[:, 1, 0]) @ Gx + sp.diags(C[:, 1, 1]) @ Gy)
    else:
        Gx, Gy = Gx * (2 / n0_2), Gy * (2 / n0_2)
    moved = sp.diags(fluid.astype(float))
    Dx, Dy = pair_operator(x, tree.query_pairs(divergence_radius * l0, output_type="ndarray"), divergence_radius,
                           l0, 2 / n0_div, np.ones(n, dtype=bool))
    DG = Dx @ moved @ Gx + Dy @ moved @ Gy
    u = np.where(unknown)[0]
    factor = spl.splu(L[u][:, u].tocsc())
    K = spl.LinearOperator((len(u), len(u)), matvec=lambda v: DG[u][:, u] @ factor.solve(v), dtype=float)
    values = spl.eigs(K, k=how_many, which="LR", tol=1e-6, maxiter=20000, return_eigenvectors=False)
    return np.sort(values.real)[::-1]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir")
    p.add_argument("--every", type=int, default=5, help="analyse every N-th snapshot (default 5)")
    p.add_argument("--corrected", action="store_true", help="the high-order gradient (the -HG schemes)")
    p.add_argument("--divergence-radius", type=float, default=2.1, help="in l0 (default 2.1, the paper's)")
    args = p.parse_args()
    with open(os.path.join(args.run_dir, "case.toml"), "rb") as f:
        case = tomllib.load(f)
    l0 = case["particles"]["spacing"]
    dt = case["time"]["dt"]
    c_r = case["pressure"]["c_s"] * dt / l0
    compressibility = case["pressure"]["alpha"] * case["fluid"]["density"] / dt ** 2
    largest = []
    for t, path in mps_results.snapshots(args.run_dir)[args.every::args.every]:
        values = gain(path, l0, compressibility, args.corrected, args.divergence_radius)
        largest.append(values[0])
        print(f"t = {t:.3f} s: largest eigenvalues of K {np.round(values, 3).tolist()}", flush=True)
    if largest:
        print(f"largest over the run: {max(largest):.3f} (median {np.median(largest):.3f}); "
              f"times C_r = {c_r:.3f} (the proposed DF term): {c_r * max(largest):.3f}; a projection applied every "
              f"step grows a mode when k lambda > 2")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Benchmark (not a test): the formation factor of a segmented image by a direct solve of its voxels.

Finite-volume Laplace solve of the pore voxels (unit conductance per open voxel face, insulated
solid, half a voxel from the face layer to each isobaric face), optionally with every voxel split
N x N x N (the same staircase, solved finer): F = A / (I L) for unit potential drop, A and L the
image's cross-section and length. Only the face-connected clusters that touch both faces carry
current; the others are dropped. Solved with pyamg (smoothed aggregation + CG, residual 1e-11)
where it is installed, else with a sparse direct solve (fine to ~1e5 unknowns). The reference the
network's formation factor is checked against in bench/archive/2026-12-24-network-rock.md (it
moves by -6 ... -10 % from N = 1 to 2).
Usage: formation_factor.py IMAGE.raw NZ,NY,NX [N]   (uint8, nonzero = pore; needs numpy, scipy,
optionally pyamg, e.g. ~/venv-pnm/bin/python). Prints F along x, y, z.
"""
import sys

import numpy as np
import scipy.ndimage as ndi
import scipy.sparse as sp
import scipy.sparse.linalg as spl

try:
    import pyamg
except ImportError:
    pyamg = None


def formation_factor(pore, axis):
    """F along `axis` (0 = z, 1 = y, 2 = x of the [z, y, x] array)."""
    m = np.moveaxis(pore, axis, 0)
    labels, _ = ndi.label(m)
    spanning = np.intersect1d(np.unique(labels[0]), np.unique(labels[-1]))
    m = np.isin(labels, spanning[spanning > 0])
    idx = -np.ones(m.shape, np.int64)
    idx[m] = np.arange(m.sum())
    n = int(m.sum())
    rows, cols, vals = [], [], []
    diag = np.zeros(n)
    for k in range(3):
        lo = [slice(None)] * 3
        hi = [slice(None)] * 3
        lo[k], hi[k] = slice(0, -1), slice(1, None)
        a, b = idx[tuple(lo)], idx[tuple(hi)]
        open_face = (a >= 0) & (b >= 0)
        a, b = a[open_face], b[open_face]
        rows += [a, b]
        cols += [b, a]
        vals += [-np.ones(len(a))] * 2
        np.add.at(diag, a, 1.0)
        np.add.at(diag, b, 1.0)
    inlet, outlet = idx[0][m[0]], idx[-1][m[-1]]
    rhs = np.zeros(n)
    np.add.at(diag, inlet, 2.0)
    rhs[inlet] += 2.0
    np.add.at(diag, outlet, 2.0)
    a = sp.csr_matrix(
        (np.concatenate(vals + [diag]), (np.concatenate(rows + [np.arange(n)]), np.concatenate(cols + [np.arange(n)]))),
        shape=(n, n),
    )
    if pyamg is not None:
        phi = pyamg.smoothed_aggregation_solver(a).solve(rhs, tol=1e-11, accel="cg")
    else:
        phi = spl.spsolve(a.tocsc(), rhs)
    current = (2.0 * (1.0 - phi[inlet])).sum()
    return m.shape[1] * m.shape[2] / (current * m.shape[0])


def main():
    path, shape = sys.argv[1], tuple(int(v) for v in sys.argv[2].split(","))
    split = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    pore = np.fromfile(path, np.uint8).reshape(shape) != 0
    pore = pore.repeat(split, 0).repeat(split, 1).repeat(split, 2)
    f = [formation_factor(pore, a) for a in (2, 1, 0)]
    print(f"{path}, voxels split {split}^3: F x / y / z = {f[0]:.3f} / {f[1]:.3f} / {f[2]:.3f}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Benchmark (not a test): does the per-conduit electrical check explain the network's formation factor?

Reads the CSV of `poresph network IMAGE --electrical-check PREFIX` (PREFIX_<axis>_electrical.csv:
every throat and face contact with the network's and the direct voxel solve's conductance) and
solves the network of those conduits four ways: with the network's conductances (its own F), with
the direct ones wherever the direct solve defines one (the network's elsewhere), and with the
direct ones on the throats only or on the face contacts only. If the per-conduit direct
conductances are the whole story, the second F is the direct voxel solve's F.
Usage: electrical_closure.py CSV NZ,NY,NX AXIS VOXEL_M   (needs numpy, e.g. ~/venv-pnm/bin/python).
"""
import csv
import sys

import numpy as np


def formation_factor(rows, pick, dims, axis, h):
    """F = A / (I L) of the conduits' network, conductances `pick(row)` in m (unit conductivity)."""
    pores = sorted({int(r[k]) for r in rows for k in ("pore1", "pore2") if r[k]})
    idx = {p: i for i, p in enumerate(pores)}
    n = len(pores)
    a, b = np.zeros((n, n)), np.zeros(n)
    gs = [pick(r) for r in rows]
    for r, g in zip(rows, gs):
        if r["conduit"] == "throat":
            i, j = idx[int(r["pore1"])], idx[int(r["pore2"])]
            a[i, i] += g
            a[j, j] += g
            a[i, j] -= g
            a[j, i] -= g
        else:
            i = idx[int(r["pore2"] or r["pore1"])]
            a[i, i] += g
            if r["conduit"] == "inlet":
                b[i] += g
    phi = np.linalg.solve(a + 1e-14 * np.eye(n) * a.diagonal().max(), b)
    current = sum(g * (1.0 - phi[idx[int(r["pore2"])]]) for r, g in zip(rows, gs) if r["conduit"] == "inlet")
    nz, ny, nx = dims
    length = {"x": nx, "y": ny, "z": nz}[axis]
    section = nx * ny * nz / length
    # A = section h², L = length h, I in m for the unit drop.
    return section * h / (current * length)


def main():
    path, dims, axis, h = sys.argv[1], [int(v) for v in sys.argv[2].split(",")], sys.argv[3], float(sys.argv[4])
    rows = list(csv.DictReader(open(path)))

    def net(r):
        return float(r["network_g_m"])

    def direct(r):
        return float(r["direct_g_m"]) if r["direct_g_m"] else net(r)

    def throats(r):
        return direct(r) if r["conduit"] == "throat" else net(r)

    def faces(r):
        return direct(r) if r["conduit"] != "throat" else net(r)

    f = [formation_factor(rows, p, dims, axis, h) for p in (net, direct, throats, faces)]
    print(f"{path}: F of the conduits: network's {f[0]:.3f}; with the direct conductances {f[1]:.3f}, "
          f"on the throats only {f[2]:.3f}, on the face contacts only {f[3]:.3f}")


if __name__ == "__main__":
    main()

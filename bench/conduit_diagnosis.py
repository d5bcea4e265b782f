#!/usr/bin/env python3
"""Benchmark (not a test): which of the network's conduits carry its error against the converged
direct solve, and does the per-conduit picture account for the network's k?

Reads the conduit table of `cargo run --release -p poresph-network --example conduit_table --
IMAGE NZ,NY,NX TABLE.csv` and two or more per-conduit tables of `poresph compare IMAGE --axis A
--models network,lbm --refine N --csv PREFIX_N` (PREFIX_N_<axis>_lbm_throats.csv), one per lattice
level N. Each conduit's direct conductance is extrapolated from the two finest levels at order 1,
g(N) = g∞ + C/N (the observed order of k on these crops is 1.07-1.17,
bench/archive/2026-12-24-network-shared-sections.md).
Prints, per class of conduit (throat or face contact; open or narrowing; equal-area diameter;
size ratio), the direct flow share and the flow-weighted geometric mean of network / direct at
the finest level and network / extrapolated; then the closure: the network's k solved with its
own conductances, with the direct ones (finest level, extrapolated) on every conduit the direct
solve resolves, on the throats only and on the face contacts only.
The direct face-contact conductance is taken between the pore's mean pressure and the mean over
its voxels in the face layer (`poresph compare`), half a voxel short of the face plane the
network's is taken to.
Then, one conduit at a time, the conduits whose extrapolated direct conductance in place of the
network's moves k the most (what limits this crop-axis).
With `el:CSV` (the PREFIX_<axis>_electrical.csv of `poresph network IMAGE --electrical-check
PREFIX`, same image and axis), also the electrical bound on any model that gets each conduit's
geometry right and keeps the network's own hydraulic-to-electrical ratio: k with
g = g_e(direct voxel solve) × g/g_e(network) on every conduit the electrical check resolves, on
the throats only and on the face contacts only; and per class the current-weighted network /
direct electrical conductance and the flow-weighted direct hydraulic-to-electrical ratio over
the network's (1 where the network's hydraulic error is all geometry).
Usage: conduit_diagnosis.py TABLE.csv NZ,NY,NX AXIS VOXEL_M N1:CSV1 N2:CSV2 [...] [el:CSV]
(needs numpy, e.g. ~/venv-pnm/bin/python).
"""
import collections
import csv
import math
import sys

import numpy as np


def key(row):
    """A conduit's key in the conduit table."""
    return ("throat", int(row["id"])) if row["kind"] == "throat" else ("face", int(row["p1"]), row["id"])


def direct(path, axis, h):
    """{conduit key: (direct conductance in voxel³, |direct flow fraction|)} of a compare CSV."""
    out = {}
    for r in csv.DictReader(open(path)):
        if not r["direct_size_factor_m3"]:
            continue
        if r["conduit"] == "throat":
            k = ("throat", int(r["throat"]))
        else:
            k = ("face", int(r["pore1"] or r["pore2"]), axis + ("-" if r["conduit"] == "inlet" else "+"))
        out[k] = (float(r["direct_size_factor_m3"]) / h**3, abs(float(r["direct_flow_fraction"])))
    return out


def electrical(path, axis, h):
    """{conduit key: (network g_e, direct g_e) in voxels, |direct current fraction|} of an
    electrical-check CSV (the conduits the direct solve resolves)."""
    out = {}
    for r in csv.DictReader(open(path)):
        if not r["direct_g_m"] or float(r["direct_g_m"]) <= 0:
            continue
        if r["conduit"] == "throat":
            k = ("throat", int(r["throat"]))
        else:
            k = ("face", int(r["pore1"] or r["pore2"]), axis + ("-" if r["conduit"] == "inlet" else "+"))
        out[k] = ((float(r["network_g_m"]) / h, float(r["direct_g_m"]) / h), abs(float(r["direct_current_fraction"])))
    return out


def permeability_md(rows, dims, axis, h, pick):
    """k (mD) of the network of `rows` along `axis`, conductances `pick(row)` (voxel³, μ = 1),
    faces at 1 and 0."""
    pores = sorted({int(r["p1"]) for r in rows} | {int(r["p2"]) for r in rows if r["kind"] == "throat"})
    idx = {p: i for i, p in enumerate(pores)}
    a, b = np.zeros((len(pores), len(pores))), np.zeros(len(pores))
    inlet = []
    for r in rows:
        if r["kind"] == "face" and r["axis"] != axis:
            continue
        g = pick(r)
        if r["kind"] == "throat":
            i, j = idx[int(r["p1"])], idx[int(r["p2"])]
            a[i, i] += g
            a[j, j] += g
            a[i, j] -= g
            a[j, i] -= g
        else:
            i = idx[int(r["p1"])]
            a[i, i] += g
            if r["id"].endswith("-"):
                b[i] += g
                inlet.append((i, g))
    # Pores cut off from both faces float; a tiny diagonal keeps the matrix regular.
    a += np.eye(len(pores)) * 1e-14 * a.diagonal().max()
    phi = np.linalg.solve(a, b)
    q = sum(g * (1.0 - phi[i]) for i, g in inlet)
    nz, ny, nx = dims
    length = {"x": nx, "y": ny, "z": nz}[axis]
    return q * length / (nz * ny * nx / length) * h * h / 9.869233e-16


def diameter_class(area):
    d = 2.0 * math.sqrt(area / math.pi)
    return next(f"d < {lim}" for lim in (2, 3, 5, 8, math.inf) if d < lim)


def class_of(row):
    """A conduit's class: throat or face, open or narrowing."""
    return f"{row['kind']} {'open' if row['open'] == '1' else 'narrowing'}"


def ratio_class(rho):
    return next(f"rho < {lim}" for lim in (0.3, 0.5, 0.75, math.inf) if rho < lim)


def main():
    table, dims, axis, h = sys.argv[1], tuple(int(s) for s in sys.argv[2].split(",")), sys.argv[3], float(sys.argv[4])
    el = next((electrical(a[3:], axis, h) for a in sys.argv[5:] if a.startswith("el:")), None)
    levels = [(int(a.split(":")[0]), direct(a.split(":", 1)[1], axis, h)) for a in sys.argv[5:] if not a.startswith("el:")]
    (n1, coarse), (n2, fine) = levels[-2], levels[-1]
    rows = [r for r in csv.DictReader(open(table)) if r["kind"] == "throat" or r["axis"] == axis]
    ext = {}
    for k, (g, _) in fine.items():
        if k in coarse:
            e = (n2 * g - n1 * coarse[k][0]) / (n2 - n1)
            if e > 0:
                ext[k] = e
    classes = collections.defaultdict(lambda: [0.0, 0.0, 0.0, 0])
    for r in rows:
        k = key(r)
        if k not in ext or float(r["g"]) <= 0:
            continue
        g, (gf, w) = float(r["g"]), fine[k]
        area = float(r["area"])
        ends = ("ap1",) if r["kind"] == "face" else ("ap1", "ap2")
        rho = min(math.sqrt(area / max(float(r[e]), area)) for e in ends)
        kind = r["kind"]
        for c in ("all", kind, class_of(r),
                  f"{kind} {diameter_class(area)}", f"{kind} {ratio_class(rho)}"):
            e = classes[c]
            e[0] += w * math.log(g / gf)
            e[1] += w * math.log(g / ext[k])
            e[2] += w
            e[3] += 1
    print(f"| class | conduits | direct flow share | network / direct N = {n2} | network / extrapolated |")
    print("|---|---|---|---|---|")
    total = classes["all"][2]
    for c in sorted(classes, key=lambda c: (c != "all", c)):
        s_fine, s_ext, w, n = classes[c]
        print(f"| {c} | {n} | {w / total:.3f} | {math.exp(s_fine / w):.3f} | {math.exp(s_ext / w):.3f} |")

    def with_direct(source, kinds):
        return lambda r: source.get(key(r), float(r["g"])) if r["kind"] in kinds else float(r["g"])

    fine_g = {k: g for k, (g, _) in fine.items()}
    print()
    print(f"| network k along {axis} with | k (mD) |")
    print("|---|---|")
    print(f"| its own conductances | {permeability_md(rows, dims, axis, h, lambda r: float(r['g'])):.1f} |")
    for name, source in ((f"direct N = {n2}", fine_g), ("extrapolated", ext)):
        for kinds, where in ((("throat", "face"), "every conduit"), (("throat",), "throats"), (("face",), "face contacts")):
            k = permeability_md(rows, dims, axis, h, with_direct(source, kinds))
            print(f"| {name} on {where} | {k:.1f} |")
    if el is not None:
        scaled = {key(r): el[key(r)][0][1] * float(r["g"]) / el[key(r)][0][0] for r in rows if key(r) in el}
        for kinds, where in ((("throat", "face"), "every conduit"), (("throat",), "throats"), (("face",), "face contacts")):
            k = permeability_md(rows, dims, axis, h, with_direct(scaled, kinds))
            print(f"| g_e direct × g/g_e network on {where} | {k:.1f} |")

    k0 = permeability_md(rows, dims, axis, h, lambda r: float(r["g"]))
    moves = []
    for row in rows:
        if key(row) in ext:
            k = permeability_md(rows, dims, axis, h, lambda r: ext[key(r)] if r is row else float(r["g"]))
            moves.append((k / k0 - 1.0, row))
    moves.sort(key=lambda m: -abs(m[0]))
    print()
    print("| conduit (pores) | class | section (voxel²) | network / extrapolated | k with its extrapolated g alone |")
    print("|---|---|---|---|---|")
    for dk, r in moves[:8]:
        pores = f"{r['p1']}–{r['p2']}" if r["kind"] == "throat" else r["p1"]
        print(f"| {r['kind']} {r['id']} ({pores}) | {class_of(r)} | {float(r['area']):.0f} | "
              f"{float(r['g']) / ext[key(r)]:.2f} | {100 * dk:+.1f} % |")

    if el is not None:
        # Per class: electrical network / direct (current-weighted), and where the hydraulic
        # direct conductance is known, the direct hydraulic-to-electrical ratio over the
        # network's (flow-weighted): 1 where the network's hydraulic error is all geometry.
        sums = collections.defaultdict(lambda: [0.0, 0.0, 0.0, 0.0])
        for r in rows:
            if key(r) in el:
                (gn, gd), w = el[key(r)]
                for c in ("all", class_of(r)):
                    e = sums[c]
                    e[0] += w * math.log(gn / gd)
                    e[1] += w
                    if key(r) in ext:
                        wf = fine[key(r)][1]
                        e[2] += wf * math.log((ext[key(r)] / gd) / (float(r["g"]) / gn))
                        e[3] += wf
        print()
        print("| class | network / direct, electrical (current-weighted) | hydraulic / electrical, extrapolated direct over network (flow-weighted) |")
        print("|---|---|---|")
        for c in sorted(sums, key=lambda c: (c != "all", c)):
            e = sums[c]
            ratio = f"{math.exp(e[2] / e[3]):.3f}" if e[3] > 0 else "—"
            print(f"| {c} | {math.exp(e[0] / e[1]):.3f} | {ratio} |")


if __name__ == "__main__":
    main()

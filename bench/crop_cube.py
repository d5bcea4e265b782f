#!/usr/bin/env python3
"""Benchmark helper (not a test): cut the cube [z0:z0+n]³ out of a cubic uint8 raw volume and
write it as a raw file with a JSON sidecar (dims, dtype, voxel size in metres, pore value 1, a
note on where the crop comes from).
Usage: crop_cube.py SRC.raw N_SRC Z0 N DST_STEM VOXEL_M NOTE  (writes DST_STEM.raw, DST_STEM.json)
"""
import json
import sys


def main():
    src, n_src, z0, n, dst, h, note = sys.argv[1:8]
    n_src, z0, n, h = int(n_src), int(z0), int(n), float(h)
    data = open(src, "rb").read()
    if len(data) != n_src ** 3 or z0 < 0 or z0 + n > n_src:
        sys.exit(f"crop_cube: {src}: {len(data)} bytes, not a {n_src}³ volume holding [{z0}:{z0 + n}]³")
    vol = bytearray()
    for z in range(z0, z0 + n):
        for y in range(z0, z0 + n):
            i = (z * n_src + y) * n_src + z0
            vol += data[i:i + n]
    open(f"{dst}.raw", "wb").write(vol)
    json.dump({"dims": [n, n, n], "dtype": "uint8", "voxel_size_m": h, "pore_value": 1, "crop": note},
              open(f"{dst}.json", "w"))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Reference timing for `poresph pores`: 26-connected labeling of the pore phase of a raw volume
with scipy.ndimage.label or cc3d (connected-components-3d).

Usage: label_python.py IMAGE.raw {scipy,cc3d}
Reads dims / dtype / pore_value from the JSON sidecar <stem>.json, like poresph does, and prints
one line: tool, component count, seconds for load+mask and for labeling.
Set up once (outside the repo):
    python3 -m venv /work/venv-label && /work/venv-label/bin/pip install numpy scipy connected-components-3d
"""
import json
import sys
import time
from pathlib import Path

import numpy as np


def main() -> None:
    image, tool = Path(sys.argv[1]), sys.argv[2]
    side = json.loads(image.with_suffix(".json").read_text())
    t0 = time.perf_counter()
    vol = np.fromfile(image, dtype=np.dtype(side.get("dtype", "uint8"))).reshape(side["dims"])
    mask = vol == side["pore_value"]
    t1 = time.perf_counter()
    if tool == "scipy":
        from scipy import ndimage

        _, n = ndimage.label(mask, structure=np.ones((3, 3, 3), dtype=bool))
    elif tool == "cc3d":
        import cc3d

        _, n = cc3d.connected_components(mask, connectivity=26, return_N=True)
    else:
        sys.exit(f"unknown tool {tool!r} (scipy or cc3d)")
    t2 = time.perf_counter()
    print(f"{tool}: {n} components, load+mask {t1 - t0:.3f} s, label {t2 - t1:.3f} s")


if __name__ == "__main__":
    main()

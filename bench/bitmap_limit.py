"""How long the largest bitmap the limit accepts takes to read, and its peak memory.

Run by hand: ``python bench/bitmap_limit.py``. Writes 4096 x 4096 noise PNGs (RGB,
RGBA, 8-bit grey; the most pixels bitmap.MAX_PIXELS accepts) and, for each, runs
one process that turns it into a target grid at 800 x 600 px, m = 25, printing
its time and the process's peak memory (getrusage), next to a process that only
imports the package.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

from afterimage_video.shapes.bitmap.bitmap import MAX_PIXELS

CHILD = """
import resource, sys, time
from pathlib import Path
from afterimage_video.grid import Geometry
from afterimage_video.shapes.target import ImageTarget, target_layer
start = time.perf_counter()
if sys.argv[1] != "-":
    target_layer(ImageTarget(Path(sys.argv[1])), Geometry(), 3)
seconds = time.perf_counter() - start
print(f"{seconds:.2f} s, peak {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
"""


MAKE = """
import sys
import numpy as np
from PIL import Image
side, folder = int(sys.argv[1]), sys.argv[2]
noise = np.random.default_rng(1).integers(0, 256, size=(side, side, 4), dtype=np.uint8)
Image.fromarray(noise[..., :3], "RGB").save(f"{folder}/RGB.png")
Image.fromarray(noise, "RGBA").save(f"{folder}/RGBA.png")
Image.fromarray(noise[..., 0], "L").save(f"{folder}/L.png")
"""


def main() -> None:
    side = int(MAX_PIXELS**0.5)
    folder = Path(tempfile.mkdtemp())
    # Made by a process of its own: Linux keeps a process's peak memory across exec, so
    # the measuring processes are started by this small one.
    subprocess.run([sys.executable, "-c", MAKE, str(side), str(folder)], check=True)
    print(f"{'imports only':<24}", run("-"))
    for mode in ("RGB", "RGBA", "L"):
        print(f"{f'{side} x {side} {mode} PNG':<24}", run(str(folder / f"{mode}.png")))


def run(argument: str) -> str:
    done = subprocess.run(
        [sys.executable, "-c", CHILD, argument], check=True, capture_output=True, text=True
    )
    return done.stdout.strip()


if __name__ == "__main__":
    main()

"""The cost of the Python layer: a prepared Renderer's frames against `layerlens bench`'s.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/bench_overhead.py CT.nii.gz [build/bin/layerlens]

Prints the CLI's median frame time, the Python median wall time per render() call and, the
number that does not depend on machine load, the median of (wall - the frame's own time).
"""
import json
import statistics
import subprocess
import sys
import time

import layerlens as ll

N = 12
SIZE = (256, 256)


def main(path: str, exe: str) -> None:
    cli = json.loads(subprocess.run([exe, "--quiet", "bench", path, "--tf", "ct-head", "--size", f"{SIZE[0]}x{SIZE[1]}",
                                     "--frames", str(N), "--json"], capture_output=True, text=True, check=True).stdout)
    r = ll.Renderer(ll.read(path), "ct-head")
    r.render("anterior", SIZE)  # warm-up: gradients, tables
    wall, over = [], []
    for i in range(N):
        t0 = time.perf_counter()
        img = r.render("anterior", SIZE, azimuth=360.0 * i / N)
        w = (time.perf_counter() - t0) * 1e3
        wall.append(w)
        over.append(w - img.stats["ms"])
    print(f"layerlens bench median {cli['median_ms']:.2f} ms; Renderer.render median {statistics.median(wall):.2f} ms; "
          f"Python overhead per call {statistics.median(over):.3f} ms")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "build/bin/layerlens")

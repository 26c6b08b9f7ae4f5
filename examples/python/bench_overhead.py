"""The cost of the Python layer: a prepared Renderer's frames against `layerlens bench`'s.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/bench_overhead.py CT.nii.gz \
        [--exe build/bin/layerlens] [--rounds 6] [--frames 24] [--size 512x512] [--step 0.5] [--threads 0]

Both sides render the same turntable (frame i at azimuth 360 i / N, ct-head, bench's defaults
otherwise) with the same size, step and threads. The rounds interleave: a `layerlens bench
--json` run, then N frames of one prepared Renderer in this process (the order swaps every round),
so that a busy machine slows both alike. Per round it takes the CLI's median frame time
(`median_ms`) and CPU time per frame (`cpu_ms_per_frame`, all threads), and for Python the median
wall time of a `Renderer.render()` call (argument handling, the frame, the returned Image) and
its CPU time per frame (process CPU time over the N calls). It prints the ratios of the medians
over rounds, the median of the per-round ratios, and the Python layer's own cost, the median of
(wall time of the call - the frame's time inside the renderer), which does not depend on load.
"""
import argparse
import json
import platform
import statistics
import subprocess
import sys
import time

import layerlens as ll


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def cli_round(a, size: str) -> dict:
    cmd = [a.exe, "--quiet", "--threads", str(a.threads), "bench", a.volume, "--tf", "ct-head", "--size", size,
           "--step", str(a.step), "--frames", str(a.frames), "--warmup", "1", "--json"]
    return json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)


def python_round(r: ll.Renderer, a, wh) -> dict:
    wall, inner = [], []
    cpu0 = time.process_time()
    for i in range(a.frames):
        t0 = time.perf_counter()
        img = r.render("anterior", wh, azimuth=360.0 * i / a.frames, step=a.step)
        wall.append((time.perf_counter() - t0) * 1e3)
        inner.append(img.stats["ms"])
    cpu = (time.process_time() - cpu0) * 1e3 / a.frames
    return {"median_ms": statistics.median(wall), "cpu_ms_per_frame": cpu,
            "layer_ms": statistics.median(w - f for w, f in zip(wall, inner))}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("volume")
    p.add_argument("--exe", default="build/bin/layerlens")
    p.add_argument("--rounds", type=int, default=6)
    p.add_argument("--frames", type=int, default=24)
    p.add_argument("--size", default="512x512")
    p.add_argument("--step", type=float, default=0.5)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    a = p.parse_args()
    w, h = (int(v) for v in a.size.lower().split("x"))

    r = ll.Renderer(ll.read(a.volume), "ct-head", threads=a.threads)
    r.render("anterior", (w, h), step=a.step)  # warm-up, as bench's --warmup 1
    rounds = []
    for k in range(a.rounds):
        order = ("cli", "py") if k % 2 == 0 else ("py", "cli")
        got = {}
        for side in order:
            got[side] = cli_round(a, f"{w}x{h}") if side == "cli" else python_round(r, a, (w, h))
        rounds.append(got)
    cli0 = rounds[0]["cli"]
    if (cli0["threads"], cli0["simd"]) != (r.threads, r.simd):
        print(f"warning: the CLI ran {cli0['threads']} threads {cli0['simd']}, Python {r.threads} {r.simd}",
              file=sys.stderr)

    def med(side, key):
        return statistics.median(x[side][key] for x in rounds)

    out = {
        "cpu": cpu_model(), "simd": r.simd, "threads": r.threads, "size": [w, h], "step": a.step,
        "frames": a.frames, "rounds": a.rounds,
        "cli_median_ms": med("cli", "median_ms"), "py_median_ms": med("py", "median_ms"),
        "cli_cpu_ms_per_frame": med("cli", "cpu_ms_per_frame"), "py_cpu_ms_per_frame": med("py", "cpu_ms_per_frame"),
        "py_layer_ms": med("py", "layer_ms"),
        "paired_wall_ratio": statistics.median(x["py"]["median_ms"] / x["cli"]["median_ms"] for x in rounds),
        "paired_cpu_ratio": statistics.median(x["py"]["cpu_ms_per_frame"] / x["cli"]["cpu_ms_per_frame"]
                                              for x in rounds),
    }
    out["wall_ratio"] = out["py_median_ms"] / out["cli_median_ms"]
    out["cpu_ratio"] = out["py_cpu_ms_per_frame"] / out["cli_cpu_ms_per_frame"]
    out["layer_share"] = out["py_layer_ms"] / out["cli_median_ms"]
    if a.json:
        print(json.dumps(out))
        return 0
    print(f"{out['cpu']}, {out['simd']}, {out['threads']} threads, {w}x{h}, step {a.step}, "
          f"{a.rounds} interleaved rounds of {a.frames} frames")
    for k, x in enumerate(rounds):
        print(f"  round {k}: bench {x['cli']['median_ms']:7.2f} ms ({x['cli']['cpu_ms_per_frame']:7.2f} cpu)   "
              f"Renderer.render {x['py']['median_ms']:7.2f} ms ({x['py']['cpu_ms_per_frame']:7.2f} cpu)")
    print(f"wall: bench median {out['cli_median_ms']:.2f} ms, Renderer.render median {out['py_median_ms']:.2f} ms, "
          f"ratio {out['wall_ratio']:.3f} (paired per round {out['paired_wall_ratio']:.3f})")
    print(f"cpu:  bench {out['cli_cpu_ms_per_frame']:.2f} ms/frame, Renderer.render {out['py_cpu_ms_per_frame']:.2f} "
          f"ms/frame, ratio {out['cpu_ratio']:.3f} (paired per round {out['paired_cpu_ratio']:.3f})")
    print(f"Python layer per call (wall - frame): {out['py_layer_ms']:.3f} ms = {100 * out['layer_share']:.2f} % "
          "of a frame")
    return 0


if __name__ == "__main__":
    sys.exit(main())

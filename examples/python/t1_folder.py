"""Layer every T1 in a folder and render each with a white-matter lens.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/t1_folder.py T1_FOLDER OUT_FOLDER

For each *.nii / *.nii.gz: OUT/<name>/ holds what `layerlens mri` writes, plus lens.png.
"""
import sys
from pathlib import Path

import layerlens as ll


def main(src: str, dst: str) -> None:
    files = sorted(p for p in Path(src).iterdir() if p.name.endswith((".nii", ".nii.gz")))
    for p in files:
        name = p.name.split(".")[0]
        out = Path(dst) / name
        try:
            res = ll.mri.run(p, progress=lambda stage, f: print(f"\r{name}: {stage} {f:4.0%}", end=""))
        except ll.InputError as e:
            print(f"\n{name}: skipped: {e}")
            continue
        res.save(out)
        img = ll.render(res.layers, tf="mri-layers", view="left", lenses=[ll.Lens(256, 256, 120, layer="wm")])
        img.save(out / "lens.png")
        print(f"\n{name}: {out} ({sum(t for _, t in res.times):.0f} s)")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])

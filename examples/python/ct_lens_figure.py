"""A figure: a CT lens render (bone through the skin) next to the same axial slice from nibabel.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/ct_lens_figure.py CT.nii.gz out.png

Without matplotlib it writes the render alone.
"""
import sys

import numpy as np

import layerlens as ll


def main(path: str, out: str) -> None:
    import nibabel as nib

    img = nib.load(path)
    vol = ll.Volume.from_nibabel(img)  # shares nibabel's array, same affine
    frame = ll.render(vol, tf="ct-head", view="anterior", size=(512, 512),
                      lenses=[ll.Lens(256, 220, 110, layer="bone", soft=8)])
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        frame.save(out)
        print(f"{out}: the render (matplotlib is not installed)")
        return
    k = img.shape[2] // 2
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 5))
    a.imshow(frame)
    a.set_title("LayerLens: bone lens, ct-head")
    b.imshow(np.asanyarray(img.dataobj)[:, :, k].T, cmap="gray", origin="lower", vmin=-200, vmax=1500)
    b.set_title(f"nibabel: axial slice {k}")
    for ax in (a, b):
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"{out}: render and slice")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "ct_lens_figure.png")

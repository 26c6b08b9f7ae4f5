"""render() and Renderer: analytic phantoms, the CLI's pixels on the shared CT, lenses, threads."""
import threading

import numpy as np
import pytest

import layerlens as ll

CT = "ct/invesalius_cranium0051_head_ct_hu.nii.gz"


def sphere(n=48, value=100.0):
    i, j, k = np.indices((n, n, n)) - (n - 1) / 2
    a = np.where(i * i + j * j + k * k <= (0.35 * n) ** 2, value, 0.0).astype(np.float32)
    return ll.Volume.from_numpy(np.asfortranarray(a), np.diag([2.0, 2.0, 2.0, 1.0]))


ONE_BAND = ll.TransferFunction("one", [ll.Band("ball", (50.0, 50.0, 150.0, 150.0), color=(1.0, 1.0, 1.0), opacity=1.0)])


def test_phantom_sphere_is_opaque_inside_and_empty_outside():
    img = ll.render(sphere(), tf=ONE_BAND, size=(64, 48), shading=False, background="transparent", ortho=True)
    assert isinstance(img, ll.Image) and isinstance(img, np.ndarray)
    assert img.dtype == np.uint8 and img.shape == (48, 64, 4)
    assert img[24, 32, 3] == 255 and tuple(img[24, 32, :3]) == (255, 255, 255)
    assert img[0, 0, 3] == 0 and img[47, 63, 3] == 0
    assert img.stats["samples"] > 0 and img.stats["width"] == 64
    png = img._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_png_round_trip(tmp_path):
    img = ll.render(sphere(24), tf=ONE_BAND, size=(20, 16), background="transparent")
    img.save(tmp_path / "f.png")
    back = ll.read_png(tmp_path / "f.png")
    assert isinstance(back, ll.Image) and np.array_equal(back, img)
    assert (tmp_path / "f.png").read_bytes() == img.to_png()


def test_constant_opacity_composites_analytically():
    # A slab of constant opacity a per opacity unit: after d units, alpha = 1 - (1 - a)^d.
    n = 40
    a = np.full((n, n, n), 100.0, np.float32, order="F")
    vol = ll.Volume.from_numpy(a)
    tf = ll.TransferFunction("c", [ll.Band("c", (0.0, 0.0, 200.0, 200.0), opacity=0.02)])
    img = ll.render(vol, tf=tf, size=(32, 32), shading=False, background="transparent", ortho=True, jitter=False,
                    skip=False, ert=1.0, view="anterior")
    depth = n - 1  # voxel centres span n - 1 voxels of 1 mm along the view
    want = 1 - (1 - 0.02) ** depth
    assert img[16, 16, 3] / 255.0 == pytest.approx(want, abs=2.5 / 255)


def test_renderer_reuses_and_changes_tf():
    r = ll.Renderer(sphere(), tf=ONE_BAND, threads=2)
    a = r.render("left", (40, 40), shading=False)
    b = r.render("left", (40, 40), shading=False)
    assert np.array_equal(a, b)
    tf = r.tf
    tf.bands[0].color = (1.0, 0.0, 0.0)
    r.tf = tf
    c = r.render("left", (40, 40), shading=False)
    assert c[20, 20, 0] == 255 and c[20, 20, 1] == 0 and a[20, 20, 1] == 255
    assert "Renderer" in repr(r)


def test_render_errors():
    vol = sphere(24)
    with pytest.raises(ll.InputError) as e:
        ll.render(vol, tf=ONE_BAND, view="sideways", size=16)
    assert e.value.field == "view"
    with pytest.raises(ll.InputError) as e:
        ll.render(vol, tf=ONE_BAND, size=16, step=0)
    assert e.value.field == "step"
    with pytest.raises(ll.InputError) as e:
        ll.render(vol, tf=ONE_BAND, size=16, lenses=[ll.Lens(8, 8, 4, layer="skin")])
    assert e.value.field == "lenses[0].layer"
    with pytest.raises(ll.InputError):
        ll.render(vol, tf="no-such-preset", size=16)
    with pytest.raises(TypeError):
        ll.render(np.zeros((4, 4, 4)), size=16)


def test_lens_changes_only_its_window(data):
    vol = ll.read(data(CT))
    # packets=False: the AVX2/AVX-512 ray packets march plain tiles only, so with packets the
    # tiles a lens touches may differ from the plain frame by 1 in a few pixels outside it.
    r = ll.Renderer(vol, "ct-head", threads=2, packets=False)
    plain = r.render("anterior", (128, 128), jitter=False)
    lensed = r.render("anterior", (128, 128), jitter=False, lenses=[ll.Lens(64, 60, 24, layer="bone")])
    yy, xx = np.mgrid[0:128, 0:128]
    outside = (xx + 0.5 - 64) ** 2 + (yy + 0.5 - 60) ** 2 > 24 ** 2
    assert np.array_equal(plain[outside], lensed[outside])  # the context, bit for bit
    assert np.abs(plain[~outside].astype(int) - lensed[~outside]).max() > 50


@pytest.mark.parametrize("jitter", [False, True])
def test_matches_the_cli_pixel_for_pixel(data, cli, nib, tmp_path, jitter):
    path = data(CT)
    out = tmp_path / "cli.png"
    args = ["render", path, "--tf", "ct-head", "--size", "160x128", "--view", "left", "--azimuth", "20",
            "--lens", "80,60,30,4", "--layer", "bone", "-o", out]
    if not jitter:
        args.append("--no-jitter")
    cli(*args)
    want = ll.read_png(out)
    img = nib.load(path)
    array = np.asanyarray(img.dataobj)
    vol = ll.Volume.from_numpy(array, img.affine)
    assert np.shares_memory(vol.array, array)  # nibabel's array is used in place
    got = ll.render(vol, tf="ct-head", view="left", azimuth=20, size=(160, 128), jitter=jitter,
                    lenses=[ll.Lens(80, 60, 30, layer="bone", soft=4)])
    assert got.shape == want.shape
    assert np.array_equal(np.asarray(got), np.asarray(want)), f"{np.count_nonzero(got != want)} values differ"
    # The same voxels in C order (shared, axes reversed inside) give the same pixels.
    c = ll.Volume.from_numpy(np.ascontiguousarray(array), img.affine)
    assert c.order == "C"
    got = ll.render(c, tf="ct-head", view="left", azimuth=20, size=(160, 128), jitter=jitter,
                    lenses=[ll.Lens(80, 60, 30, layer="bone", soft=4)])
    assert np.array_equal(np.asarray(got), np.asarray(want)), f"C order: {np.count_nonzero(got != want)} values differ"


def asymmetric(n=(40, 32, 24)):
    """Three blocks of different values at different places along i, j and k, so that any axis
    mix-up changes the image."""
    a = np.zeros(n, np.float32)
    a[4:14, 6:20, 4:12] = 100.0
    a[22:34, 10:16, 10:20] = 60.0
    a[10:30, 22:28, 14:20] = 140.0
    return a


STEPS = ll.TransferFunction("steps", [
    ll.Band("low", (40.0, 50.0, 70.0, 80.0), color=(1.0, 0.2, 0.2), opacity=0.6),
    ll.Band("mid", (85.0, 95.0, 105.0, 115.0), color=(0.2, 1.0, 0.2), opacity=0.4),
    ll.Band("high", (120.0, 130.0, 150.0, 160.0), color=(0.2, 0.2, 1.0), opacity=0.9),
])
AFF = np.array([[-1.5, 0, 0, 30], [0, 2.0, 0, -32], [0, 0, 2.5, -30], [0, 0, 0, 1]])


@pytest.mark.parametrize("view", ["anterior", "left", "superior"])
def test_c_order_renders_as_fortran_order(view):
    a = asymmetric()
    f = ll.Volume.from_numpy(np.asfortranarray(a), AFF)
    c = ll.Volume.from_numpy(np.ascontiguousarray(a), AFF)
    assert (f.order, c.order) == ("F", "C")
    for kw in (dict(shading=False), dict(shading=True, azimuth=30, elevation=20)):
        want = ll.render(f, tf=STEPS, view=view, size=(64, 48), jitter=False, **kw)
        got = ll.render(c, tf=STEPS, view=view, size=(64, 48), jitter=False, **kw)
        assert want[..., 3].max() > 200  # the blocks are in the picture
        assert np.array_equal(got, want), f"{np.count_nonzero(got != want)} values differ"


@pytest.mark.parametrize("order", ["F", "C"])
def test_writes_through_the_array_reach_the_render(order):
    a = np.asarray(asymmetric(), order=order)
    vol = ll.Volume.from_numpy(a, AFF)
    assert vol.order == order
    before = ll.render(vol, tf=STEPS, view="left", size=48, jitter=False)
    a[10:30, 22:28, 14:20] = 0.0  # remove the 'high' block through the caller's array
    after = ll.render(vol, tf=STEPS, view="left", size=48, jitter=False)
    a2 = asymmetric()
    a2[10:30, 22:28, 14:20] = 0.0
    want = ll.render(ll.Volume.from_numpy(a2, AFF, copy=True), tf=STEPS, view="left", size=48, jitter=False)
    assert not np.array_equal(before, after) and np.array_equal(after, want)


def test_two_renderers_in_two_threads_match_sequential(data):
    vol = ll.read(data(CT))
    views = ["anterior", "left"]
    seq = [ll.Renderer(vol, "ct-head", threads=1).render(v, (96, 96)) for v in views]
    out = [None, None]
    renderers = [ll.Renderer(vol, "ct-head", threads=1) for _ in views]

    def work(i):
        for _ in range(3):
            out[i] = renderers[i].render(views[i], (96, 96))

    ts = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for i in range(2):
        assert np.array_equal(out[i], seq[i]), views[i]


def test_tf_changes_from_another_thread_take_turns_with_frames():
    r = ll.Renderer(sphere(32), tf=ONE_BAND, threads=1)
    red = ONE_BAND.copy()
    red.bands[0].color = (1.0, 0.0, 0.0)
    frames, errors = [], []

    def draw():
        try:
            for _ in range(6):
                frames.append(r.render("left", (24, 24), shading=False, lenses=[ll.Lens(12, 12, 6, layer="ball")]))
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    t = threading.Thread(target=draw)
    t.start()
    for i in range(6):
        r.tf = red if i % 2 == 0 else ONE_BAND
    t.join()
    assert not errors and len(frames) == 6
    centre = {tuple(f[12, 12, :3]) for f in frames}
    assert centre <= {(255, 255, 255), (255, 0, 0)}  # each frame saw one whole TF


def test_clip_planes_cut_the_ball_and_match_the_cli(data, cli, tmp_path):
    # A plane through the centre with its normal towards +x keeps the right half of the ball.
    ball = sphere()
    whole = ll.render(ball, tf=ONE_BAND, size=48, shading=False, ortho=True, view="anterior", background="transparent")
    half = ll.render(ball, tf=ONE_BAND, size=48, shading=False, ortho=True, view="anterior", background="transparent",
                     clip=[(1, 0, 0)])
    assert 0.35 < (half[..., 3] > 128).sum() / (whole[..., 3] > 128).sum() < 0.65
    # The viewer looks at the patient's face from the front: +x (patient right) is the image's left.
    assert half[24, 16, 3] > 128 and half[24, 32, 3] < 128
    with pytest.raises(ll.InputError, match="clip"):
        ll.render(ball, tf=ONE_BAND, size=16, clip=[(0, 0, 0)])
    with pytest.raises(ll.InputError, match="clip"):
        ll.render(ball, tf=ONE_BAND, size=16, clip=[(1, 0)])
    with pytest.raises(ll.InputError, match="clip"):
        ll.render(ball, tf=ONE_BAND, size=16, clip=[(1, 0, 0)] * 4)
    # The same frame as `render --clip`, pixel for pixel.
    path = data(CT)
    out = tmp_path / "cli.png"
    cli("render", path, "--tf", "ct-head", "--size", "96x80", "--clip", "0,-1,0", "--clip", "1,0,0,20", "--no-jitter",
        "-o", out)
    got = ll.render(ll.read(path), tf="ct-head", size=(96, 80), jitter=False, clip=[(0, -1, 0), (1, 0, 0, 20)])
    assert np.array_equal(np.asarray(got), np.asarray(ll.read_png(out)))

"""TransferFunction and Band: presets, editing in place, JSON, errors."""
import re

import numpy as np
import pytest

import layerlens as ll


def test_preset_and_editable_bands():
    tf = ll.TransferFunction.preset("ct-head")
    assert tf.name == "ct-head" and tf.mode == "overlapping" and len(tf.bands) >= 3
    names = [b.name for b in tf.bands]
    assert "bone" in names and tf.band_index("bone") == names.index("bone")
    bone = tf.bands[tf.band_index("bone")]
    bone.opacity = 0.25  # edits the TF's own band
    assert tf.bands[tf.band_index("bone")].opacity == pytest.approx(0.25)
    tf.bands[0].color = (1.0, 0.0, 0.0)
    assert tf.bands[0].color == (1.0, 0.0, 0.0)
    assert "ct-head" in ll.list_presets() and "mri-layers" in ll.list_presets()


def test_trapezoid_corners_are_exact():
    b = ll.Band("x", (0.0, 10.0, 20.0, 30.0), color=(0.5, 0.5, 0.5), opacity=0.8)
    assert [b.weight(v) for v in (-1, 0, 5, 10, 15, 20, 25, 30, 31)] == [0, 0, 0.5, 1, 1, 1, 0.5, 0, 0]
    lin = ll.Band("y", (0.0, 10.0, 20.0, 30.0), ramp="linear")
    assert lin.weight(2.5) == pytest.approx(0.25)
    tf = ll.TransferFunction("one", [b])
    r, g, bl, a = tf.evaluate(15.0)
    assert (r, g, bl) == pytest.approx((0.5, 0.5, 0.5)) and a == pytest.approx(0.8)
    assert tf.evaluate(40.0)[3] == 0.0


def test_overlapping_opacities_add():
    tf = ll.TransferFunction("two", [ll.Band("a", (0, 0, 10, 20), opacity=0.3), ll.Band("b", (10, 20, 30, 30), opacity=0.5)])
    # At 15 both ramps are at 0.5: 0.5 * 0.3 + 0.5 * 0.5 (Eq. 2).
    assert tf.evaluate(15.0)[3] == pytest.approx(0.4)


def test_json_round_trip(tmp_path):
    tf = ll.TransferFunction.preset("mri-layers")
    tf.save(tmp_path / "tf.json")
    back = ll.TransferFunction.load(tmp_path / "tf.json")
    assert back.mode == tf.mode == "disjoint"
    assert [(b.name, b.points, b.color, b.opacity) for b in back.bands] == [
        (b.name, b.points, b.color, b.opacity) for b in tf.bands]
    assert ll.TransferFunction.from_json(tf.to_json()).bands[1].points == tf.bands[1].points


def test_errors(tmp_path):
    with pytest.raises(ll.InputError) as e:
        ll.TransferFunction.preset("no-such-preset")
    assert e.value.field == "preset" and "ct-head" in str(e.value)
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    with pytest.raises(ll.InputError) as e:
        ll.TransferFunction.load(bad)
    assert str(bad) in e.value.file
    with pytest.raises(ll.InputError) as e:
        ll.TransferFunction.load(tmp_path / "missing.json")
    assert e.value.file.endswith("missing.json") and e.value.field == "path"
    tf = ll.TransferFunction("broken", [ll.Band("a", (10.0, 5.0, 20.0, 30.0))])
    with pytest.raises(ll.InputError) as e:
        tf.validate()
    assert e.value.field.startswith("bands[0]")
    with pytest.raises(ll.InputError, match=re.escape("expected overlapping|disjoint|max, got 'sideways'")) as e:
        tf.mode = "sideways"
    assert e.value.field == "mode"
    with pytest.raises(ll.InputError, match=re.escape("expected smooth|linear, got 'cubic'")):
        ll.Band("b", (0.0, 1.0, 2.0, 3.0), ramp="cubic")
    with pytest.raises(ll.InputError, match=re.escape("expected data|fraction|percentile, got 'hu'")):
        tf.units = "hu"
    tf.mode = "sum"  # the JSON reader's alias
    assert tf.mode == "overlapping"


def test_default_for_volume():
    ct = np.full((16, 16, 16), -1000, np.int16, order="F")
    ct[4:12, 4:12, 4:12] = 1500
    assert ll.TransferFunction.default_for(ll.Volume.from_numpy(ct)).name == "ct-head"
    mr = np.zeros((16, 16, 16), np.float32, order="F")
    mr[4:12, 4:12, 4:12] = 100.0
    auto = ll.TransferFunction.default_for(ll.Volume.from_numpy(mr))
    assert auto.name != "ct-head" and auto.units == "data"

"""layerlens.gesture.replay: the CLI's JSON lines as dicts."""
import json

import pytest

import layerlens as ll


def test_replay_equals_the_cli(data, cli):
    path = data("leap/grab.json")
    want = [json.loads(line) for line in cli("gesture", "replay", "--events", path).splitlines() if line.strip()]
    got = ll.gesture.replay(path, summary=True)
    assert got == want
    events = ll.gesture.replay(path)
    assert events == want[:-1] and want[-1]["type"] == "summary"
    assert all({"t", "type", "side", "hand"} <= set(e) for e in events)


def test_bad_recording(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("[1, 2, 3]")
    with pytest.raises(ll.InputError) as e:
        ll.gesture.replay(bad)
    assert str(bad) in e.value.file
    with pytest.raises(ll.InputError) as e:
        ll.gesture.replay(tmp_path / "missing.json")
    assert e.value.file.endswith("missing.json") and e.value.field == "path"

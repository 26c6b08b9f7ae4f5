"""layerlens.gesture: the gesture events of a recorded hand-tracking session."""
from __future__ import annotations

import json
import os
from typing import List

from . import _layerlens as _core


def replay(path, left_handed: bool = False, summary: bool = False) -> List[dict]:
    """The gesture events of a recording (leapjs-playback JSON or LayerLens JSON lines) as dicts,
    the same as the JSON lines of `layerlens gesture replay --events` ({"t", "type", "side",
    "hand", ...}). summary=True appends the summary dict ({"type": "summary", ...}) as that
    command prints it last. left_handed swaps the hands."""
    return [json.loads(line) for line in _core.gesture_replay(os.fspath(path), bool(left_handed), bool(summary))]

"""The demo's stages, each announced with the time since the start and timed."""
from __future__ import annotations

import time
from typing import Callable


class Stages:
    """Announces each stage through ``say`` (one line: seconds since the start, the stage's name) and keeps
    each stage's duration (s, one decimal) in :attr:`times`."""

    def __init__(self, say: Callable[[str], None] = lambda line: None):
        self.say = say
        self.t0 = time.time()
        self.times: dict[str, float] = {}

    def start(self, name: str) -> None:
        self.name, self.t = name, time.time()
        self.say(f"[{time.time() - self.t0:6.1f} s] {name} ...")

    def done(self) -> None:
        self.times[self.name] = round(time.time() - self.t, 1)

    def elapsed(self) -> float:
        """Seconds since the first stage's start."""
        return time.time() - self.t0

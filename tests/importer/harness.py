"""Drive ``fmi_harness.c``, an FMI importer independent of fmpy, from the tests.

:func:`build_harness` compiles it with the system C compiler against the FMI headers fmpy ships;
:class:`Fmu` unpacks one of the package's FMUs, reads its model description (value references,
token, numbers of states and event indicators) and runs the harness on its binary in a subprocess
with a timeout, so that a hanging FMU fails a test instead of blocking it.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

HERE = Path(__file__).resolve().parent


class HarnessUnavailable(RuntimeError):
    """No C compiler to build the harness with."""


def fmi_headers() -> Path:
    import fmpy

    return Path(fmpy.__file__).parent / "c-code"


def build_harness(out_dir: Path) -> Path:
    """Compile ``fmi_harness.c`` into ``out_dir``; returns the executable."""
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        raise HarnessUnavailable("no C compiler (cc, gcc) to build tests/importer/fmi_harness.c")
    exe = Path(out_dir) / "fmi_harness"
    cmd = [cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", f"-I{fmi_headers()}",
           str(HERE / "fmi_harness.c"), "-o", str(exe), "-ldl", "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"building the harness failed:\n{proc.stdout}{proc.stderr}")
    return exe


@dataclass
class Run:
    """What one harness run printed."""

    status: str                      # ok, discard, error, terminated
    t_end: float                     # s, the last time reached
    t: np.ndarray                    # s, output times
    values: dict[str, np.ndarray]    # output name -> values at t
    events: list[tuple[float, str, int, bool]] = field(default_factory=list)  # (t, kind, index, changed)
    logs: list[str] = field(default_factory=list)

    def log_text(self) -> str:
        return "\n".join(self.logs)


class Fmu:
    """One FMU (path to the .fmu) unpacked into ``work`` and run through the harness ``exe``."""

    def __init__(self, fmu: Path, work: Path, exe: Path):
        self.exe = exe
        self.dir = Path(work) / Path(fmu).stem
        with zipfile.ZipFile(fmu) as z:
            z.extractall(self.dir)
        root = ElementTree.parse(self.dir / "modelDescription.xml").getroot()
        self.md = root
        self.version = 3 if root.get("fmiVersion", "").startswith("3") else 2
        self.token = root.get("instantiationToken") if self.version == 3 else root.get("guid")
        me = root.find("ModelExchange")
        self.identifier = me.get("modelIdentifier")
        self.needs_completed = (me.get("needsCompletedIntegratorStep") == "true" if self.version == 3
                                else me.get("completedIntegratorStepNotNeeded") != "true")
        platform = "linux64" if self.version == 2 else "x86_64-linux"
        self.binary = self.dir / "binaries" / platform / f"{self.identifier}.so"
        self.vars: dict[str, tuple[int, str]] = {}
        if self.version == 2:
            for sv in root.iter("ScalarVariable"):
                kind = next(iter(sv)).tag
                self.vars[sv.get("name")] = (int(sv.get("valueReference")), kind)
            self.nz = int(root.get("numberOfEventIndicators", "0"))
            self.nx = len(root.find("ModelStructure/Derivatives") or [])
        else:
            for v in root.find("ModelVariables"):
                self.vars[v.get("name")] = (int(v.get("valueReference")), v.tag)
            self.nz = len(root.findall("ModelStructure/EventIndicator"))
            self.nx = len(root.findall("ModelStructure/ContinuousStateDerivative"))

    def vr(self, name: str) -> int:
        return self.vars[name][0]

    def args(self, params: dict[str, float]) -> list[str]:
        out = []
        for name, value in params.items():
            vr, kind = self.vars[name]
            if kind in ("Enumeration", "Integer", "Int64", "Int32"):
                out += ["--int", f"{vr}={int(value)}"]
            else:
                out += ["--real", f"{vr}={float(value)!r}"]
        return out

    def run(self, interface: str, params: dict[str, float] | None = None, *, stop: float, step: float,
            outputs: tuple[str, ...] = ("x",), booleans: tuple[str, ...] = (), start: float = 0.0,
            tol: float | None = None, me_step: float | None = None, completed: bool | None = None,
            log: bool = False, save_at: tuple[float, Path] | None = None, restore: Path | None = None,
            restore_when: str = "initialized", event_after_restore: bool = True,
            ignore_time_events: bool = False, timeout: float = 120.0) -> Run:
        """Run the harness; ``completed`` defaults to what the model description asks for."""
        cmd = [str(self.exe), str(self.binary), str(self.version), interface, self.token,
               "--start", repr(start), "--stop", repr(stop), "--step", repr(step),
               "--nx", str(self.nx), "--nz", str(self.nz)] + self.args(params or {})
        for name in outputs:
            cmd += ["--out", str(self.vr(name))]
        for name in booleans:
            cmd += ["--bool", str(self.vr(name))]
        if tol is not None:
            cmd += ["--tol", repr(tol)]
        if me_step is not None:
            cmd += ["--me-step", repr(me_step)]
        if (self.needs_completed if completed is None else completed):
            cmd += ["--completed"]
        if log:
            cmd += ["--log"]
        if save_at is not None:
            cmd += ["--save-at", repr(save_at[0]), str(save_at[1])]
        if restore is not None:
            cmd += ["--restore", str(restore), "--restore-when", restore_when]
            if not event_after_restore:
                cmd += ["--no-event-after-restore"]
        if ignore_time_events:
            cmd += ["--ignore-time-events"]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if proc.returncode != 0:
            raise RuntimeError(f"harness failed ({proc.returncode}): {proc.stderr.strip()}")
        return parse(proc.stdout, list(outputs) + list(booleans))


def parse(text: str, names: list[str]) -> Run:
    rows, events, logs, status, t_end = [], [], [], "?", float("nan")
    for line in text.splitlines():
        kind, _, rest = line.partition(" ")
        if kind == "ROW":
            rows.append([float(v) for v in rest.split()])
        elif kind == "EVENT":
            t, what, index, changed = rest.split()
            events.append((float(t), what, -1 if index == "-" else int(index), changed == "1"))
        elif kind == "LOG":
            logs.append(rest)
        elif kind == "END":
            status, t = rest.split()
            t_end = float(t)
    data = np.array(rows) if rows else np.empty((0, len(names) + 1))
    values = {name: data[:, j + 1] for j, name in enumerate(names)}
    return Run(status, t_end, data[:, 0], values, events, logs)

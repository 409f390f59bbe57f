"""A model for a recording's own protocol, made on demand and cached.

:func:`model_for_protocol` writes a spec equal to the base spec (``datasets/specs/default.toml``) but for the
recording's protocol (kind, band, direction, rate, dwell/step, levels, g_n; the grid on the band every curve
covers, the sweep over the band the drive swept), generates it through the FMU (a tqdm progress bar), trains
a model on it and caches the model file in ``$CLAMP_CACHE`` (default ``~/.cache/clamp``) under
``protocol-models/<key>.clamp-model``, next to the spec it was made from (``<key>.toml``). The key hashes the
spec written (so the protocol, the base spec and the sample count), the package version and the FMU's GUID.

- A second call with the same protocol returns the cached file at once.
- Two processes asking for the same model: a lock file (``<key>.lock``, ``fcntl.flock``) makes the second
  wait for the first and then take its file.
- Nothing half-written is left behind: everything is built in a temporary folder in the cache and the model
  moved into place (atomic rename) only when complete; on an error or Ctrl-C the folder is removed.

Sample count: :data:`DEFAULT_SAMPLES` (see its comment for the measurement).

Example
-------
>>> from classifier.protocol import Protocol
>>> from classifier.rig import load_curves
>>> curves = load_curves("sweep_2hz_s_1g.tdms") + load_curves("sweep_2hz_s_2g.tdms")   # doctest: +SKIP
>>> path = model_for_protocol(Protocol.from_curves(curves))                          # doctest: +SKIP
"""
from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import math
import os
import shutil
import sys
import tempfile
import time
import tomllib
from pathlib import Path
from typing import Callable

from .. import __version__
from ..errors import ClampError
from ..fmu import fmu_identity, fmu_path
from ..generate.run import generate
from ..generate.spec import SpecError, parse_spec
from ..protocol import Protocol
from ..resources import installed_model
from ..rig import load_curves
from .persistence import save_model
from .protocol_domain import assess_protocol, trained_protocol
from .train import train

#: Samples of an on-demand training set. Measured on the 2 shared cores of the build machine, default spec at
#: 2 Hz/s (110-150 Hz, 1 and 2 g): 1000 samples generate in 81 s (173 s while other jobs ran) and train in
#: 66 s with :data:`TRAIN_DEFAULTS`, grouped-CV balanced accuracy 0.54 (two_level_curve), as good as the
#: shipped model's 0.53 on 10,000 (the physics ceiling is 0.50-0.55, issue 14). 800 samples: ~2-3 min.
DEFAULT_SAMPLES = 800
#: Training settings of an on-demand model: the families the shipped default model chose on 10,000 samples
#: (comparing all families costs 4x the time for no gain at this size).
TRAIN_DEFAULTS = {"families": ["logistic"]}
BASE_SPEC = Path(__file__).resolve().parents[2] / "datasets" / "specs" / "default.toml"
SUBDIR = "protocol-models"
SWEEP_MARGIN_HZ = 1.0   # a band with no known sweep start: the sweep begins this far outside the grid


class OnDemandError(ClampError, ValueError):
    """A protocol no model can be made for (one line naming the value)."""


def cache_root(cache_dir=None) -> Path:
    """``cache_dir``, else ``$CLAMP_CACHE``, else ``~/.cache/clamp``; with the ``protocol-models`` folder."""
    base = Path(cache_dir) if cache_dir is not None else Path(os.environ.get("CLAMP_CACHE",
                                                                               Path.home() / ".cache" / "clamp"))
    return base / SUBDIR


def quantised_rate(rate: float) -> float:
    """A measured rate (Hz/s) rounded to 2 significant digits when that changes it by under 2 %, else 3, so
    that recordings of one protocol share a model (2.0002 -> 2.0, 1.987 -> 2.0, 1.05 -> 1.05)."""
    two = float(f"{rate:.2g}")
    return two if abs(two / rate - 1) < 0.02 else float(f"{rate:.3g}")


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise OnDemandError(f"cannot write a non-finite number {v!r} into a spec")
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise OnDemandError(f"cannot write {type(v).__name__} {v!r} into a spec")


def dump_toml(data: dict) -> str:
    """TOML text of a spec-like dict: top-level tables of scalars and flat lists."""
    lines = []
    for table, body in data.items():
        if not isinstance(body, dict):
            raise OnDemandError(f"spec field {table!r} is not a table")
        lines.append(f"[{table}]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in body.items()]
        lines.append("")
    return "\n".join(lines)


def protocol_spec_text(protocol: Protocol, base_spec=BASE_SPEC, samples: int = DEFAULT_SAMPLES) -> str:
    """The spec (TOML text) of a training set for ``protocol``: the base spec with its ``[protocol]``,
    ``[excitation]`` and ``[grid]`` for the protocol and ``samples`` samples. Raises OnDemandError."""
    base_text = Path(base_spec).read_text(encoding="utf-8")
    data = tomllib.loads(base_text)
    pr = dict(data.get("protocol", {}))
    ex = dict(data.get("excitation", {}))
    gr = dict(data.get("grid", {}))
    kind = protocol.kind or pr.get("kind", "sweep")
    pr["kind"] = kind
    pr["direction"] = protocol.direction
    if kind == "sweep":
        rate = protocol.rate_hz_per_s if protocol.rate_hz_per_s is not None else float(pr.get("rate", 1.0))
        pr["rate"] = quantised_rate(rate)
    else:
        if protocol.dwell is not None:
            pr["dwell"] = round(float(protocol.dwell), 3)
        if protocol.step is not None and math.isfinite(protocol.step):
            pr["step"] = round(float(protocol.step), 3)
    step = float(gr.get("step", 0.1))
    g_lo = math.ceil(protocol.f_low / step - 1e-6) * step
    g_hi = math.floor(protocol.f_high / step + 1e-6) * step
    if g_hi - g_lo < 4 * step:
        raise OnDemandError(f"the curves share only {protocol.f_low:.2f}-{protocol.f_high:.2f} Hz: too narrow a "
                            f"band for a grid of {step:g} Hz steps (5 points at least)")
    lo, hi = protocol.swept if protocol.swept is not None else (g_lo - SWEEP_MARGIN_HZ, g_hi + SWEEP_MARGIN_HZ)
    pr["f_low"] = round(min(lo, g_lo), 3)
    pr["f_high"] = round(max(hi, g_hi), 3)
    gr.update(f_min=round(g_lo, 6), f_max=round(g_hi, 6), step=step)
    ex["levels_g"] = [float(v) for v in protocol.levels_g]
    if protocol.g_n is not None:
        ex["g_n"] = float(protocol.g_n)
    ds = dict(data.get("dataset", {}))
    ds["samples"] = int(samples)
    ds["name"] = f"{ds.get('name', 'base')}-protocol"
    data.update(dataset=ds, protocol=pr, excitation=ex, grid=gr)
    header = (f"# made by classifier.model.on_demand for: {protocol.describe()}\n"
              f"# base spec: {Path(base_spec).name} (sha256 {hashlib.sha256(base_text.encode()).hexdigest()[:16]})\n")
    text = header + dump_toml(data)

    try:
        parse_spec(text, "<on-demand spec>")
    except SpecError as exc:
        raise OnDemandError(f"no model can be made for {protocol.describe()}: {exc}") from None
    return text


def cache_key(spec_text: str) -> str:
    """SHA-256 (hex, 24 digits kept) of the spec text, the package version and the FMU's GUID."""
    guid = fmu_identity(fmu_path(2))["guid"]
    h = hashlib.sha256()
    for part in (spec_text, __version__, guid):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:24]


@contextlib.contextmanager
def _locked(path: Path):
    import fcntl  # POSIX only: imported where the lock is taken

    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _generate(spec_path: str, out: str, progress: bool, workers: int | None) -> dict:
    """The one call of the dataset generator."""
    return generate(spec_path, out, workers=workers, progress=progress)


def model_for_protocol(protocol: Protocol, base_spec=BASE_SPEC, samples: int = DEFAULT_SAMPLES, cache_dir=None,
                       progress: bool = True, workers: int | None = None,
                       log: Callable[[str], None] | None = None, train_kwargs: dict | None = None) -> Path:
    """Path of a model file trained for ``protocol`` (made, or taken from the cache).

    Parameters
    ----------
    protocol : the recording's protocol (:meth:`Protocol.from_curves`).
    base_spec : spec whose assemblies, scatter, noise and seed the training set takes.
    samples : assemblies in the training set (default :data:`DEFAULT_SAMPLES`).
    cache_dir : cache folder (default ``$CLAMP_CACHE`` or ``~/.cache/clamp``).
    progress : a progress bar while generating. workers : generator processes (default: one per core).
    log : called with one-line progress messages (default: printed to stderr when ``progress``, so that a
        ``--json`` answer on stdout stays clean; the tqdm bar is on stderr too).
    train_kwargs : passed to :func:`classifier.model.train.train` over :data:`TRAIN_DEFAULTS` (e.g. ``n_splits``).

    Raises
    ------
    OnDemandError : the protocol cannot be written as a spec (too narrow a band, a level out of range...), or
        no model can be trained on its data (e.g. a band that misses most resonances).
    """
    say = log or ((lambda s: print(s, file=sys.stderr, flush=True)) if progress else (lambda s: None))
    text = protocol_spec_text(protocol, base_spec, samples)
    root = cache_root(cache_dir)
    root.mkdir(parents=True, exist_ok=True)
    key = cache_key(text)
    target = root / f"{key}.clamp-model"
    if target.is_file():
        return target
    with _locked(root / f"{key}.lock"):
        if target.is_file():                     # another process made it while this one waited
            return target
        work = Path(tempfile.mkdtemp(prefix=f"{key}.build-", dir=root))
        try:
            spec_file = work / "spec.toml"
            spec_file.write_text(text, encoding="utf-8")
            say(f"no model for {protocol.describe()} yet: generating {samples} assemblies and training "
                f"(once; cached in {target})")
            _generate(str(spec_file), str(work / "train.parquet"), progress, workers)
            try:
                model = train([str(work / "train.parquet")], **{**TRAIN_DEFAULTS, **(train_kwargs or {})})
            except ValueError as exc:   # e.g. a band too narrow for the resonances: no feature set trainable
                raise OnDemandError(f"no model can be trained for {protocol.describe()}: "
                                    f"{str(exc).splitlines()[0]}") from None
            model.info["protocol"] = protocol.as_dict()
            model.info["on_demand_spec"] = text
            save_model(model, work / "model.clamp-model")
            os.replace(spec_file, root / f"{key}.toml")
            os.replace(work / "model.clamp-model", target)
        finally:
            shutil.rmtree(work, ignore_errors=True)
    return target


def main(argv=None) -> int:  # pragma: no cover - a measurement and a convenience, run by hand
    """``python -m classifier.model.on_demand FILE... [--samples N] [--cache DIR]``: the files' protocol, the
    shipped model's reasons to refuse them, and the model for their protocol (built once, timed)."""

    ap = argparse.ArgumentParser(description=main.__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--samples", type=int, default=DEFAULT_SAMPLES)
    ap.add_argument("--cache", default=None)
    a = ap.parse_args(argv)
    curves = [c for f in a.files for c in load_curves(f)]
    check = assess_protocol(curves, trained_protocol(installed_model()))
    print("measured:", check.measured.describe() if check.measured else "; ".join(check.notes))
    for line in check.reasons + check.warnings:
        print("  " + line)
    if check.ok or check.measured is None:
        return 0
    t0 = time.perf_counter()
    path = model_for_protocol(check.measured, samples=a.samples, cache_dir=a.cache)
    print(f"model: {path} ({time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

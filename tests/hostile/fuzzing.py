"""Mutation fuzzing of the rig readers and the model loaders, seeded from the real files (issue 26).

A case is a seed file (``datasets/rig_samples/*``, the shipped model and baseline) and a list of mutations
drawn from a :class:`random.Random`: truncation, bit flips, bytes overwritten with lying lengths (huge
integers, NaN and infinite doubles, zero), a span deleted or duplicated (a duplicated channel or segment);
for the model files, also structural mutations of one member (a JSON value replaced by a wrong type, a huge
value, NaN; an array reshaped, truncated, filled with NaN or turned to strings) with the checksums
recomputed, as a tamperer would. :func:`run_case` runs the reader and classifies the outcome:

``ok``       a correct answer: a recording read and processed into a finite transmissibility curve, or a
             model that loads and answers a feature vector with finite probabilities summing to 1;
``refused``  a :class:`~classifier.errors.ClampError` with a one-line message;
``crash``    anything else (another exception, a multi-line message, a NaN answer): a defect.

Used by ``tests/hostile/test_fuzz.py`` (seeded, a few hundred cases per reader) and
``benchmarks/fuzz_long.py`` (minutes of random cases).
"""
from __future__ import annotations

import hashlib
import io
import json
import random
import struct
import traceback
import zipfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "datasets" / "rig_samples"
RIG_SEEDS = sorted(p for p in SAMPLES.iterdir() if p.suffix in (".csv", ".tdms", ".mat", ".uff"))
MODEL_SEED = ROOT / "classifier" / "shipped" / "default.clamp-model"
BASELINE_SEED = ROOT / "classifier" / "shipped" / "baseline.clamp-baseline"
CORPUS = Path(__file__).resolve().parent / "corpus"

#: values a lying length or a hostile number takes
HOSTILE_INTS = (0, 1, 2**31 - 1, 2**32 - 1, 2**63 - 1, 10**12, 2**64 - 1)
HOSTILE_FLOATS = (0.0, -0.0, float("nan"), float("inf"), -float("inf"), 1e308, -1e308, 5e-324)


# -- byte mutations ------------------------------------------------------------------------------------------
def _truncate(rng, b: bytes) -> bytes:
    return b[:rng.randrange(len(b))]


def _bitflip(rng, b: bytes) -> bytes:
    out = bytearray(b)
    for _ in range(rng.choice((1, 2, 8, 64))):
        i = rng.randrange(len(out))
        out[i] ^= 1 << rng.randrange(8)
    return bytes(out)


def _lying_length(rng, b: bytes) -> bytes:
    """A 4- or 8-byte integer or an 8-byte double overwritten with a hostile value; near the start (headers)
    half the time."""
    out = bytearray(b)
    i = rng.randrange(min(len(out), 1024)) if rng.random() < 0.5 else rng.randrange(len(out))
    kind = rng.choice(("<I", "<Q", "<d"))
    value = rng.choice(HOSTILE_FLOATS) if kind == "<d" else rng.choice(HOSTILE_INTS) % (2 ** (8 * struct.calcsize(kind)))
    blob = struct.pack(kind, value)
    out[i:i + len(blob)] = blob
    return bytes(out[:len(b)])


def _delete(rng, b: bytes) -> bytes:
    i = rng.randrange(len(b))
    return b[:i] + b[i + rng.randrange(1, 4096):]


def _duplicate(rng, b: bytes) -> bytes:
    i = rng.randrange(len(b))
    j = min(len(b), i + rng.randrange(1, 65536))
    return b[:j] + b[i:j] + b[j:]


def _text_number(rng, b: bytes) -> bytes:
    """In a text file: one number replaced by a hostile one (``nan``, ``1e999``, ``0``, ``-1``, a word)."""
    digits = [i for i in range(min(len(b), 200_000)) if 48 <= b[i] <= 57]
    if not digits:
        return b
    i = rng.choice(digits)
    word = rng.choice((b"nan", b"inf", b"1e999", b"0", b"-1", b"0e0", b"x", b"", b",", b"\x00", b"1e-320"))
    return b[:i] + word + b[i + 1:]


BYTE_MUTATIONS = {"truncate": _truncate, "bitflip": _bitflip, "lying_length": _lying_length,
                  "delete": _delete, "duplicate": _duplicate, "text_number": _text_number}


# -- structural mutations of a model file (checksums recomputed) --------------------------------------------
def _hostile_json_value(rng):
    return rng.choice([None, "x", [], {}, -1, 0, 10**30, 1e308, float("nan"), float("inf"), True, [1.0, "a"],
                       {"a": 1}, 2**63])


def _mutate_json(rng, obj):
    """``obj`` with one value somewhere inside replaced, a list shortened/extended or a key deleted."""
    paths = []

    def walk(o, trail):
        paths.append(trail)
        if isinstance(o, dict):
            for k, v in o.items():
                walk(v, trail + (k,))
        elif isinstance(o, list):
            for k, v in enumerate(o[:40]):
                walk(v, trail + (k,))
    walk(obj, ())
    trail = rng.choice(paths[1:]) if len(paths) > 1 else ()
    if not trail:
        return _hostile_json_value(rng)
    parent = obj
    for k in trail[:-1]:
        parent = parent[k]
    key = trail[-1]
    action = rng.random()
    if action < 0.15 and isinstance(parent, dict):
        del parent[key]
    elif action < 0.3 and isinstance(parent[key], list) and parent[key]:
        parent[key] = parent[key][:-1] if rng.random() < 0.5 else parent[key] + parent[key][-1:]
    elif action < 0.45 and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
        parent[key] = parent[key] * rng.choice((-1, 0, 1e6, 1e300, float("nan")))
    else:
        parent[key] = _hostile_json_value(rng)
    return obj


def _mutate_array(rng, a: np.ndarray) -> np.ndarray:
    choice = rng.randrange(8)
    flat = np.array(a, copy=True).ravel()
    if choice == 0:
        return flat[:rng.randrange(max(1, flat.size))]
    if choice == 1:
        return np.concatenate([flat, flat])
    if choice == 2 and flat.dtype.kind == "f" and flat.size:
        flat[rng.randrange(flat.size)] = rng.choice(HOSTILE_FLOATS)
        return flat.reshape(a.shape)
    if choice == 3:
        return np.array(["x"] * max(1, flat.size)).reshape(-1)
    if choice == 4:
        return flat.reshape(-1, 1) if flat.size else flat
    if choice == 5 and flat.size:
        return (flat * rng.choice((-1, 0, 1e300))).reshape(a.shape)
    if choice == 6:
        return flat.astype(np.int64).reshape(a.shape) if flat.dtype.kind == "f" else flat.astype(float).reshape(a.shape)
    return np.zeros((3, 5))


def _zip_members(blob: bytes) -> dict[str, bytes]:
    with zipfile.ZipFile(io.BytesIO(blob)) as z:
        return {n: z.read(n) for n in z.namelist()}


def _zip_of(members: dict[str, bytes]) -> bytes:
    man = members.get("manifest.json")
    try:
        m = json.loads(man) if man else None
    except ValueError:
        m = None
    if isinstance(m, dict):                             # a tamperer recomputes the checksums
        if "payload.skops" in members:
            m["payload_sha256"] = hashlib.sha256(members["payload.skops"]).hexdigest()
        if isinstance(m.get("numpy_sha256"), dict):
            m["numpy_sha256"] = {k: hashlib.sha256(members[k]).hexdigest() for k in m["numpy_sha256"]
                                 if k in members}
        members = {**members, "manifest.json": json.dumps(m).encode()}
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for n, d in members.items():
            z.writestr(n, d)
    return buf.getvalue()


def mutate_model(rng, blob: bytes) -> tuple[bytes, str]:
    """A structural mutation of a model or baseline zip (checksums recomputed): (bytes, description)."""
    members = _zip_members(blob)
    name = rng.choice([n for n in members if n != "payload.skops"] + (["payload.skops"] if rng.random() < 0.2 else []))
    data = members[name]
    if name.endswith(".json"):
        members[name] = json.dumps(_mutate_json(rng, json.loads(data))).encode()
        what = f"{name}: json value"
    elif name.endswith(".npz"):
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
        key = rng.choice(sorted(arrays))
        arrays[key] = _mutate_array(rng, arrays[key])
        if rng.random() < 0.1:
            arrays[f"s{rng.randrange(6)}.{key.split('.', 1)[1]}"] = arrays[key]
        buf = io.BytesIO()
        np.savez(buf, **arrays)
        members[name] = buf.getvalue()
        what = f"{name}: array {key}"
    else:
        fn = rng.choice(list(BYTE_MUTATIONS.values())[:5])
        members[name] = fn(rng, data) if data else data
        what = f"{name}: {fn.__name__.strip('_')}"
    return _zip_of(members), what


# -- running a case ------------------------------------------------------------------------------------------
def make_case(rng: random.Random, seed: Path) -> tuple[bytes, str]:
    """Mutated bytes of ``seed`` and a description of the mutations."""
    blob = seed.read_bytes()
    steps = []
    if seed.suffix in (".clamp-model", ".clamp-baseline") and rng.random() < 0.7:
        blob, what = mutate_model(rng, blob)
        steps.append(what)
    else:
        names = list(BYTE_MUTATIONS) if seed.suffix in (".csv", ".uff") else \
            [n for n in BYTE_MUTATIONS if n != "text_number"]
        for _ in range(rng.choice((1, 1, 2, 3))):
            name = rng.choice(names)
            if blob:
                blob = BYTE_MUTATIONS[name](rng, blob)
            steps.append(name)
    return blob, f"{seed.name}: {', '.join(steps)}"


def _check_model(model) -> None:
    """A loaded model must answer: the shipped sets' centers as feature vectors, probabilities finite."""
    for s in model.set_models:
        p = len(s.features)
        x = np.ones((1, p))
        ans = s.answer(x)
        proba = np.asarray(ans["proba"], float)
        if not (np.all(np.isfinite(proba)) and abs(proba.sum() - 1) < 1e-6):
            raise AssertionError(f"model answer not a probability vector: {proba}")
        s.guard.check(x[0])


def _check_curves(curves) -> None:
    if not curves:
        raise AssertionError("no curves and no error")
    for c in curves:
        f, t = np.asarray(c.frequency, float), np.asarray(c.transmissibility, float)
        if f.size == 0 or f.shape != t.shape or not np.all(np.isfinite(f)):
            raise AssertionError(f"curve of {f.size} frequencies, {t.size} values, finite f: "
                                 f"{bool(np.all(np.isfinite(f)))}")


def read_any(path: Path, kind: str) -> None:
    """The reader of ``kind`` on ``path``, with the checks of a correct answer."""
    if kind == "model":
        from classifier.model.persistence import load_predictor
        _check_model(load_predictor(path))
    elif kind == "baseline":
        from classifier.model.baseline_file import load_baseline_model
        from threadpoolctl import threadpool_limits
        m = load_baseline_model(path)
        with threadpool_limits(limits=1):             # OpenMP start-up on a shared machine: seconds per call
            out = m.answer_matrix(np.ones((1, len(m.input_names))))
        proba = np.asarray(out["proba"], float)
        if not (np.all(np.isfinite(proba)) and np.all(np.isfinite(out["torque_now_nm"]))):
            raise AssertionError("baseline answer not finite")
    else:
        from classifier.rig.dispatch import load_curves
        _check_curves(load_curves(path))


def kind_of(seed: Path) -> str:
    return {".clamp-model": "model", ".clamp-baseline": "baseline"}.get(seed.suffix, "rig")


def run_case(path: Path, kind: str) -> tuple[str, str]:
    """("ok" | "refused" | "crash", detail) of reading ``path``."""
    from classifier.errors import ClampError
    try:
        read_any(path, kind)
        return "ok", ""
    except ClampError as exc:
        msg = str(exc)
        if "\n" in msg or not msg.strip():
            return "crash", f"ClampError message not one line: {msg[:300]!r}"
        return "refused", msg
    except MemoryError:
        return "crash", "MemoryError"
    except Exception:  # noqa: BLE001 - anything else is the defect we look for
        return "crash", traceback.format_exc(limit=6)


def run_bytes(blob: bytes, name: str, kind: str, workdir: Path) -> tuple[str, str]:
    """Write ``blob`` as ``name`` in ``workdir`` and :func:`run_case` it."""
    path = workdir / name
    path.write_bytes(blob)
    try:
        return run_case(path, kind)
    finally:
        path.unlink(missing_ok=True)


def save_crash(blob: bytes, seed: Path, detail: str, corpus: Path = CORPUS) -> Path:
    """Keep a crashing case in the corpus (name: its hash and the seed's extension)."""
    corpus.mkdir(parents=True, exist_ok=True)
    digest = hashlib.sha256(blob).hexdigest()[:16]
    path = corpus / f"{digest}{''.join(seed.suffixes[-1:])}"
    path.write_bytes(blob)
    (corpus / f"{digest}.txt").write_text(detail.splitlines()[-1][:300] + "\n")
    return path


def seeds() -> list[Path]:
    return RIG_SEEDS + [MODEL_SEED, BASELINE_SEED]


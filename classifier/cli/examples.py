"""``clamp examples --out DIR``: copy the sample rig recordings that ship with the package into DIR.

The samples are ``datasets/rig_samples/`` (a wheel's copy under ``classifier/_bundled/``): the two
protocol recordings ``clamp predict`` answers with the shipped model (``protocol_1g_up.tdms``,
``protocol_2g_up.tdms``: 110-150 Hz up-sweeps at 1 Hz/s, 1 g and 2 g, one clamp) and short sweeps in every
format the readers know (2 s at 2 Hz/s: examples of the layouts, refused by ``clamp predict`` as another
protocol). None is a rig measurement. A file already in DIR is never overwritten: the command refuses
(status 2) before copying anything.

Example
-------
    clamp examples --out clamp-samples
    clamp predict clamp-samples/protocol_1g_up.tdms clamp-samples/protocol_2g_up.tdms
"""
from __future__ import annotations

import shutil
from pathlib import Path

from .errors import OK, UserError

#: the recordings of the protocol the shipped model was trained for (what `clamp predict` answers).
PROTOCOL_PAIR = ("protocol_1g_up.tdms", "protocol_2g_up.tdms")


def sample_files() -> list[Path]:
    """The bundled sample files (the checkout's ``datasets/rig_samples/`` or a wheel's copy)."""
    from ..resources import data_file

    folder = data_file("rig_samples")
    if not folder.is_dir():
        raise UserError(f"{folder}: the sample recordings are missing; reinstall clamp-classifier")
    return sorted(f for f in folder.iterdir() if f.is_file())


def run(args) -> int:
    out = Path(args.out)
    files = sample_files()
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out}: is a file, not a folder")
    clash = [f.name for f in files if (out / f.name).exists()]
    if clash:
        raise UserError(f"--out {out}: already holds {', '.join(clash)}; nothing copied (choose another folder)")
    try:
        out.mkdir(parents=True, exist_ok=True)
        for f in files:
            shutil.copyfile(f, out / f.name)
    except OSError as exc:
        raise UserError(f"--out {out}: {exc.strerror or exc}") from None
    print(f"{len(files)} sample files in {out}/: {', '.join(f.name for f in files)}")
    pair = " ".join(str(out / name) for name in PROTOCOL_PAIR)
    print(f"the shipped model's protocol (1 g and 2 g up-sweeps at 1 Hz/s, one clamp): clamp predict {pair}")
    return OK


def add_parser(sub):
    e = sub.add_parser("examples", help="copy the sample rig recordings into a folder",
                       description="Copy the sample rig recordings that ship with the package into DIR: two "
                                   "recordings of the shipped model's protocol and short sweeps in every file "
                                   "format; never overwrites a file.")
    e.add_argument("--out", required=True, metavar="DIR", help="folder to copy them into (created if missing)")
    e.set_defaults(func=run, _parser=e)
    return e

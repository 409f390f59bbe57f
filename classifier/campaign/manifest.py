"""The calibration campaign's manifest: which recordings were made of which clamp, in which session, at which
level and (where known) torque. TOML, documented with an example in ``datasets/campaigns/example.toml``::

    [campaign]
    name = "rig B, December"            # free text, copied into the report

    [fleet]                             # optional: the clamps you will inspect (the prior of every answer)
    installation_torque_nm = 10.0       # the tightening specification
    installation_scatter = 0.10         # relative (1 sigma, lognormal) scatter of the installed torque
    loosened_share = 0.10               # expected share of clamps loosened at inspection
    loosened_min_nm = 0.5               # a loosened clamp's torque: log-uniform from here to the specification

    [[recording]]
    file = "c01_s1_1g.tdms"             # relative to the manifest's folder
    clamp = "c01"                       # one clamp in one state: re-tightened, it is another clamp (or torque)
    session = "s1"                      # sensors mounted once; a clamp measured in two sessions is a repeat
    torque_nm = 5.0                     # omit where unknown
    level_g = 1.0                       # optional: read from the file's base channel

Instead of ``[[recording]]`` tables the manifest may name a CSV table, ``recordings = "recordings.csv"``, with
the columns ``file, clamp, session, torque_nm, level_g`` (the last two may be empty).

Three kinds of measurement, each optional: **labelled clamps** (a torque given), **repeat sessions** (a clamp
id in two or more sessions with the same torque, known or not: untouched between them) and the **fleet prior**.
Every problem is a :class:`CampaignError` naming the manifest, the entry and the value.

Example
-------
>>> c = read_manifest("datasets/campaigns/example.toml", check_files=False)
>>> c.name, len(c.sessions) > 0, c.fleet is not None
('example rig, two torques and a repeat', True, True)
"""
from __future__ import annotations

import csv
import difflib
import hashlib
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .. import limits
from ..errors import ClampError

__all__ = ["CampaignError", "Entry", "Fleet", "Campaign", "ClampSession", "read_manifest"]
#: N m; torques a label may give (the shipped law is calibrated 0.5-12 N m)
TORQUE_RANGE = (0.05, 50.0)
#: g; base levels a recording may state
LEVEL_RANGE = (0.01, 50.0)
_ENTRY_KEYS = ("file", "clamp", "session", "torque_nm", "level_g")
_FLEET_KEYS = ("installation_torque_nm", "installation_scatter", "loosened_share", "loosened_min_nm")
_TOP_KEYS = ("campaign", "fleet", "recording", "recordings")


class CampaignError(ClampError, ValueError):
    """A campaign manifest, or what it lists, cannot be used (one line naming the file, entry and value)."""


@dataclass(frozen=True)
class Entry:
    """One recording of the manifest."""

    file: Path
    clamp: str
    session: str
    torque_nm: float | None
    level_g: float | None
    where: str                     # "manifest.toml, recording 3" for messages


@dataclass(frozen=True)
class Fleet:
    """The clamps to be inspected: installation torque specification (N m), its lognormal scatter, the share
    expected loosened and the lower end (N m) of a loosened clamp's log-uniform torque."""

    installation_torque_nm: float
    installation_scatter: float = 0.10
    loosened_share: float = 0.10
    loosened_min_nm: float = 0.5


@dataclass(frozen=True)
class ClampSession:
    """The recordings of one clamp in one session (the unit the identification takes)."""

    clamp: str
    session: str
    torque_nm: float | None
    entries: tuple[Entry, ...]

    @property
    def files(self) -> list[Path]:
        return [e.file for e in self.entries]


@dataclass
class Campaign:
    """A parsed manifest: its path, name, sha256, entries, fleet prior (or None)."""

    path: Path
    name: str
    sha256: str
    entries: list[Entry]
    fleet: Fleet | None
    sessions: list[ClampSession] = field(default_factory=list)

    @property
    def labelled(self) -> list[ClampSession]:
        """Clamp sessions with a known torque."""
        return [s for s in self.sessions if s.torque_nm is not None]

    def repeat_groups(self) -> list[list[ClampSession]]:
        """Clamps measured in two or more sessions (untouched between them): one list per clamp."""
        by_clamp: dict[str, list[ClampSession]] = {}
        for s in self.sessions:
            by_clamp.setdefault(s.clamp, []).append(s)
        return [g for g in by_clamp.values() if len(g) >= 2]


def _number(value, what: str, where: str, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CampaignError(f"{where}: {what} must be a number, not {value!r}")
    x = float(value)
    if not (low <= x <= high):
        raise CampaignError(f"{where}: {what} = {x:g} is outside {low:g}-{high:g}")
    return x


def _unknown(keys, allowed, where: str):
    for k in keys:
        if k not in allowed:
            near = difflib.get_close_matches(k, allowed, n=1)
            hint = f" (did you mean {near[0]}?)" if near else f" (known: {', '.join(allowed)})"
            raise CampaignError(f"{where}: unknown key {k!r}{hint}")


def _file(root: Path, name, where: str, check: bool) -> Path:
    if not isinstance(name, str) or not name.strip():
        raise CampaignError(f"{where}: file must be a non-empty path, not {name!r}")
    path = (root / name).resolve() if not Path(name).is_absolute() else Path(name)
    if check and not path.is_file():
        folder = path.parent
        names = sorted(p.name for p in folder.iterdir()) if folder.is_dir() else []
        near = difflib.get_close_matches(path.name, names, n=1)
        hint = f"; did you mean {near[0]}?" if near else ""
        raise CampaignError(f"{where}: no such recording {name!r}{hint}")
    return path


def _entry(row: dict, root: Path, where: str, check: bool) -> Entry:
    _unknown(row, _ENTRY_KEYS, where)
    for k in ("file", "clamp", "session"):
        if k not in row or (isinstance(row[k], str) and not row[k].strip()):
            raise CampaignError(f"{where}: {k} is missing")
    clamp, session = row["clamp"], row["session"]
    if not isinstance(clamp, (str, int)) or not isinstance(session, (str, int)) or isinstance(clamp, bool):
        raise CampaignError(f"{where}: clamp and session must be names, not {clamp!r}, {session!r}")
    torque = row.get("torque_nm")
    level = row.get("level_g")
    torque = None if torque in (None, "") else _number(torque, "torque_nm", where, *TORQUE_RANGE)
    level = None if level in (None, "") else _number(level, "level_g (g)", where, *LEVEL_RANGE)
    return Entry(_file(root, row["file"], where, check), str(clamp).strip(), str(session).strip(), torque, level,
                 where)


def _csv_rows(path: Path, where: str) -> list[tuple[dict, str]]:
    if not path.is_file():
        raise CampaignError(f"{where}: no such recordings table {str(path)!r}")
    _check_size(path, "the recordings table")
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        header = [h.strip() for h in (reader.fieldnames or [])]
        _unknown(header, _ENTRY_KEYS, f"{path.name}, header")
        out = []
        for i, raw in enumerate(reader, start=2):
            row = {k.strip(): (v.strip() if isinstance(v, str) else v) for k, v in raw.items() if k is not None}
            for k in ("torque_nm", "level_g"):
                if row.get(k):
                    try:
                        row[k] = float(row[k])
                    except ValueError:
                        raise CampaignError(f"{path.name}, line {i}: {k} must be a number, not {row[k]!r}") from None
            out.append((row, f"{path.name}, line {i}"))
    return out


def _check_size(path: Path, what: str) -> None:
    try:
        limits.check_file_size(path, limits.MANIFEST_BYTES, what)
    except limits.LimitError as exc:
        raise CampaignError(f"{path}: {exc}") from None


def _fleet(table, where: str) -> Fleet | None:
    if table is None:
        return None
    if not isinstance(table, dict):
        raise CampaignError(f"{where}: [fleet] must be a table")
    _unknown(table, _FLEET_KEYS, f"{where}, [fleet]")
    if "installation_torque_nm" not in table:
        raise CampaignError(f"{where}, [fleet]: installation_torque_nm is missing")
    spec = _number(table["installation_torque_nm"], "installation_torque_nm", f"{where}, [fleet]", 0.5, 50.0)
    scatter = _number(table.get("installation_scatter", 0.10), "installation_scatter", f"{where}, [fleet]", 0.0, 1.0)
    share = _number(table.get("loosened_share", 0.10), "loosened_share", f"{where}, [fleet]", 0.0, 1.0)
    low = _number(table.get("loosened_min_nm", 0.5), "loosened_min_nm", f"{where}, [fleet]", 0.05, spec)
    if low >= spec:
        raise CampaignError(f"{where}, [fleet]: loosened_min_nm = {low:g} must be below the specification {spec:g}")
    return Fleet(spec, scatter, share, low)


def _sessions(entries: list[Entry], where: str) -> list[ClampSession]:
    groups: dict[tuple[str, str], list[Entry]] = {}
    for e in entries:
        groups.setdefault((e.clamp, e.session), []).append(e)
    out = []
    for (clamp, session), es in groups.items():
        torques = {e.torque_nm for e in es}
        if len(torques) > 1:
            raise CampaignError(f"{where}: clamp {clamp!r}, session {session!r}: its recordings give different "
                                f"torques ({', '.join('unknown' if t is None else f'{t:g}' for t in torques)})")
        out.append(ClampSession(clamp, session, es[0].torque_nm, tuple(es)))
    by_clamp: dict[str, set] = {}
    for s in out:
        by_clamp.setdefault(s.clamp, set()).add(s.torque_nm)
    for clamp, torques in by_clamp.items():
        if len(torques) > 1:
            raise CampaignError(f"{where}: clamp {clamp!r} has different torques in different sessions; a clamp "
                                "re-tightened is another clamp: give it another id")
    return out


def read_manifest(path, check_files: bool = True) -> Campaign:
    """Read and check a campaign manifest (module docstring). ``check_files``: every recording must exist."""
    path = Path(path)
    if not path.is_file():
        raise CampaignError(f"no such campaign manifest {str(path)!r}")
    _check_size(path, "the manifest")
    raw = path.read_bytes()
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise CampaignError(f"{path}: not a TOML manifest ({exc})") from None
    where = path.name
    _unknown(data, _TOP_KEYS, where)
    info = data.get("campaign", {})
    if not isinstance(info, dict):
        raise CampaignError(f"{where}: [campaign] must be a table")
    _unknown(info, ("name",), f"{where}, [campaign]")
    root = path.parent.resolve()
    rows: list[tuple[dict, str]] = []
    recs = data.get("recording", [])
    if not isinstance(recs, list) or not all(isinstance(r, dict) for r in recs):
        raise CampaignError(f"{where}: recording must be [[recording]] tables")
    rows += [(r, f"{where}, recording {i + 1}") for i, r in enumerate(recs)]
    if "recordings" in data:
        if not isinstance(data["recordings"], str):
            raise CampaignError(f"{where}: recordings must name a CSV table, not {data['recordings']!r}")
        rows += _csv_rows(root / data["recordings"], where)
    if not rows:
        raise CampaignError(f"{where}: lists no recording ([[recording]] tables or recordings = \"table.csv\")")
    entries = [_entry(r, root, w, check_files) for r, w in rows]
    seen: dict[Path, str] = {}
    for e in entries:
        if e.file in seen:
            raise CampaignError(f"{e.where}: {e.file.name} is listed twice (also {seen[e.file]})")
        seen[e.file] = e.where
    campaign = Campaign(path, str(info.get("name", path.stem)), hashlib.sha256(raw).hexdigest(), entries,
                        _fleet(data.get("fleet"), where))
    campaign.sessions = _sessions(entries, where)
    return campaign

"""Commands and paths a markdown text shows, and what about them is checkable (tests/test_readme.py).

A *command* is a shell line in a code block (fenced, or indented by four spaces; ``\\`` continues it,
``&&`` separates commands, ``#`` starts a comment) or an inline code span, that starts with ``clamp``,
``python``/``python3`` (after ``.venv/bin/``, ``~/clamp/bin/`` or any ``.../bin/`` prefix, and ``time``).
A *path* is an inline code span that starts with one of the repository's top-level folders.

Checks (:func:`problems`), one line per stale claim:

- ``clamp ...``: the sub-command exists; every ``--flag`` (also inside ``[...]``, the optional parts) is
  one of that sub-command's options; every file argument outside ``[...]`` exists in the checkout or was
  written by an earlier command of the same text (an output option's value, a folder's contents included).
  Upper-case words (``DIR``, ``B1``) are placeholders. A span directly followed by ``->`` is an example of
  a mistake: it must be refused (exit status 2, checked when run).
- ``python -m MODULE``: the module exists; ``python FILE.py``: the file exists and names every ``--flag``.
- paths: exist in the checkout (``classifier/_bundled/X`` as the checkout's ``X``, what ``setup.py`` copies),
  or are git-ignored places that commands write into (``out/``, ``datasets/generated/``).
"""
from __future__ import annotations

import argparse
import importlib.util
import re
import shlex
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
#: folders a path span may start with (the checkout's own); build/ and out/ are made by running.
TOP = ("classifier/", "datasets/", "docs/", "fmu_src/", "benchmarks/", "tests/", "examples/", ".ci/")
#: file-name endings that make an argument a file (else a word such as a family name).
FILE_ENDINGS = (".csv", ".tdms", ".mat", ".uff", ".toml", ".parquet", ".clamp-model", ".clamp-baseline",
                ".fmu", ".png", ".json", ".md", ".py", ".whl", ".npz")
_PREFIX = re.compile(r"^(?:time\s+)?(?:\S*/bin/)?")
_STARTS = ("clamp", "python", "python3")


@dataclass
class Command:
    """One command: its text (prefixes stripped), the line it is on, the optional parts' text, and whether
    the text shows it as a mistake (``->`` after it)."""

    text: str
    line: int
    optional: list = field(default_factory=list)
    mistake: bool = False

    @property
    def words(self) -> list[str]:
        return shlex.split(self.text, comments=True)


def _code_lines(text: str):
    """(line number, text) of every code line: fenced blocks and four-space indented blocks (continuations
    joined, comments kept for shlex)."""
    out, fenced, pending, start = [], False, "", 0
    lines = text.splitlines()
    for i, line in enumerate(lines, 1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        indented = line.startswith("    ") and not line.lstrip().startswith("|")
        if not (fenced or indented or pending):
            continue
        body = line.strip()
        if not pending:
            start = i
        if body.endswith("\\"):
            pending += body[:-1] + " "
            continue
        out.append((start, pending + body))
        pending = ""
    return out


def _spans(text: str):
    """(line number, span, mistake) of every inline code span outside code blocks; a span may run over a
    line break inside a paragraph (it is read with the break as a space)."""
    out, para = [], []                       # para: (line number, text) of the paragraph so far

    def flush():
        joined = " ".join(t for _, t in para)
        starts = np.cumsum([0] + [len(t) + 1 for _, t in para])
        for m in re.finditer(r"`([^`]+)`", joined):
            line = para[int(np.searchsorted(starts, m.start(), side="right")) - 1][0]
            out.append((line, m.group(1), joined[m.end():].lstrip().startswith("->")))
        para.clear()

    fenced = False
    for i, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
        if fenced or line.startswith("    ") or not line.strip() or line.lstrip().startswith("```"):
            flush()
            continue
        para.append((i, line.strip()))
    flush()
    return out


def _command(piece: str, line: int, mistake: bool = False) -> Command | None:
    piece = _PREFIX.sub("", piece.strip(), count=1)
    piece = re.sub(r"^python3? -m classifier\.cli\b", "clamp", piece)
    if piece.split(" ", 1)[0] not in _STARTS:
        return None
    optional = re.findall(r"\[([^\[\]]*)\]", piece)
    return Command(re.sub(r"\[[^\[\]]*\]", " ", piece).strip(), line, optional, mistake)


def commands(text: str) -> list[Command]:
    """Every command the text shows, in order (code blocks and inline spans by line)."""
    found = []
    for line, body in _code_lines(text):
        for piece in body.split("&&"):
            c = _command(piece, line)
            if c is not None:
                found.append(c)
    for line, span, mistake in _spans(text):
        c = _command(span, line, mistake)
        if c is not None:
            found.append(c)
    return sorted(found, key=lambda c: c.line)


def paths(text: str) -> list[tuple[int, str]]:
    """(line, path) of every inline span that names a file or folder of the checkout."""
    return [(line, s) for line, s, _ in _spans(text) if s.startswith(TOP) and " " not in s]


def _placeholder(word: str) -> bool:
    return bool(re.fullmatch(r"[A-Z][A-Z0-9_]*(=[A-Z][A-Z0-9_]*)?(\.\.\.)?|\.\.\.|N|-", word))


def _is_file(word: str) -> bool:
    return not word.startswith("-") and not _placeholder(word) and ("/" in word or word.endswith(FILE_ENDINGS))


def _subparsers(parser: argparse.ArgumentParser) -> dict:
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            return a.choices
    return {}


def resolve(parser: argparse.ArgumentParser, words: list[str]) -> tuple[argparse.ArgumentParser, list[str], str]:
    """The (sub-)parser ``words`` select, the words left, and a problem ('' if none)."""
    name = ["clamp"]
    while words and _subparsers(parser):
        choices = _subparsers(parser)
        if words[0].startswith("-"):
            break
        if _placeholder(words[0]):
            return parser, [], "placeholder"
        if words[0] not in choices:
            return parser, words, f"`{' '.join(name)}` has no sub-command {words[0]!r}"
        parser, name, words = choices[words[0]], name + [words[0]], words[1:]
    return parser, words, ""


def _is_output(action) -> bool:
    names = " ".join(action.option_strings) + " " + (action.dest or "")
    return bool(re.search(r"out|report|plot", names))


def check_clamp(cmd: Command, parser, produced: set) -> list[str]:
    """Problems of one ``clamp`` command; the files it writes are added to ``produced``."""
    words = cmd.words[1:]
    sub, rest, problem = resolve(parser, words)
    if problem == "placeholder":
        return []
    if problem:
        return [] if cmd.mistake else [f"line {cmd.line}: {problem}"]
    out, opts = [], sub._option_string_actions
    optional_words = [w for part in cmd.optional for w in shlex.split(part)]
    for w in rest + optional_words:
        flag = w.split("=", 1)[0]
        if flag.startswith("--") and flag != "--" and flag not in opts and not cmd.mistake:
            out.append(f"line {cmd.line}: `{cmd.text}`: {sub.prog} has no option {flag}")
    action = None
    for w in rest:
        if w.startswith("-"):
            action = opts.get(w.split("=", 1)[0])
            continue
        if re.fullmatch(r"[A-Za-z_]\w*=\S+", w):       # NAME=FILE: the file is what must exist
            w = w.split("=", 1)[1]
        if action is not None and _is_output(action):
            produced.add(w.rstrip("/"))
        elif _is_file(w) and not _exists(w, produced):
            out.append(f"line {cmd.line}: `{cmd.text}`: {w}: no such file in the checkout, nor written before")
        if action is not None and action.nargs in (None, "?"):
            action = None
    return out


def _exists(word: str, produced: set) -> bool:
    """``word`` is a file or folder of the checkout (a wheel's ``classifier/_bundled/X`` as ``X``), one an
    earlier command wrote, or a git-ignored place commands write into (``out/``, ``datasets/generated/``)."""
    w = word.rstrip("/")
    if any(w == p or w.startswith(p + "/") for p in produced):
        return True
    if w.startswith("/"):
        return Path(w).exists()
    if w.startswith("~"):
        return False
    rel = w.replace("classifier/_bundled/", "", 1)
    if any((ROOT / x).exists() or list(ROOT.glob(x)) for x in {w, rel}):
        return True
    return subprocess.run(["git", "check-ignore", "-q", word], cwd=ROOT).returncode == 0


def check_python(cmd: Command) -> list[str]:
    """Problems of one ``python ...`` command (venv, pip and pytest lines are not checked)."""
    words = cmd.words
    if len(words) > 2 and words[1] == "-m":
        module = words[2]
        if module in ("venv", "pip", "pytest") or module == "classifier.cli":
            return []
        if importlib.util.find_spec(module.split(".")[0]) is None or _module_file(module) is None:
            return [f"line {cmd.line}: `{cmd.text}`: no module {module}"]
        return []
    if len(words) > 1 and words[1].endswith(".py"):
        script = ROOT / words[1]
        if not script.is_file():
            return [f"line {cmd.line}: `{cmd.text}`: no such script {words[1]}"]
        source = script.read_text()
        flags = [w.split("=")[0] for w in words[2:] + [x for p in cmd.optional for x in shlex.split(p)]
                 if w.startswith("--")]
        return [f"line {cmd.line}: `{cmd.text}`: {words[1]} has no option {f}" for f in flags
                if f'"{f}"' not in source]
    return []


def _module_file(module: str):
    try:
        return importlib.util.find_spec(module)
    except (ImportError, ValueError):
        return None


def problems(text: str, parser) -> list[str]:
    """Every stale claim of ``text``: its commands (flags, sub-commands, input files) and named paths."""
    out, produced = [], set()
    for cmd in commands(text):
        head = cmd.words[0] if cmd.words else ""
        out += check_clamp(cmd, parser, produced) if head == "clamp" else check_python(cmd)
    for line, p in paths(text):
        if not _exists(p, set()):
            out.append(f"line {line}: `{p}`: no such file or folder in the checkout")
    return out

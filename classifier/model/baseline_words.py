"""The baseline model's inputs in words, for the reasons an answer is outside the training domain.

A domain reason names an input (``pair_rel_f_res_lo_hz = 0.031 is above ...``); an engineer reads
"the change of the resonance frequency at the lowest level since the baseline (relative) = 0.031 is above
...". :func:`input_words` gives the words of one input, :func:`reason_in_words` rewrites a reason.

Example
-------
>>> input_words("pair_rel_f_res_lo_hz")
'the relative change since the baseline of resonance frequency at the lowest level'
>>> input_words("a_feat_T_peak_hi")
"the baseline session's peak transmissibility at the highest level"
"""
from __future__ import annotations

import re

from ..features import FEATURES

_KIND = {"rel": "the relative change since the baseline of", "log": "the log ratio (today over baseline) of",
         "diff": "the change since the baseline of"}
_PER_LEVEL = re.compile(r"^(?P<stub>.+?)_(?P<tag>lo|hi)(?P<suffix>_[a-z]+)?$")


def _feature_words(name: str) -> str:
    m = _PER_LEVEL.match(name)
    by_name = {f.name: f.description for f in FEATURES}
    text = by_name.get(name)
    if text is None:
        return name.replace("_", " ")
    short = re.split(r" \(|, |; | ~", text)[0]
    if m and "level" not in short:
        short += f" at the {'lowest' if m.group('tag') == 'lo' else 'highest'} level"
    return short


def input_words(name: str) -> str:
    """Words for one input of the baseline model (a pair feature, a baseline-session feature, the
    installation torque); the name itself when unknown."""
    if name.startswith("pair_log10_frac_gap_"):
        level = "lowest" if name.endswith("_lo") else "highest"
        return f"the change of the curve's shape since the baseline at the {level} level (log10 of 1 - FRAC)"
    m = re.match(r"^pair_(rel|log|diff)_(.+)$", name)
    if m:
        return f"{_KIND[m.group(1)]} {_feature_words(m.group(2))}"
    for prefix, who in (("a_feat_", "the baseline session's"), ("b_feat_", "today's session's")):
        if name.startswith(prefix):
            return f"{who} {_feature_words(name[len(prefix):])}"
    if name == "log_torque_install":
        return "the installation torque (log)"
    return name


def reason_in_words(reason: str, names) -> str:
    """``reason`` with every input name of ``names`` replaced by its words (longest names first)."""
    for n in sorted(names, key=len, reverse=True):
        reason = re.sub(rf"(?<![A-Za-z0-9_]){re.escape(n)}(?![A-Za-z0-9_])", input_words(n), reason)
    return reason.replace("Mahalanobis distance", "joint distance")

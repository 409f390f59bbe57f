"""The training report's pictures, drawn for a test engineer: titles in words, feature names whole, the
severity thresholds in N m, and a caption saying what the numbers are and what a good picture looks like.

- :func:`plot_confusion`: true class (rows) against answered class (columns), each cell its count and its
  share of the true class (the row);
- :func:`plot_calibration`: reliability curves, one per class (one against the rest);
- :func:`plot_importance`: permutation importance, bars sorted, the largest on top;
- :func:`plot_features_vs_torque`: the most important features against torque, coloured by severity.

Every picture is saved with a tight bounding box, so no title, label or caption is cut off.
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from ..features import FEATURES
from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM

_COLORS = {"severe": "tab:red", "loose": "tab:orange", "tight": "tab:green"}

_SET_WORDS = {"two_level_hysteresis": "two levels, up and down sweeps", "two_level_curve": "two levels, curves",
              "two_level_peak": "two levels, peaks only", "one_level_hysteresis": "one level, up and down sweeps",
              "one_level_curve": "one level, curve", "one_level_peak": "one level, peak only"}


def set_label(name: str) -> str:
    """A feature set's name in words (for titles)."""
    return _SET_WORDS.get(name, name.replace("_", " "))


def feature_label(name: str, width: int = 48) -> str:
    """A feature's description in words with its unit and its name (for axes), wrapped onto lines of at
    most ``width`` characters, never cut short."""
    f = next((f for f in FEATURES if f.name == name), None)
    if f is None:
        return name
    return "\n".join(textwrap.wrap(f"{f.description} [{f.unit}] ({f.name})", width, break_on_hyphens=False,
                                   break_long_words=False))


def class_labels() -> list[str]:
    """The severity classes with their torque bands, e.g. ``"severe\\n< 3 N m"``."""
    lo, hi = SEVERITY_THRESHOLDS_NM
    return [f"severe\n< {lo:g} N m", f"loose\n{lo:g}-{hi:g} N m", f"tight\n>= {hi:g} N m"]


def _plt():
    import matplotlib  # ~1 s: only when the report draws its pictures

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path, dpi: int = 120) -> None:
    fig.savefig(path, dpi=dpi, bbox_inches="tight", pad_inches=0.15)
    _plt().close(fig)


def _caption(fig, ax, text: str, width: int = 70) -> None:
    """``text`` under everything ``ax`` draws (its tick labels and axis label included)."""
    fig.canvas.draw()
    box = ax.get_tightbbox(fig.canvas.get_renderer()).transformed(fig.transFigure.inverted())
    fig.text(box.x0, box.y0 - 0.02, "\n".join(textwrap.wrap(text, width)), ha="left", va="top", fontsize=8,
             color="0.25")


def plot_confusion(confusion, title: str, path: Path) -> None:
    """Confusion matrix (rows true, columns answered) with counts and each cell's share of its true class."""
    plt = _plt()
    c = np.asarray(confusion, dtype=float)
    frac = c / np.maximum(c.sum(axis=1, keepdims=True), 1)
    fig, ax = plt.subplots(figsize=(5.2, 4.6))
    ax.imshow(frac, cmap="Blues", vmin=0, vmax=1)
    for i in range(c.shape[0]):
        for j in range(c.shape[1]):
            ax.text(j, i, f"{int(c[i, j])}\n{frac[i, j]:.0%}", ha="center", va="center",
                    color="white" if frac[i, j] > 0.5 else "black", fontsize=9)
    ax.set_xticks(range(3), class_labels())
    ax.set_yticks(range(3), class_labels())
    ax.set_xlabel("answered class (the most probable)")
    ax.set_ylabel("true class (installation torque)")
    ax.set_title("\n".join(textwrap.wrap(title, 60)), fontsize=9)
    _caption(fig, ax, "Each cell: the number of clamps, and their share of all clamps of that true class (the "
                  "row; each row adds up to 100 %). A good model puts most of each row on the diagonal.")
    _save(fig, path)


def reliability(y, p, weight=None, n_bins: int = 8):
    """Weighted reliability curve: per quantile bin of p, (mean p, weighted frequency of y == 1)."""
    y, p = np.asarray(y, float), np.asarray(p, float)
    w = np.ones_like(p) if weight is None else np.asarray(weight, float)
    edges = np.unique(np.quantile(p, np.linspace(0, 1, n_bins + 1)))
    idx = np.clip(np.searchsorted(edges, p, side="right") - 1, 0, len(edges) - 2)
    mean, freq = [], []
    for b in range(len(edges) - 1):
        sel = idx == b
        if sel.any():
            mean.append(np.average(p[sel], weights=w[sel]))
            freq.append(np.average(y[sel], weights=w[sel]))
    return np.array(mean), np.array(freq)


def plot_calibration(rank, proba, title: str, path: Path, class_weight=None, n_bins: int = 8) -> None:
    """Reliability diagram per class (one vs rest), quantile bins. ``class_weight`` (per rank) re-weights the
    rows, e.g. 1 / training prior for probabilities stated for equal class frequencies."""
    plt = _plt()
    rank = np.asarray(rank)
    w = None if class_weight is None else np.asarray(class_weight, float)[rank]
    fig, ax = plt.subplots(figsize=(5.0, 4.4))
    ax.plot([0, 1], [0, 1], "k:", lw=1, label="perfectly calibrated")
    for k, (name, label) in enumerate(zip(SEVERITIES, class_labels())):
        yk = (rank == k).astype(int)
        if yk.min() == yk.max():
            continue
        mean, frac = reliability(yk, proba[:, k], w, n_bins)
        ax.plot(mean, frac, "o-", color=_COLORS[name], label=label.replace("\n", " "))
    ax.set_xlim(-0.02, 1.02)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("probability the model gave the class")
    ax.set_ylabel("share of those clamps that were of the class" + ("\n(classes weighted equal)" if w is not None
                                                                   else ""))
    ax.set_title("\n".join(textwrap.wrap(title, 60)), fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    _caption(fig, ax, f"Clamps grouped by the probability given ({n_bins} groups of equal size per class). Good: the "
                  "points lie on the dotted diagonal, e.g. of the clamps given 30 % 'severe', 30 % were severe.")
    _save(fig, path)


def plot_importance(importance: dict[str, float], title: str, path: Path) -> None:
    """Permutation importance as horizontal bars, sorted, the most important on top, names whole."""
    plt = _plt()
    items = sorted(importance.items(), key=lambda kv: kv[1], reverse=True)
    labels = [feature_label(n, 60) for n, _ in items]
    heights = np.array([0.30 + 0.15 * lab.count("\n") for lab in labels])   # inches per bar: its label's lines
    fig, ax = plt.subplots(figsize=(8.0, 1.0 + heights.sum()))
    y = -(np.cumsum(heights) - heights / 2)                                   # each label centred in its slot
    ax.barh(y, [v for _, v in items], height=0.2, color="tab:blue")
    ax.set_ylim(-heights.sum(), 0.0)
    ax.set_yticks(y, labels)
    ax.tick_params(axis="y", labelsize=7)
    ax.axvline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel("rise of the ranked probability score when the feature is shuffled\n"
                  "(larger: the model relies on it more; near 0: it adds nothing)", fontsize=9)
    ax.set_title("\n".join(textwrap.wrap(title, 80)), fontsize=9)
    _save(fig, path)


def plot_features_vs_torque(frame, features: list[str], path: Path, paper: dict | None = None) -> None:
    """Scatter of each feature against torque, coloured by severity; the paper's values as black stars."""
    plt = _plt()
    n = len(features)
    cols = 3
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.2 * rows), squeeze=False)
    for ax, name in zip(axes.ravel(), features):
        for sev, label in zip(SEVERITIES, class_labels()):
            sel = frame["severity"] == sev
            ax.scatter(frame.loc[sel, "torque_nm"], frame.loc[sel, name], s=5, alpha=0.5, color=_COLORS[sev],
                       label=label.replace("\n", " "))
        if paper:
            t = list(paper)
            v = [paper[k].get(name, np.nan) for k in t]
            ax.scatter(t, v, marker="*", s=90, color="black", label="paper (Tables 3-5)", zorder=3)
        ax.set_xlabel("torque (N m)")
        ax.set_ylabel(feature_label(name, 40), fontsize=7)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path, dpi=110)

"""The report's pictures for a test engineer (issue 25): importance bars sorted with whole names, the
confusion matrix's classes with their torque bands, every picture saved whole (nothing cut off)."""
import numpy as np
import pytest

from classifier.features import FEATURES
from classifier.training_report import figures
from classifier.severity import SEVERITY_THRESHOLDS_NM


def test_feature_labels_are_whole():
    for f in FEATURES:
        label = figures.feature_label(f.name).replace("\n", " ")
        assert f.description in label and f"[{f.unit}]" in label and f.name in label
        assert "..." not in label or "..." in f.description
        assert all(len(line) <= 48 or " " not in line for line in figures.feature_label(f.name).split("\n"))


def test_class_labels_name_the_thresholds():
    lo, hi = SEVERITY_THRESHOLDS_NM
    assert figures.class_labels() == [f"severe\n< {lo:g} N m", f"loose\n{lo:g}-{hi:g} N m", f"tight\n>= {hi:g} N m"]


@pytest.fixture
def drawn(monkeypatch):
    """The figure each plot function saves, kept open for inspection (and saved as it would be)."""
    kept = []

    def keep(fig, path, dpi=120):
        fig.canvas.draw()
        kept.append(fig)
    monkeypatch.setattr(figures, "_save", keep)
    return kept


def test_importance_bars_sorted_largest_on_top(drawn, tmp_path):
    names = [f.name for f in FEATURES[:12]]
    values = np.random.default_rng(1).normal(0.01, 0.02, len(names))
    figures.plot_importance(dict(zip(names, values)), "t", tmp_path / "i.png")
    [fig] = drawn
    ax = fig.axes[0]
    bars = sorted(ax.patches, key=lambda b: -b.get_y())                     # top to bottom
    widths = [b.get_width() for b in bars]
    assert widths == sorted(widths, reverse=True) and len(widths) == len(names)
    ticks = sorted(zip(ax.get_yticks(), [t.get_text() for t in ax.get_yticklabels()]), key=lambda t: -t[0])
    by_value = [n for n, _ in sorted(zip(names, values), key=lambda kv: -kv[1])]
    assert [t.rsplit("(", 1)[1].rstrip(")") for _, t in ticks] == by_value   # each bar carries its own name
    # the labels' text does not overlap: each label's box lies inside its own slot
    r = fig.canvas.get_renderer()
    boxes = sorted((t.get_window_extent(r) for t in ax.get_yticklabels()), key=lambda b: -b.y0)
    assert all(a.y0 >= b.y1 - 1 for a, b in zip(boxes, boxes[1:]))


def test_confusion_and_calibration_say_what_they_show(drawn, tmp_path):
    figures.plot_confusion([[5, 1, 0], [2, 3, 1], [0, 1, 4]], "held out: balanced accuracy 0.7", tmp_path / "c.png")
    rng = np.random.default_rng(0)
    p = rng.dirichlet([1, 1, 1], 300)
    figures.plot_calibration(np.array([rng.choice(3, p=q) for q in p]), p, "calibration", tmp_path / "k.png")
    conf, cal = drawn
    text = " ".join(t.get_text().replace("\n", " ") for t in conf.texts)
    assert "share of all clamps of that true class" in text and "100 %" in text
    assert [t.get_text() for t in conf.axes[0].get_xticklabels()] == figures.class_labels()
    assert "dotted diagonal" in " ".join(t.get_text().replace("\n", " ") for t in cal.texts)
    for fig in (conf, cal):            # the caption lies below the axes' labels, not over them
        r = fig.canvas.get_renderer()
        ax_box = fig.axes[0].get_tightbbox(r)
        assert all(t.get_window_extent(r).y1 <= ax_box.y0 + 1 for t in fig.texts)

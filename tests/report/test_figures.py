"""Figure helpers: the PSS labels at the right edge of a time history never overlap, and levels that
coincide are said once."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from pss.report.figures import SIM_STYLE, _join_labels, _label_right  # noqa: E402


def test_labels_of_one_level_are_joined():
    assert _join_labels(["I stable", "II unstable"]) == "I stable; II unstable"
    assert _join_labels(["III stable", "III stable (after pulse)"]) == "III stable (held, after pulse)"


def test_right_labels_do_not_overlap():
    fig, ax = plt.subplots(figsize=(6, 2.5))
    ax.set_ylim(0, 100)
    _label_right(ax, [(10.0, "I stable"), (10.5, "II unstable"), (12.0, "III stable"), (50.0, "IV stable"),
                      (51.0, "V unstable"), (99.0, "VI stable")])
    texts = [t for t in ax.texts]
    fig.canvas.draw()
    boxes = sorted((t.get_window_extent() for t in texts), key=lambda b: b.y0)
    assert len(texts) == 3  # three levels: 10-12, 50-51, 99
    for a, b in zip(boxes, boxes[1:]):
        assert a.y1 <= b.y0 + 0.5, (a, b)  # stacked, never on top of each other
    plt.close(fig)


def test_jsbsim_and_appendix_a_both_visible_where_they_coincide():
    a, j = SIM_STYLE["appendix_a"], SIM_STYLE["jsbsim"]
    assert j["zorder"] > a["zorder"] and j["lw"] < a["lw"] and j["ls"] != "-"  # narrow dashes over a wide line
    assert "on top" in j["label"] and "beneath" in a["label"]

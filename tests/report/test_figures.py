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


def test_branch_diagram_draws_cycle_envelopes_stable_solid_unstable_dashed(tmp_path, monkeypatch):
    """Each family is drawn as two curves (max and min along the orbit) per panel, split where its
    stability changes; an orbit failing its Floquet self-test is drawn dashed."""
    import pandas as pd

    from pss.report import figures

    br = pd.DataFrame({"segment": [0, 0, 0], "branch": ["I"] * 3, "da_deg": [0.0, 1.0, 2.0], "p": [0.0, 0.1, 0.2],
                       "alpha_deg": [3.0, 3.0, 3.0], "beta_deg": [0.0, 1.0, 2.0], "stable": [True] * 3,
                       "attractor": [True] * 3})
    cyc = pd.DataFrame({"family": [0] * 4, "da_deg": [1.0, 1.2, 1.4, 1.6], "stable": [True, True, False, False],
                        "floquet_ok": [True, True, True, False], "p_min": [0.1, 0.0, -0.1, -0.2],
                        "p_max": [0.1, 0.2, 0.3, 0.4], "alpha_min_deg": [3.0] * 4, "alpha_max_deg": [4.0] * 4,
                        "beta_min_deg": [1.0] * 4, "beta_max_deg": [2.0] * 4})
    drawn = []
    real_plot = figures.plt.Axes.plot

    def spy(ax, *a, **kw):
        if kw.get("color") == figures.CYCLE_COLOR:
            drawn.append((len(a[0]), kw["ls"]))
        return real_plot(ax, *a, **kw)

    monkeypatch.setattr(figures.plt.Axes, "plot", spy)
    out = figures.branch_diagram(br, tmp_path / "b.png", "test", cycles=cyc)
    assert out.exists()
    # 3 panels x (min, max) x (stable run of 3 points with the join, unstable run of 2)
    assert sorted(drawn) == sorted([(3, "-"), (2, figures.CYCLE_STYLE[False]["ls"])] * 6)

"""AlphaTable's scalar fast path gives bit-identical values to its array path (an exact identity:
the same IEEE operations on the same operands), inside, outside, on breakpoints and at the ends."""

import numpy as np

from pss.core.model.airplane import AlphaTable


def test_scalar_path_bit_identical_to_array_path():
    rng = np.random.default_rng(7)
    a = np.sort(rng.uniform(-0.3, 0.8, 9))
    t = AlphaTable(tuple(a), tuple(rng.normal(size=9)))
    xs = np.concatenate([rng.uniform(-0.5, 1.0, 400), a, [a[0] - 1e-12, a[-1] + 1e-12, -0.0, 0.0]])
    arr = t(xs)  # array path
    for x, y in zip(xs, arr):
        for arg in (float(x), np.float64(x)):
            s = t(arg)
            assert isinstance(s, np.float64)
            assert s.tobytes() == np.float64(y).tobytes(), (x, s, y)
    assert np.isnan(t(float("nan")))

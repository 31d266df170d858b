"""The moving average every learning curve is smoothed with, and its window."""

from __future__ import annotations

import pytest

from rewardlab.agents.curves import moving_average, window_for
from rewardlab.errors import ConfigError


def test_moving_average_is_trailing_and_full_length() -> None:
    assert moving_average([1, 2, 3, 4], 2).tolist() == [1.0, 1.5, 2.5, 3.5]
    assert moving_average([[0, 2], [4, 4]], 5).tolist() == [[0.0, 1.0], [4.0, 4.0]]
    with pytest.raises(ConfigError, match="window"):
        moving_average([1.0], 0)


def test_the_window_gives_about_25_averaged_points_as_the_page_does() -> None:
    # chart.js: Math.max(1, Math.round(n / 25)); n / 25 is never a half, so both round alike.
    assert [window_for(n) for n in (1, 12, 13, 25, 500, 1000)] == [1, 1, 1, 1, 20, 40]

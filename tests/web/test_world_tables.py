"""The page's tables come from what each world says about itself."""

from __future__ import annotations

import pytest

from rewardlab.envs.maps import load_map
from rewardlab.envs.tables import tables as world_tables
from rewardlab.errors import ConfigError
from rewardlab.web import worlds
from rewardlab.web.schemas import WorldIn


def test_a_grid_maps_tables_carry_its_rows_rules_and_arrows() -> None:
    tables = world_tables(load_map("slippery"))
    assert tables["rows"] == ["S...", ".X.X", "...X", "X..G"]
    assert (tables["danger"], tables["slip"]) == ("end", 2 / 3)
    assert tables["arrows"] == ["↑", "→", "↓", "←"]
    assert tables["action_names"] == ["up", "right", "down", "left"]


def test_the_line_maps_tables_have_one_row_no_rules_and_two_arrows() -> None:
    tables = world_tables(load_map("line-danger"))
    assert (tables["rows"], tables["n_rows"], tables["n_cols"]) == (["S.X.G"], 1, 5)
    assert (tables["danger"], tables["slip"]) == (None, 0.0)
    assert tables["arrows"] == ["←", "→"]


@pytest.mark.parametrize("body", [{"danger": "end"}, {"slip": 0.1}, {"danger": "end", "slip": 0.1}])
def test_a_rule_the_line_lacks_is_refused_by_name(body: dict[str, object]) -> None:
    with pytest.raises(ConfigError) as caught:
        worlds.world_from(WorldIn.model_validate({"map": "line", **body}))
    field = next(iter(body))
    assert str(caught.value) == f"{field} does not apply to the 1-D map 'line'; leave it out"
    assert caught.value.field == field


def test_a_built_in_grid_takes_the_requests_rules_and_settings() -> None:
    body = {"map": "chapter", "danger": "restart", "slip": 0.2, "max_steps": 9}
    world = worlds.world_from(WorldIn.model_validate(body))
    assert world.rules() == {"danger": "restart", "slip": 0.2}
    assert (world.name, world.max_steps) == ("chapter", 9)

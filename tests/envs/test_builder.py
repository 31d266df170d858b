"""The vectorised grid builder against a plain cell-by-cell reference of the same rules."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rewardlab as rl
from tests.envs.test_layout import valid_maps
from tests.reference import reference_outcomes


@settings(max_examples=80, deadline=None)
@given(
    valid_maps(),
    st.sampled_from([0.0, 0.2, 2 / 3]),
    st.sampled_from(["continue", "end", "restart"]),
    st.sampled_from(["none", "closer", "potential"]),
)
def test_every_outcome_matches_the_reference(
    text: str, slip: float, danger: str, shaping: str
) -> None:
    world = rl.GridWorld.from_text(text, slip=slip, danger=danger, shaping=shaping)
    mdp = world.mdp()
    expected = reference_outcomes(text, slip=slip, danger_mode=danger, shaping=shaping)
    for (state, action), outcomes in expected.items():
        built = [
            (
                float(mdp.prob[state, action, k]),
                int(mdp.next_state[state, action, k]),
                float(mdp.reward[state, action, k]),
                bool(mdp.terminated[state, action, k]),
            )
            for k in range(mdp.n_outcomes)
        ]
        assert len(built) == len(outcomes)
        for (p, s2, r, ended), (p_ref, s2_ref, r_ref, ended_ref) in zip(
            built, outcomes, strict=True
        ):
            assert (s2, ended) == (s2_ref, ended_ref)
            assert p == pytest.approx(p_ref, abs=1e-15)
            assert r == pytest.approx(r_ref, abs=1e-12)
    acting = {state for state, _ in expected}
    assert set(range(mdp.n_states)) - acting == set(map(int, mdp.terminal_mask.nonzero()[0]))

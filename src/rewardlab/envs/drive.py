"""Driving the robot by hand (the chapter's simulator, 8.9): the score between key presses.

The terminal's ``rewardlab play`` and the notebook's ``Simulator`` widget both keep their
game here. Each move goes through the world's Gymnasium adapter, so the rewards and the
messages ("hit the wall: -5") are the world's own; what an interface adds is only how it
says to start again (a key, a button).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from rewardlab.envs.gym_adapter import TabularEnv
from rewardlab.envs.maps import World
from rewardlab.envs.mdp import Ending, Event, describe

ENDING_SENTENCES = {
    Ending.GOAL: "Goal reached!",
    Ending.SMALL_GOAL: "Small goal reached: the episode is over, but the goal pays more.",
    Ending.DANGER: "The episode ended in danger.",
    Ending.TIME_LIMIT: "Time is up.",
}
"""What the player is told when an episode ends, by how it ended."""


@dataclass
class Episode:
    """What the player has done since the last reset."""

    states: list[int]
    moves: list[str] = field(default_factory=list)
    rewards: list[float] = field(default_factory=list)
    events: list[str] = field(default_factory=list)
    messages: list[str] = field(default_factory=list)
    over: bool = False
    ending: Ending | None = None
    """How the episode ended, once it is over."""

    @property
    def total(self) -> float:
        return float(sum(self.rewards))

    @property
    def reached_goal(self) -> bool:
        """Whether the episode ended at the goal (the small goal is no success)."""
        return self.ending is Ending.GOAL

    def to_dict(self) -> dict[str, Any]:
        return {
            "path": self.states,
            "moves": self.moves,
            "rewards": self.rewards,
            "total_reward": self.total,
            "steps": len(self.moves),
            "ending": self.ending.label if self.ending is not None else None,
            "reached_goal": self.reached_goal,
        }


class Drive:
    """One world, the current episode and the last message.

    ``again`` is how the interface says to start a new episode ("Press r to play again.");
    ``over`` what it says when a move is asked for after the episode ended.
    """

    def __init__(self, world: World, *, seed: int, again: str, over: str) -> None:
        self.world = world
        self.env = TabularEnv(world)
        self.action_names = self.env.mdp.action_names
        self.again, self.over = again, over
        state, _ = self.env.reset(seed=seed)
        self.episode = Episode([state])
        self.finished: list[Episode] = []
        self.message = "Start moving the robot."

    @property
    def state(self) -> int:
        return int(self.env.state)

    @property
    def current_reward(self) -> float:
        return self.episode.rewards[-1] if self.episode.rewards else 0.0

    def reset(self) -> None:
        """Put the robot back at the start for a new episode (the old one is kept)."""
        self.finished.append(self.episode)
        state, _ = self.env.reset()
        self.episode = Episode([state])
        self.message = "New episode: the robot is back at the start."

    def move(self, name: str) -> bool:
        """Try the move ``name`` (``up``, ``right``, …); whether a step was taken (a bump
        into a wall is one; a move after the episode ended, or one the world lacks, not)."""
        if self.episode.over:
            self.message = self.over
            return False
        if name not in self.action_names:
            self.message = f"This world only moves {' and '.join(self.action_names)}."
            return False
        before = self.env.state
        _, reward, terminated, truncated, info = self.env.step(self.action_names.index(name))
        # On a slip the robot went elsewhere than asked: name the way it really went.
        went = self._direction(before, self.env.state) if info["slipped"] else name
        self.episode.states.append(self.state)
        self.episode.moves.append(name)
        self.episode.rewards.append(reward)
        self.episode.events.append(info["event"])
        # The page says the same words: "moved right: -1", "hit the wall: -5".
        event = Event[info["event"].upper()]
        self.message = describe(
            event, reward, info["slipped"], went, restarted=self.env.restarts(event)
        )
        if terminated or truncated:
            self.episode.over = True
            self.episode.ending = Ending[info["ending"].upper()]
            said = ENDING_SENTENCES[self.episode.ending]
            self.message += f"  {said} Total reward {self.episode.total:+g}. {self.again}"
        self.episode.messages.append(self.message)
        return True

    def _direction(self, before: int, after: int) -> str | None:
        """The move that leads from one cell to a neighbouring one, if any does."""
        n_cols = self.world.shape[1]
        step = (after // n_cols - before // n_cols, after % n_cols - before % n_cols)
        for name, delta in zip(self.action_names, self.world.deltas, strict=True):
            if delta == step:
                return name
        return None

    def to_dict(self) -> dict[str, Any]:
        episodes = [*self.finished, self.episode]
        return {"map": self.world.name, "episodes": [e.to_dict() for e in episodes if e.moves]}

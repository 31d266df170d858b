"""An independent, deliberately plain value iteration to check the library against.

It reads the map text itself and applies the chapter's rules with dictionaries and loops,
sharing no code with rewardlab's builder or planner.
"""

from __future__ import annotations

MOVES = {0: (-1, 0), 1: (0, 1), 2: (1, 0), 3: (0, -1)}


def reference_values(
    text: str,
    gamma: float,
    *,
    goal: float = 10.0,
    step: float = -1.0,
    wall: float = -5.0,
    danger: float = -10.0,
    small_goal: float = 2.0,
) -> dict[tuple[int, int], float]:
    """V*(cell) for a deterministic map with danger that carries on."""
    grid = [line.replace(" ", "") for line in text.strip().splitlines() if line.strip()]
    rows, cols = len(grid), len(grid[0])
    cells = [(r, c) for r in range(rows) for c in range(cols) if grid[r][c] != "#"]
    value = {cell: 0.0 for cell in cells}
    for _ in range(100_000):
        delta = 0.0
        for r, c in cells:
            if grid[r][c] in "Gg":
                continue
            best = None
            for dr, dc in MOVES.values():
                nr, nc = r + dr, c + dc
                if not (0 <= nr < rows and 0 <= nc < cols) or grid[nr][nc] == "#":
                    total = wall + gamma * value[(r, c)]
                elif grid[nr][nc] == "G":
                    total = goal
                elif grid[nr][nc] == "g":
                    total = small_goal
                elif grid[nr][nc] == "X":
                    total = danger + gamma * value[(nr, nc)]
                else:
                    total = step + gamma * value[(nr, nc)]
                best = total if best is None else max(best, total)
            assert best is not None
            delta = max(delta, abs(best - value[(r, c)]))
            value[(r, c)] = best
        if delta < 1e-12:
            return value
    raise AssertionError("reference value iteration did not converge")


def reference_outcomes(
    text: str,
    *,
    slip: float = 0.0,
    danger_mode: str = "continue",
    shaping: str = "none",
    gamma: float = 0.9,
    goal: float = 10.0,
    step: float = -1.0,
    wall: float = -5.0,
    danger: float = -10.0,
    small_goal: float = 2.0,
    closer: float = 1.0,
) -> dict[tuple[int, int], list[tuple[float, int, float, bool]]]:
    """Every (state, action)'s outcomes ``(prob, next_state, reward, terminated)``, cell by cell.

    Only cells where the robot can act are listed (not walls, goals, or danger that ends).
    """
    grid = [line.replace(" ", "") for line in text.strip().splitlines() if line.strip()]
    rows, cols = len(grid), len(grid[0])
    start = next((r, c) for r in range(rows) for c in range(cols) if grid[r][c] == "S")
    goals = [(r, c) for r in range(rows) for c in range(cols) if grid[r][c] in "Gg"]
    distance = {cell: 0 for cell in goals}
    frontier = list(goals)
    while frontier:
        nxt = []
        for r, c in frontier:
            for dr, dc in MOVES.values():
                cell = (r + dr, c + dc)
                if (
                    0 <= cell[0] < rows
                    and 0 <= cell[1] < cols
                    and grid[cell[0]][cell[1]] != "#"
                    and cell not in distance
                ):
                    distance[cell] = distance[(r, c)] + 1
                    nxt.append(cell)
        frontier = nxt

    def move(r: int, c: int, action: int) -> tuple[int, float, bool]:
        dr, dc = MOVES[action]
        nr, nc = r + dr, c + dc
        if not (0 <= nr < rows and 0 <= nc < cols) or grid[nr][nc] == "#":
            landed, pay, ended = (r, c), wall, False
        elif grid[nr][nc] in "Gg":
            landed, pay, ended = (nr, nc), goal if grid[nr][nc] == "G" else small_goal, True
        elif grid[nr][nc] == "X":
            pay = danger
            landed, ended = (nr, nc), danger_mode == "end"
            if danger_mode == "restart":
                landed = start
        else:
            landed, pay, ended = (nr, nc), step, False
        if shaping == "closer":
            before, after = distance.get((r, c)), distance.get(landed)
            if before is not None and after is not None and after < before:
                pay += closer
        elif shaping == "potential":
            phi_before = -closer * distance.get((r, c), 0)
            phi_after = 0.0 if ended else -closer * distance.get(landed, 0)
            pay += gamma * phi_after - phi_before
        return landed[0] * cols + landed[1], pay, ended

    table = {}
    for r in range(rows):
        for c in range(cols):
            symbol = grid[r][c]
            if symbol in "#Gg" or (symbol == "X" and danger_mode == "end"):
                continue
            for action in range(4):
                moves = [(1.0 - slip, action)]
                if slip > 0:
                    moves += [(slip / 2, (action + 1) % 4), (slip / 2, (action + 3) % 4)]
                table[(r * cols + c, action)] = [(p, *move(r, c, a)) for p, a in moves]
    return table


def reference_values_from_outcomes(
    outcomes: dict[tuple[int, int], list[tuple[float, int, float, bool]]],
    gamma: float,
) -> dict[int, float]:
    """V* by plain value iteration over :func:`reference_outcomes`' table (0 where no action)."""
    value: dict[int, float] = {}
    for _ in range(200_000):
        delta = 0.0
        best: dict[int, float] = {}
        for (state, _action), results in outcomes.items():
            total = sum(
                p * (r + (0.0 if ended else gamma * value.get(s2, 0.0)))
                for p, s2, r, ended in results
            )
            best[state] = max(best.get(state, total), total)
        for state, v in best.items():
            delta = max(delta, abs(v - value.get(state, 0.0)))
        value = best
        if delta < 1e-12:
            return value
    raise AssertionError("reference value iteration did not converge")


def reference_ending(text: str, state: int, ended: bool) -> str:
    """How landing in ``state`` ends an episode: by the map cell it is (``G`` goal, ``g``
    small goal, ``X`` danger), or ``""`` when the episode goes on."""
    if not ended:
        return ""
    grid = [line.replace(" ", "") for line in text.strip().splitlines() if line.strip()]
    symbol = grid[state // len(grid[0])][state % len(grid[0])]
    return {"G": "goal", "g": "small_goal", "X": "danger"}[symbol]


def reference_chances(
    text: str,
    outcomes: dict[tuple[int, int], list[tuple[float, int, float, bool]]],
    policy: dict[int, list[int]],
    steps: int,
) -> dict[str, float]:
    """Following ``policy`` (each state's listed actions, chosen evenly) from the start for
    at most ``steps`` moves: the expected total reward, the expected moves and the chance of
    each ending, by a plain forward sweep of the probability of being in each state."""
    grid = [line.replace(" ", "") for line in text.strip().splitlines() if line.strip()]
    cols = len(grid[0])
    start = next(r * cols + c for r, row in enumerate(grid) for c, x in enumerate(row) if x == "S")
    here = {start: 1.0}
    totals = {"return": 0.0, "moves": 0.0, "goal": 0.0, "small_goal": 0.0, "danger": 0.0}
    for _ in range(steps):
        after: dict[int, float] = {}
        for state, mass in here.items():
            totals["moves"] += mass
            for action in policy[state]:
                share = mass / len(policy[state])
                for p, s2, r, ended in outcomes[(state, action)]:
                    totals["return"] += share * p * r
                    how = reference_ending(text, s2, ended)
                    if how:
                        totals[how] += share * p
                    else:
                        after[s2] = after.get(s2, 0.0) + share * p
        here = after
    totals["time_limit"] = sum(here.values())
    return totals


def reference_exploring_values(
    outcomes: dict[tuple[int, int], list[tuple[float, int, float, bool]]],
    gamma: float,
    epsilon: float,
) -> dict[tuple[int, int], float]:
    """Q for a robot that makes its chosen move with probability 1 − ε and a uniformly random
    one otherwise, by plain value iteration (the values SARSA learns with a constant ε)."""
    states = sorted({state for state, _ in outcomes})
    q = {key: 0.0 for key in outcomes}

    def worth(state: int, action: int, value: dict[int, float]) -> float:
        return sum(
            p * (r + (0.0 if ended else gamma * value.get(s2, 0.0)))
            for p, s2, r, ended in outcomes[(state, action)]
        )

    for _ in range(200_000):
        value = {s: max(q[(s, a)] for a in range(4)) for s in states}
        new = {}
        for state, action in outcomes:
            mean = sum(worth(state, b, value) for b in range(4)) / 4
            new[(state, action)] = (1 - epsilon) * worth(state, action, value) + epsilon * mean
        delta = max(abs(new[key] - q[key]) for key in q)
        q = new
        if delta < 1e-12:
            return q
    raise AssertionError("reference exploring value iteration did not converge")


def reference_walk(
    text: str,
    outcomes: dict[tuple[int, int], list[tuple[float, int, float, bool]]],
    q: dict[tuple[int, int], float],
    steps: int = 1000,
) -> tuple[int, float, str]:
    """The greedy walk on ``q`` (first best action, moves as aimed): moves, total, ending."""
    grid = [line.replace(" ", "") for line in text.strip().splitlines() if line.strip()]
    cols = len(grid[0])
    state = next(r * cols + c for r, row in enumerate(grid) for c, x in enumerate(row) if x == "S")
    total = 0.0
    for move in range(1, steps + 1):
        values = [q[(state, a)] for a in range(4)]
        action = values.index(max(values))
        _, state, reward, ended = outcomes[(state, action)][0]
        total += reward
        if ended:
            return move, total, reference_ending(text, state, ended)
    return steps, total, "time_limit"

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

// A world's MDP tables as sent by the server, stepped here in the page: no round trip per move.

export const CELL = {
  S: { emoji: "🚪", word: "start" },
  G: { emoji: "🏁", word: "goal" },
  g: { emoji: "⭐", word: "small goal" },
  X: { emoji: "⚠️", word: "danger" },
  "#": { emoji: "🧱", word: "wall" },
  ".": { emoji: "", word: "empty" },
};
export const ROBOT = "🤖";
export const ARROWS = { up: "↑", right: "→", down: "↓", left: "←" };

/** A number as the lab prints it: "+10", "-1", "0", at most three decimals. */
export function signed(value) {
  const rounded = Math.round(value * 1000) / 1000;
  return rounded > 0 ? `+${rounded}` : `${rounded === 0 ? 0 : rounded}`;
}

export function plain(value) {
  const rounded = Math.round(value * 1000) / 1000;
  return `${rounded === 0 ? 0 : rounded}`;
}

export class World {
  constructor(tables) {
    Object.assign(this, tables);
    this.nStates = tables.n_rows * tables.n_cols;
  }

  cell(state) {
    const row = Math.floor(state / this.n_cols);
    return this.rows[row][state % this.n_cols];
  }

  position(state) {
    return { row: Math.floor(state / this.n_cols), col: state % this.n_cols };
  }

  /** The action index of a move name, or -1 when this world has no such move (1-D line). */
  actionIndex(name) {
    return this.action_names.indexOf(name);
  }

  /** One move from `state`: samples an outcome by its probability (slippery maps). */
  step(state, action, random = Math.random) {
    const probs = this.prob[state][action];
    let k = 0;
    let draw = random();
    while (k < probs.length - 1 && draw >= probs[k]) {
      draw -= probs[k];
      k += 1;
    }
    return {
      nextState: this.next_state[state][action][k],
      reward: this.reward[state][action][k],
      terminated: this.terminated[state][action][k],
      event: this.event[state][action][k],
      slipped: this.slipped[state][action][k],
    };
  }
}

/** The direction from one cell to a neighbouring one, or null when they are not neighbours. */
export function direction(world, from, to) {
  const a = world.position(from);
  const b = world.position(to);
  const key = `${b.row - a.row},${b.col - a.col}`;
  return { "-1,0": "up", "1,0": "down", "0,-1": "left", "0,1": "right" }[key] ?? null;
}

/**
 * What a move did, in the words the CLI uses too: "hit the wall: -5". On a slip the robot
 * asked for `moveName` but went elsewhere, so the direction named is the one it really took
 * (from `from` to the outcome's cell), and the request is named too.
 */
export function describe(outcome, moveName, world = null, from = null) {
  const went = outcome.slipped && world && from !== null ? direction(world, from, outcome.nextState) : moveName;
  const what = {
    move: `moved ${went ?? moveName}`,
    wall: "hit the wall",
    danger: "entered danger",
    goal: "reached the goal",
    stay: "nothing happened",
  }[outcome.event];
  const slip = outcome.slipped ? `slipped (you asked for ${moveName}) and ` : "";
  return `${slip}${what}: ${signed(outcome.reward)}`;
}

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

/** A number as the lab prints it: "+10", "-1", "0", at most three decimals. */
export function signed(value) {
  const rounded = Math.round(value * 1000) / 1000;
  return rounded > 0 ? `+${rounded}` : `${rounded === 0 ? 0 : rounded}`;
}

/** Digits without trailing zeros after the point: "1.50" → "1.5", "2.000" → "2". */
function trimmed(text) {
  return text.includes(".") ? text.replace(/0+$/, "").replace(/\.$/, "") : text;
}

/**
 * A number as Python's format(value, "+g") writes it, so that the page's sentences are the
 * library's to the character: six significant digits, ties to even, "+0", "+1e-05".
 */
export function plusG(value) {
  const sign = value < 0 || Object.is(value, -0) ? "-" : "+";
  if (value === 0) return `${sign}0`;
  const size = Math.abs(value);
  let [mantissa, power] = size.toExponential(5).split("e");
  // toExponential rounds an exact tie up; Python rounds it to the even digit.
  const [exact, exactPower] = size.toExponential(99).split("e");
  if (/^50*$/.test(exact.slice(7)) && Number(exact[6]) % 2 === 0) {
    [mantissa, power] = [exact.slice(0, 7), exactPower];
  }
  const exponent = Number(power);
  if (exponent < -4 || exponent >= 6) {
    const shown = `${Math.abs(exponent)}`.padStart(2, "0");
    return `${sign}${trimmed(mantissa)}e${exponent < 0 ? "-" : "+"}${shown}`;
  }
  const digits = mantissa.replace(".", "");
  const fixed = exponent >= 0
    ? `${digits.slice(0, exponent + 1)}.${digits.slice(exponent + 1)}`
    : `0.${"0".repeat(-exponent - 1)}${digits}`;
  return `${sign}${trimmed(fixed)}`;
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

  /**
   * The ways an episode on this world can end before its time limit, as labels of GET
   * /api/meta's `endings` (`words`): a set such as {"goal", "small_goal"}.
   */
  endings(words) {
    const found = new Set();
    this.prob.forEach((actions, state) => {
      if (this.terminal[state]) return;
      actions.forEach((probs, action) => probs.forEach((p, k) => {
        const how = ending({ terminated: this.terminated[state][action][k], event: this.event[state][action][k] }, words);
        if (p > 0 && how) found.add(how);
      }));
    });
    return found;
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
 * How `outcome` ends the episode, as a label of GET /api/meta's `endings` (`words`), or null
 * when the episode goes on. The tables name an ending by the event that causes it: the goal,
 * the small goal and an ending danger cell share their labels with their endings.
 */
export function ending(outcome, words) {
  return outcome.terminated && Object.hasOwn(words.endings, outcome.event) ? outcome.event : null;
}

/**
 * What a move did, in the library's words (`words`: GET /api/meta's `events` and
 * `slip_prefix`): "hit the wall: -5", "slipped and entered danger: -10". A move also names
 * the direction `went`, where the robot really went, when it is given: "moved right: -1".
 */
export function describe(outcome, words, went = null) {
  const message = words.events[outcome.event];
  const what = outcome.event === "move" && went ? `${message} ${went}` : message;
  return `${outcome.slipped ? words.slip_prefix : ""}${what}: ${plusG(outcome.reward)}`;
}

// 8.9: the robot simulator. The map's tables arrive once; every move is computed right here.

import { api } from "./api.js";
import { mountControls } from "./controls.js";
import { drawGrid } from "./gridview.js";
import { RewardGraph } from "./graph.js";
import { recordManual } from "./state.js";
import { World, describe, direction, ending } from "./world.js";
import { reward as formatReward, typeset } from "./format.js";

const DESIGN = "design";
const KEYS = { ArrowUp: "up", ArrowDown: "down", ArrowLeft: "left", ArrowRight: "right" };
/** Where danger sends the robot on a map whose rule is "restart" (the cliff). */
const SENT_BACK = "back to the start";
/** What happens after a step into danger, by the map's rule. */
const AFTER_DANGER = { continue: "the robot carries on", end: "the episode ends", restart: `the robot goes ${SENT_BACK}` };

/** "1 move", "8 moves". */
function moves(n) {
  return `${n} move${n === 1 ? "" : "s"}`;
}

export class Simulator {
  /** `words`: GET /api/meta, whose event words and slip prefix describe each move, and whose
   * ending words say how an episode ended. */
  constructor(root, words) {
    this.root = root;
    this.words = words;
    mountControls(root.querySelector("[data-testid=sim-controls]"));
    this.gridBox = root.querySelector("[data-testid=grid]");
    this.current = root.querySelector("[data-testid=current-reward]");
    this.total = root.querySelector("[data-testid=total-reward]");
    this.moves = root.querySelector("[data-testid=move-count]");
    this.message = root.querySelector("[data-testid=message]");
    this.summary = root.querySelector("#sim-summary");
    this.rules = root.querySelector("#sim-rules");
    this.picker = root.querySelector("[data-testid=map-picker]");
    this.graph = new RewardGraph(root.querySelector("[data-testid=reward-graph]"));
    for (const button of root.querySelectorAll("[data-move]")) {
      button.addEventListener("click", () => this.move(button.dataset.move));
    }
    this.resetButton = root.querySelector("[data-testid=reset]");
    this.resetButton.addEventListener("click", () => this.reset());
    root.addEventListener("keydown", (event) => this.onKey(event));
    this.designTables = null;
    this.picker.addEventListener("change", () => {
      // A design has no built-in name to fetch: replay the tables the designer compiled.
      if (this.picker.value === DESIGN && this.designTables) this.use(this.designTables, true);
      else this.loadBuiltin(this.picker.value);
    });
  }

  onKey(event) {
    const move = KEYS[event.key];
    // Arrow keys keep their usual job inside the map picker.
    if (!move || event.target === this.picker || event.altKey || event.ctrlKey || event.metaKey) return;
    event.preventDefault();
    this.move(move);
  }

  async loadBuiltin(name) {
    this.use(await api(`/api/maps/${encodeURIComponent(name)}`));
  }

  /** Play a world from its tables: a built-in map, or (`designed`) a compiled design. */
  use(tables, designed = false) {
    this.world = new World(tables);
    this.designed = designed;
    if (designed) {
      this.designTables = tables;
      let option = this.picker.querySelector(`option[value="${DESIGN}"]`);
      if (!option) {
        option = new Option("", DESIGN);
        this.picker.append(option);
      }
      option.textContent = `${tables.name} (your design)`;
    }
    this.picker.value = designed ? DESIGN : tables.name;
    this.summary.textContent = tables.summary;
    this.rules.textContent = rulesLine(tables);
    // A 1-D line has only left and right: hide the moves it does not have.
    for (const button of this.root.querySelectorAll("[data-move]")) {
      button.hidden = this.world.actionIndex(button.dataset.move) < 0;
    }
    this.reset();
  }

  reset() {
    this.state = this.world.start;
    this.totalReward = 0;
    this.count = 0;
    this.finished = false;
    this.current.textContent = "0";
    this.total.textContent = "0";
    this.moves.textContent = "0";
    this.message.textContent = "Start moving the robot.";
    this.resetButton.classList.remove("nudge");
    this.graph.clear();
    this.trail = [this.state];
    this.draw();
  }

  /** `cue`: what the last move did to the robot's cell ({kind: "wall" | "danger" | "goal", move});
   * the small goal glows like the goal. */
  draw(cue = null) {
    drawGrid(this.gridBox, this.world, {
      robot: this.state,
      trail: this.trail,
      cue: cue && { ...cue, state: this.state },
      label: `${this.world.name}: the robot's world`,
    });
  }

  move(name) {
    if (!this.world) return;
    if (this.finished) {
      // The episode's summary already says to press Reset: point at the button, say nothing twice.
      this.resetButton.classList.remove("nudge");
      void this.resetButton.offsetWidth;
      this.resetButton.classList.add("nudge");
      return;
    }
    const action = this.world.actionIndex(name);
    if (action < 0) {
      this.message.textContent = `This map only moves ${this.world.action_names.join(" and ")}.`;
      return;
    }
    const from = this.state;
    const outcome = this.world.step(this.state, action);
    this.state = outcome.nextState;
    this.count += 1;
    this.totalReward += outcome.reward;
    this.trail.push(this.state);
    this.current.textContent = formatReward(outcome.reward);
    this.total.textContent = formatReward(this.totalReward);
    this.moves.textContent = `${this.count}`;
    // A bar's label names what happened beyond the move itself: "up, hit the wall".
    this.graph.add(this.count, outcome.reward, outcome.event === "move" ? name : `${name}, ${this.words.events[outcome.event] ?? outcome.event}`);
    // On a slip the robot went elsewhere than asked: name the way it really went.
    const went = outcome.slipped ? direction(this.world, from, outcome.nextState) : name;
    let text = typeset(describe(outcome, this.words, went));
    // The cliff's danger does not end the episode: it sends the robot back to the start.
    if (outcome.event === "danger" && !outcome.terminated && this.world.danger === "restart") text += `, ${SENT_BACK}`;
    if (outcome.terminated || this.count >= this.world.max_steps) {
      this.finished = true;
      // The goal's and the small goal's event already say how the episode ended; an ending
      // danger cell's ("entered danger") and the time limit do not.
      const said = this.words.endings[outcome.terminated ? ending(outcome, this.words) : "time_limit"];
      const how = !said || said === this.words.events[outcome.event] ? "" : ` The episode ${said}.`;
      text += `.${how} Total ${formatReward(this.totalReward)} in ${moves(this.count)}. Press Reset to play again.`;
      // A design may share a built-in map's name; only built-in maps are compared with the
      // trainer. An episode the time limit cut off is not a finished one.
      if (outcome.terminated) recordManual(this.designed ? `${DESIGN}:${this.world.name}` : this.world.name, this.totalReward);
    }
    this.message.textContent = text;
    const cue = { wall: "wall", danger: "danger", goal: "goal", small_goal: "goal" }[outcome.event];
    this.draw(cue ? { kind: cue, move: went } : null);
  }
}

/** The map's rules in one line: every reward, what danger does, slip and the time limit. */
export function rulesLine(tables) {
  const r = tables.rewards;
  const hasSmallGoal = tables.rows.some((row) => row.includes("g"));
  const danger = AFTER_DANGER[tables.danger];
  const parts = [
    `Rewards: goal ${formatReward(r.goal)}`,
    ...(hasSmallGoal ? [`small goal ${formatReward(r.small_goal)}`] : []),
    `normal move ${formatReward(r.step)}`,
    `wall or edge ${formatReward(r.wall)}`,
    `danger ${formatReward(r.danger)}${danger ? ` (then ${danger})` : ""}`,
  ];
  const slip = tables.slip > 0 ? ` Slippery: a move goes sideways ${Math.round(tables.slip * 100)}% of the time.` : "";
  return `${parts.join(", ")}.${slip} Time limit: ${tables.max_steps} moves, then the episode stops.`;
}

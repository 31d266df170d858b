// 8.9: the robot simulator. The map's tables arrive once; every move is computed right here.

import { api } from "./api.js";
import { drawGrid } from "./gridview.js";
import { RewardGraph } from "./graph.js";
import { recordManual } from "./state.js";
import { World, describe, plain, signed } from "./world.js";

const KEYS = { ArrowUp: "up", ArrowDown: "down", ArrowLeft: "left", ArrowRight: "right" };

export class Simulator {
  constructor(root) {
    this.root = root;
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
    root.querySelector("[data-testid=reset]").addEventListener("click", () => this.reset());
    root.addEventListener("keydown", (event) => this.onKey(event));
    this.picker.addEventListener("change", () => this.loadBuiltin(this.picker.value));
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

  /** Play a world from its tables (a built-in map or a compiled design). */
  use(tables) {
    this.world = new World(tables);
    if (![...this.picker.options].some((option) => option.value === tables.name)) {
      this.picker.querySelector("option[data-design]")?.remove();
      const option = new Option(`${tables.name} (your design)`, tables.name);
      option.dataset.design = "yes";
      this.picker.append(option);
    }
    this.picker.value = tables.name;
    this.summary.textContent = tables.summary;
    const r = tables.rewards;
    const danger = { continue: "the robot carries on", end: "the episode ends", restart: "back to the start" }[tables.danger];
    this.rules.textContent = `Rewards: goal ${signed(r.goal)}, normal move ${signed(r.step)}, wall or edge ${signed(r.wall)}, danger ${signed(r.danger)}`
      + (danger ? ` (then ${danger})` : "")
      + (tables.slip > 0 ? `. Slippery: a move goes sideways ${Math.round(tables.slip * 100)}% of the time.` : ".");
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
    this.graph.clear();
    this.trail = [this.state];
    this.draw();
  }

  draw() {
    drawGrid(this.gridBox, this.world, { robot: this.state, trail: this.trail });
  }

  move(name) {
    if (!this.world) return;
    if (this.finished) {
      this.message.textContent = "The episode is over: press Reset to start again.";
      return;
    }
    const action = this.world.actionIndex(name);
    if (action < 0) {
      this.message.textContent = `This map only moves ${this.world.action_names.join(" and ")}.`;
      return;
    }
    const outcome = this.world.step(this.state, action);
    this.state = outcome.nextState;
    this.count += 1;
    this.totalReward += outcome.reward;
    this.trail.push(this.state);
    this.current.textContent = plain(outcome.reward);
    this.total.textContent = plain(this.totalReward);
    this.moves.textContent = `${this.count}`;
    this.graph.add(this.count, outcome.reward, `${name}, ${outcome.event}`);
    let text = describe(outcome, name);
    if (outcome.terminated) {
      this.finished = true;
      text += `. Total ${signed(this.totalReward)} in ${this.count} moves. Press Reset to play again.`;
      recordManual(this.world.name, this.totalReward);
    } else if (this.count >= this.world.max_steps) {
      this.finished = true;
      text += `. Out of time after ${this.count} moves: press Reset.`;
    }
    this.message.textContent = text;
    this.draw();
  }
}

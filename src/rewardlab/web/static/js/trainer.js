// 8.8 and the mini project: train on the server, then show what the robot learned.

import { ApiError, api } from "./api.js";
import { drawCurve } from "./chart.js";
import { drawGrid } from "./gridview.js";
import { events, manualBest } from "./state.js";
import { World, plain, signed } from "./world.js";

const NUMBER_FIELDS = ["alpha", "gamma", "epsilon", "episodes", "seed"];

export class Trainer {
  constructor(root) {
    this.root = root;
    this.form = root.querySelector("#train-form");
    this.picker = root.querySelector("#train-map");
    this.status = root.querySelector("#train-status");
    this.results = root.querySelector("#train-results");
    this.design = null;
    this.form.addEventListener("submit", (event) => {
      event.preventDefault();
      this.run();
    });
    this.picker.addEventListener("change", () => {
      if (this.picker.value !== "design") this.design = null;
    });
    root.querySelector("#train-animate").addEventListener("click", () => this.animate());
    root.querySelector("#trace-next").addEventListener("click", () => this.showTrace(this.traceIndex + 1));
    root.querySelector("#trace-prev").addEventListener("click", () => this.showTrace(this.traceIndex - 1));
    events.addEventListener("manual", () => this.compare());
  }

  /** Train on a designed map (from the designer) instead of a built-in one. */
  useDesign(design) {
    this.design = design;
    this.picker.querySelector("option[value=design]")?.remove();
    this.picker.append(new Option(`${design.name} (your design)`, "design"));
    this.picker.value = "design";
    this.status.textContent = `Ready to train on your design “${design.name}”.`;
  }

  request() {
    const data = new FormData(this.form);
    const body = { algo: data.get("algo"), schedule: data.get("schedule"), trace: 60 };
    for (const name of NUMBER_FIELDS) body[name] = data.get(name) === "" ? null : Number(data.get(name));
    if (this.design) {
      Object.assign(body, { text: this.design.text, rewards: this.design.rewards });
    } else {
      body.map = this.picker.value;
    }
    return body;
  }

  async run() {
    for (const node of this.form.querySelectorAll(".field-error")) node.textContent = "";
    for (const node of this.form.querySelectorAll("[aria-invalid]")) node.removeAttribute("aria-invalid");
    const body = this.request();
    this.status.textContent = "Training on the server…";
    const button = this.form.querySelector("[type=submit]");
    button.disabled = true;
    try {
      const world = this.design
        ? await api("/api/maps/compile", { text: body.text, rewards: body.rewards, name: this.design.name })
        : await api(`/api/maps/${encodeURIComponent(body.map)}`);
      this.world = new World(world);
      this.result = await api("/api/train", body);
      this.show();
    } catch (error) {
      this.fail(error);
    } finally {
      button.disabled = false;
    }
  }

  fail(error) {
    const field = error instanceof ApiError ? error.field : null;
    const input = field && this.form.querySelector(`[name="${field}"]`);
    if (input) {
      input.setAttribute("aria-invalid", "true");
      this.form.querySelector(`#err-${field}`).textContent = error.message;
      input.focus();
    }
    this.status.textContent = `Not trained: ${error.message}`;
  }

  show() {
    const result = this.result;
    const success = Math.round(result.evaluation.success_rate * 100);
    const optimal = result.optimal === null ? "" : result.optimal ? " Its greedy policy is optimal (checked against value iteration)." : " Its greedy policy is not optimal yet: try more episodes or more exploration.";
    this.status.textContent = `Trained ${result.episodes} episodes of ${result.algo.replace("_", "-")} in ${result.seconds.toFixed(2)} s (${result.backend}). `
      + `Following what it learned, the robot ${result.path.verdict}; it reached the goal in ${success}% of 100 test runs.${optimal}`;
    this.results.hidden = false;
    drawCurve(this.root.querySelector("#train-curve"), result.returns);
    this.drawLearned(this.world.start, []);
    this.root.querySelector("#train-path").textContent = "";
    this.drawQTable();
    this.compare();
    this.showTrace(0);
  }

  drawLearned(robot, trail) {
    drawGrid(this.root.querySelector("#train-grid"), this.world, {
      robot, trail, values: this.result.v, policy: this.result.policy,
      caption: "Numbers: value V(s) = best Q-value · arrows: best move · darker: more valuable",
    });
  }

  drawQTable() {
    const { q, policy } = this.result;
    const names = this.world.action_names;
    const table = document.createElement("table");
    table.className = "qtable";
    table.createCaption().textContent = `Q-table: ${q.length} states × ${names.length} actions`;
    const head = table.createTHead().insertRow();
    for (const title of ["State", "Cell", ...names.map((name) => `Q(s, ${name})`)]) {
      const th = document.createElement("th");
      th.scope = "col";
      th.textContent = title;
      head.append(th);
    }
    const body = table.createTBody();
    q.forEach((values, state) => {
      if (this.world.blocked[state]) return;
      const row = body.insertRow();
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = `${state}`;
      row.append(th);
      const { row: r, col: c } = this.world.position(state);
      row.insertCell().textContent = `(${r + 1}, ${c + 1}) ${this.world.terminal[state] ? "goal: episode ends" : ""}`;
      values.forEach((value, action) => {
        const cell = row.insertCell();
        const best = policy[state] === action;
        cell.textContent = `${plain(value)}${best ? " ★" : ""}`;
        if (best) cell.className = "best";
      });
    });
    this.root.querySelector("#train-qtable").replaceChildren(table);
  }

  compare() {
    if (!this.result) return;
    const box = this.root.querySelector("#train-compare");
    const path = this.result.path;
    const robot = `Trained robot: ${signed(path.total_reward)} in ${path.steps} moves${path.reached_goal ? " (reached the goal)" : ""}.`;
    const mine = this.design ? undefined : manualBest(this.world.name);
    const you = mine === undefined
      ? " You have not finished this map by hand yet: play it in the simulator (8.9) to compare."
      : ` Your best by hand on “${this.world.name}”: ${signed(mine)}. ${mine >= path.total_reward ? "You matched or beat the robot!" : "The robot did better: can you find its route?"}`;
    box.textContent = robot + you;
  }

  animate() {
    clearInterval(this.timer);
    const states = this.result.path.path;
    let index = 0;
    const status = this.root.querySelector("#train-path");
    const tick = () => {
      this.drawLearned(states[index], states.slice(0, index + 1));
      status.textContent = `Step ${index} of ${states.length - 1}` + (index === states.length - 1 ? `: ${this.result.path.verdict}.` : "");
      index += 1;
      if (index >= states.length) clearInterval(this.timer);
    };
    tick();
    this.timer = setInterval(tick, 320);
  }

  showTrace(index) {
    const trace = this.result.trace;
    const view = this.root.querySelector("#trace-view");
    if (!trace.length) {
      view.textContent = "This algorithm recorded no single updates.";
      return;
    }
    this.traceIndex = Math.max(0, Math.min(index, trace.length - 1));
    const t = trace[this.traceIndex];
    const names = this.world.action_names;
    const where = (state) => {
      const { row, col } = this.world.position(state);
      return `state ${state} (row ${row + 1}, column ${col + 1})`;
    };
    const choice = t.explored ? "explored: it tried a random move" : "exploited: it took its best-known move";
    const future = t.terminated
      ? `(${plain(t.reward)} − ${plain(t.old_q)})`
      : `(${plain(t.reward)} + ${plain(t.gamma)} × ${plain(t.future)} − ${plain(t.old_q)})`;
    const lines = [
      `Update ${this.traceIndex + 1} of ${trace.length} · episode ${t.episode + 1}, step ${t.step + 1}`,
      `In ${where(t.state)} the robot ${choice}, ${names[t.action]}.`,
      `It got ${signed(t.reward)} (${t.event}) and landed in ${where(t.next_state)}${t.terminated ? ", which ends the episode, so there is no future term" : ""}.`,
    ];
    const formula = `Q(s,a) ← ${plain(t.old_q)} + ${plain(t.alpha)} × ${future} = ${plain(t.new_q)}`;
    view.replaceChildren(...lines.map((text) => Object.assign(document.createElement("p"), { textContent: text })));
    const code = document.createElement("p");
    code.className = "formula small";
    code.dataset.testid = "trace-formula";
    code.textContent = formula;
    view.append(code);
  }
}

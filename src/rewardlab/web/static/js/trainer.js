// 8.8 and the mini project: train on the server, then show what the robot learned.

import { ApiError, api } from "./api.js";
import { drawCurve } from "./chart.js";
import { drawGrid } from "./gridview.js";
import { events, manualBest } from "./state.js";
import { World, plain, signed } from "./world.js";

const NUMBER_FIELDS = ["alpha", "gamma", "epsilon", "epsilon_min", "temperature", "episodes", "seed"];

/**
 * How the page names and explains each exploration schedule the server lists, what it calls
 * the ε field under it and whether that field is read. A schedule missing here is still
 * offered, under its own name.
 */
const SCHEDULE_WORDS = {
  constant: {
    label: "constant ε",
    epsilon: "ε exploration",
    hint: "Constant ε: on every move the robot tries a random action with probability ε and otherwise takes its best-known one, from the first episode to the last.",
  },
  linear: {
    label: "linear decay",
    epsilon: "ε at the start",
    hint: "Linear decay: ε starts at its start value and falls in a straight line to the floor over the first 80% of the episodes, then stays at the floor. Lots of exploring early, mostly exploiting late.",
  },
  exponential: {
    label: "exponential decay",
    epsilon: "ε at the start",
    hint: "Exponential decay: ε shrinks by the same factor every episode, from its start value down to the floor after 80% of the episodes, then stays at the floor.",
  },
  random: {
    label: "always random",
    epsilon: "ε (not used: always 1)",
    ignoresEpsilon: true,
    hint: "Always random: every move is a random one (as if ε = 1), like the chapter's 8.13 example. Q-learning still learns useful values, because its update uses the best next value, not the move the robot takes next.",
  },
  softmax: {
    label: "softmax",
    epsilon: "ε (not used by softmax)",
    ignoresEpsilon: true,
    hint: "Softmax: there is no ε. The robot picks each move with a probability that grows with its Q-value, ∝ exp(Q / τ). A high temperature τ makes the choice nearly random; a low τ almost always takes the best move.",
  },
};

/** "1 episode", "300 episodes". */
function count(n, word) {
  return `${n} ${word}${n === 1 ? "" : "s"}`;
}

export class Trainer {
  /** `meta`: GET /api/meta, for the learner table, the schedules and the default trace. */
  constructor(root, meta) {
    this.root = root;
    this.form = root.querySelector("#train-form");
    this.picker = root.querySelector("#train-map");
    this.status = root.querySelector("#train-status");
    this.results = root.querySelector("#train-results");
    this.schedule = this.form.querySelector("[name=schedule]");
    this.learners = new Map(meta.algorithms.map((learner) => [learner.name, learner]));
    this.defaultTrace = meta.default_trace;
    this.offer(meta);
    /** A function returning the designer's current design, once "Train on it" was pressed. */
    this.designSource = null;
    this.trainedOnDesign = false;
    this.form.addEventListener("submit", (event) => {
      event.preventDefault();
      this.run();
    });
    this.schedule.addEventListener("change", () => this.showSchedule());
    this.showSchedule();
    root.querySelector("#train-animate").addEventListener("click", () => this.animate());
    root.querySelector("#trace-next").addEventListener("click", () => this.showTrace(this.traceIndex + 1));
    root.querySelector("#trace-prev").addEventListener("click", () => this.showTrace(this.traceIndex - 1));
    events.addEventListener("manual", () => this.compare());
  }

  /** Fill the algorithm and schedule pickers from the server's tables; the first is the default. */
  offer(meta) {
    const algorithms = meta.algorithms.map((learner) => {
      const option = new Option(learner.label, learner.name);
      option.title = learner.summary;
      return option;
    });
    this.form.querySelector("[name=algo]").replaceChildren(...algorithms);
    this.schedule.replaceChildren(
      ...meta.schedules.map((name) => new Option(SCHEDULE_WORDS[name]?.label ?? name, name)),
    );
  }

  /** Enable, label and explain the fields the chosen schedule reads; disable the others. */
  showSchedule() {
    const name = this.schedule.value;
    const info = SCHEDULE_WORDS[name] ?? { epsilon: "ε", hint: "" };
    const epsilon = this.form.querySelector("[name=epsilon]");
    epsilon.disabled = Boolean(info.ignoresEpsilon);
    this.form.querySelector("#train-epsilon-label").textContent = info.epsilon;
    for (const label of this.form.querySelectorAll("[data-for-schedule]")) {
      const used = label.dataset.forSchedule.split(" ").includes(name);
      label.hidden = !used;
      label.querySelector("input").disabled = !used;
    }
    this.form.querySelector("#train-schedule-hint").textContent = info.hint;
  }

  /**
   * Train on the designer's map instead of a built-in one. `source` returns the design as
   * it is now, so a later edit in the designer is what the next run trains on.
   */
  useDesign(source) {
    this.designSource = source;
    const design = source();
    let option = this.picker.querySelector("option[value=design]");
    if (!option) {
      option = new Option("", "design");
      this.picker.append(option);
    }
    option.textContent = `${design.name} (your design)`;
    this.picker.value = "design";
    this.status.textContent = `Ready to train on your design “${design.name}”.`;
  }

  /** The designer's current design when the picker is on it, else null. */
  currentDesign() {
    return this.picker.value === "design" && this.designSource ? this.designSource() : null;
  }

  request(design) {
    const data = new FormData(this.form);
    const body = { algo: data.get("algo"), schedule: data.get("schedule"), trace: this.defaultTrace };
    // Disabled fields (those the schedule does not read) are not in the form data: leave them out.
    for (const name of NUMBER_FIELDS) {
      if (data.has(name)) body[name] = data.get(name) === "" ? null : Number(data.get(name));
    }
    if (design) {
      const { name, ...world } = design;
      Object.assign(body, world);
    } else {
      body.map = this.picker.value;
    }
    return body;
  }

  async run() {
    for (const node of this.form.querySelectorAll(".field-error")) node.textContent = "";
    for (const node of this.form.querySelectorAll("[aria-invalid]")) node.removeAttribute("aria-invalid");
    clearInterval(this.timer);
    const design = this.currentDesign();
    const body = this.request(design);
    if (design) this.picker.querySelector("option[value=design]").textContent = `${design.name} (your design)`;
    this.status.textContent = "Training on the server…";
    const button = this.form.querySelector("[type=submit]");
    button.disabled = true;
    try {
      const tables = design
        ? await api("/api/maps/compile", design)
        : await api(`/api/maps/${encodeURIComponent(body.map)}`);
      const result = await api("/api/train", body);
      this.world = new World(tables);
      this.result = result;
      this.trainedOnDesign = Boolean(design);
      this.show();
    } catch (error) {
      this.fail(error);
    } finally {
      button.disabled = false;
    }
  }

  fail(error) {
    const field = error instanceof ApiError ? error.field : null;
    const input = field && this.form.querySelector(`[name="${field}"]:not(:disabled)`);
    if (input) {
      input.setAttribute("aria-invalid", "true");
      this.form.querySelector(`#err-${field}`).textContent = error.message;
      input.focus();
      // The reason is shown once, next to its field.
      this.status.textContent = "Not trained: one setting needs fixing (marked in red, with the reason beside it).";
      return;
    }
    const where = field === "text" ? " (fix the map in the designer, 8.5)" : "";
    this.status.textContent = `Not trained: ${error.message}${where}`;
  }

  show() {
    clearInterval(this.timer);
    const result = this.result;
    const { evaluation, rollout } = result;
    const success = Math.round(evaluation.success_rate * 100);
    const optimal = result.optimal === null ? "" : result.optimal ? " Its greedy policy is optimal (checked against value iteration)." : " Its greedy policy is not optimal yet: try more episodes or more exploration.";
    this.status.textContent = `Trained ${count(result.episodes, "episode")} of ${this.learners.get(result.algo).cli_name} in ${result.seconds.toFixed(2)} s (${result.backend}). `
      + `Its learned path: ${rollout.verdict}. Following its policy, it reached the goal in ${success}% of ${evaluation.episodes} test runs.${optimal}`;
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
      robot, trail, values: this.result.v, policy: this.result.policy, ties: this.result.best_actions,
      caption: "Numbers: value V(s) = best Q-value · arrow: best move · “=” with several arrows: a tie, and the robot picks one of them at random · darker: more valuable",
    });
  }

  drawQTable() {
    const { q, best_actions: ties } = this.result;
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
        const best = ties[state].includes(action);
        cell.textContent = `${plain(value)}${best ? " ★" : ""}`;
        if (best) cell.className = "best";
      });
    });
    this.root.querySelector("#train-qtable").replaceChildren(table);
  }

  compare() {
    if (!this.result) return;
    const box = this.root.querySelector("#train-compare");
    const walk = this.result.rollout;
    const robot = `Trained robot: ${signed(walk.total_reward)} in ${walk.steps} moves${walk.reached_goal ? " (reached the goal)" : ""}.`;
    const mine = this.trainedOnDesign ? undefined : manualBest(this.world.name);
    const you = mine === undefined
      ? " You have not finished this map by hand yet: play it in the simulator (8.9) to compare."
      : ` Your best by hand on “${this.world.name}”: ${signed(mine)}. ${mine >= walk.total_reward ? "You matched or beat the robot!" : "The robot did better: can you find its route?"}`;
    box.textContent = robot + you;
  }

  animate() {
    clearInterval(this.timer);
    const states = this.result.path;
    let index = 0;
    const status = this.root.querySelector("#train-path");
    const tick = () => {
      this.drawLearned(states[index], states.slice(0, index + 1));
      status.textContent = `Step ${index} of ${states.length - 1}` + (index === states.length - 1 ? `: ${this.result.rollout.verdict}.` : "");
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

// 8.8 and the mini project: train on the server, then show what the robot learned.
//
// Every run of this session stays on the chart (up to the lab's limit), named by what
// differs between them, so 8.6's "ε = 0 or ε = 0.1" and 8.15's mistakes can be seen side by
// side; any of them can be shown on the grid again. "Train over several seeds" draws a
// run's mean and spread.

import { ApiError, api } from "./api.js";
import { COLOURS, GREEDY_WORDS, TRAINING_WORDS, drawChart, movingAverage, windowFor } from "./chart.js";
import { drawGrid } from "./gridview.js";
import { events, manualBest } from "./state.js";
import { World } from "./world.js";
import { percent, reward as formatReward, signedValue, typeset, value as formatValue } from "./format.js";
import { Stepper } from "./stepper.js";
import { drawQTable } from "./qtable.js";

const NUMBER_FIELDS = ["alpha", "gamma", "epsilon", "epsilon_min", "temperature", "episodes", "seed"];
const DESIGN = "design";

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

/** "a", "a and b", "a, b and c". */
function listed(words) {
  return words.length < 2 ? words.join("") : `${words.slice(0, -1).join(", ")} and ${words.at(-1)}`;
}

/**
 * The seeds' greedy policies as they learned, averaged: null unless every seed measured its
 * policy, and at the same points.
 */
function meanGreedy(runs) {
  const first = runs[0]?.greedy;
  const same = first && runs.every((one) => one.greedy && one.greedy.episodes.join() === first.episodes.join());
  if (!same) return null;
  const returns = first.returns.map((_, i) => runs.reduce((sum, one) => sum + one.greedy.returns[i], 0) / runs.length);
  return { episodes: first.episodes, returns };
}

/** A setting as a person writes it: 0.1, not 0.10000000000000001. */
function setting(number) {
  return `${+Number(number).toPrecision(6)}`;
}

export class Trainer {
  /**
   * `meta`: GET /api/meta, for the learner table, the schedules, the trace, the limits and
   * the words for how episodes end.
   */
  constructor(root, meta) {
    this.root = root;
    this.words = meta;
    this.form = root.querySelector("#train-form");
    this.picker = root.querySelector("#train-map");
    this.status = root.querySelector("#train-status");
    this.results = root.querySelector("#train-results");
    this.schedule = this.form.querySelector("[name=schedule]");
    this.gridBox = root.querySelector("#train-grid");
    this.learners = new Map(meta.algorithms.map((learner) => [learner.name, learner]));
    this.defaultTrace = meta.default_trace;
    this.maxRuns = meta.limits.constants.max_compared_runs;
    this.offer(meta);
    /** A function returning the designer's current design, once "Train on it" was pressed. */
    this.designSource = null;
    /** This session's runs, oldest first; `shown` is the one on the grid. */
    this.runs = [];
    this.shown = null;
    this.zoomed = true;
    this.nextId = 1;
    this.stepper = new Stepper(root.querySelector("#stepper"), this);
    this.form.addEventListener("submit", (event) => {
      event.preventDefault();
      this.run();
    });
    root.querySelector("#train-seeds").addEventListener("click", () => this.runSeeds());
    this.schedule.addEventListener("change", () => this.showSchedule());
    this.picker.addEventListener("change", () => this.mapChanged());
    this.showSchedule();
    root.querySelector("#train-animate").addEventListener("click", () => this.animate());
    events.addEventListener("manual", () => this.compare());
    // The Q-table and the grid point at each other: hover (or focus) one, see the other.
    const qtable = root.querySelector("#train-qtable");
    for (const kind of ["pointerover", "focusin"]) {
      qtable.addEventListener(kind, (event) => this.point(event.target.closest("tr[data-state]")?.dataset.state, "table"));
      this.gridBox.addEventListener(kind, (event) => this.point(event.target.closest("[data-state]")?.dataset.state, "grid"));
    }
    qtable.addEventListener("pointerleave", () => this.point(null));
    this.gridBox.addEventListener("pointerleave", () => this.point(null));
    // Redraw the chart for a new width only: its read-out growing a line taller must not
    // redraw it (which would put the read-out back to its hint, and lose the reader's place).
    let curveWidth = null;
    new ResizeObserver(([entry]) => {
      const width = Math.round(entry.contentRect.width);
      if (width === curveWidth) return;
      curveWidth = width;
      this.drawCurves();
    }).observe(root.querySelector("#train-curve"));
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
    let option = this.picker.querySelector(`option[value=${DESIGN}]`);
    if (!option) {
      option = new Option("", DESIGN);
      this.picker.append(option);
    }
    option.textContent = `${design.name} (your design)`;
    this.picker.value = DESIGN;
    this.mapChanged();
    this.status.textContent = `Ready to train on your design “${design.name}”.`;
  }

  /** A new map in the picker: the grid's results belong to another map, so they go. */
  mapChanged() {
    clearInterval(this.timer);
    const run = this.shownRun();
    if (run && run.mapKey !== this.mapKey()) {
      this.setResults(false);
      this.shown = null;
      this.drawCurves();
      this.status.textContent = `Map changed to “${this.mapLabel()}”: press Train to train on it. The chart keeps this session's runs.`;
    }
  }

  /** The designer's current design when the picker is on it, else null. */
  currentDesign() {
    return this.picker.value === DESIGN && this.designSource ? this.designSource() : null;
  }

  mapKey(design = this.currentDesign()) {
    return design ? `${DESIGN}:${design.name}` : this.picker.value;
  }

  mapLabel() {
    return this.picker.selectedOptions[0]?.textContent ?? this.picker.value;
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

  clearErrors() {
    for (const node of this.form.querySelectorAll(".field-error")) node.textContent = "";
    for (const node of this.form.querySelectorAll("[aria-invalid]")) node.removeAttribute("aria-invalid");
  }

  /** Run `work` with the train buttons disabled; a refusal is shown, and the old results go. */
  async busy(message, work) {
    this.clearErrors();
    clearInterval(this.timer);
    this.status.className = "status";
    this.status.textContent = message;
    const buttons = [this.form.querySelector("[type=submit]"), this.root.querySelector("#train-seeds")];
    for (const button of buttons) button.disabled = true;
    try {
      await work();
    } catch (error) {
      this.fail(error);
    } finally {
      for (const button of buttons) button.disabled = false;
    }
  }

  async run() {
    await this.busy("Training on the server…", async () => {
      const design = this.currentDesign();
      const body = this.request(design);
      if (design) this.picker.querySelector(`option[value=${DESIGN}]`).textContent = `${design.name} (your design)`;
      const tables = design
        ? await api("/api/maps/compile", design)
        : await api(`/api/maps/${encodeURIComponent(body.map)}`);
      const result = await api("/api/train", body);
      const run = this.keep({
        kind: "single", body, result, world: new World(tables), mapKey: this.mapKey(design),
        mapName: design ? design.name : body.map,
      });
      this.shown = run.id;
      this.show();
    });
  }

  async runSeeds() {
    const seeds = Number(this.form.querySelector("[name=seeds]").value);
    await this.busy(`Training ${count(seeds, "seed")} on the server…`, async () => {
      const design = this.currentDesign();
      // The seeds' runs record no single updates, whatever the body asks for.
      const body = { ...this.request(design), seeds };
      const tables = design
        ? await api("/api/maps/compile", design)
        : await api(`/api/maps/${encodeURIComponent(body.map)}`);
      const result = await api("/api/train/seeds", body);
      const curves = result.runs.map((one) => movingAverage(one.returns, windowFor(one.returns.length)));
      const n = result.episodes;
      const mean = Array.from({ length: n }, (_, i) => curves.reduce((sum, c) => sum + c[i], 0) / curves.length);
      const spread = mean.map((m, i) => Math.sqrt(curves.reduce((sum, c) => sum + (c[i] - m) ** 2, 0) / curves.length));
      const run = this.keep({
        kind: "seeds", body, result, mapKey: this.mapKey(design), mapName: design ? design.name : body.map,
        mean, low: mean.map((m, i) => m - spread[i]), high: mean.map((m, i) => m + spread[i]),
        greedy: meanGreedy(result.runs),
      });
      const walks = result.runs.map((one) => formatReward(one.path_return));
      const shares = Object.fromEntries(Object.keys(this.words.endings).map((label) => [
        label, result.runs.reduce((sum, one) => sum + one.endings[label], 0) / result.runs.length,
      ]));
      this.status.className = "status";
      this.status.textContent = `Trained ${count(seeds, "seed")} × ${count(n, "episode")} in ${result.seconds.toFixed(2)} s. `
        + `The band is the mean ± 1 standard deviation of the seeds' averaged returns; at the end it averages ${formatReward(mean[n - 1])} (${TRAINING_WORDS}). `
        + `Their greedy walks from the start earn ${listed(walks)}. In test runs following their policies, on average over the seeds, ${this.endingsSaid(shares, new World(tables))}.`;
      this.drawCurves(run.id);
    });
  }

  /** Add a run to the session's list, dropping the oldest past the lab's limit. */
  keep(run) {
    run.id = this.nextId;
    run.colour = (this.nextId - 1) % COLOURS.length;
    this.nextId += 1;
    this.runs.push(run);
    while (this.runs.length > this.maxRuns) this.runs.shift();
    return run;
  }

  /** Show or hide what belongs to the shown run: its grid, Q-table, comparison and stepper. */
  setResults(visible) {
    this.results.hidden = !visible;
    this.root.querySelector("#train-learned").hidden = !visible;
  }

  shownRun() {
    return this.runs.find((run) => run.id === this.shown) ?? null;
  }

  fail(error) {
    // Whatever was on the grid belongs to the last good run, not to these settings: hide it.
    this.setResults(false);
    this.shown = null;
    this.drawCurves();
    this.status.className = "status error";
    const field = error instanceof ApiError ? error.field : null;
    const input = field && this.form.querySelector(`[name="${field}"]:not(:disabled)`);
    if (input) {
      input.setAttribute("aria-invalid", "true");
      this.form.querySelector(`#err-${field}`).textContent = typeset(error.message);
      input.focus();
      // The reason is shown once, next to its field.
      this.status.textContent = "Not trained: one setting needs fixing (marked in red, with the reason beside it).";
      return;
    }
    const where = field === "text" ? " (fix the map in the designer, 8.5)" : "";
    this.status.textContent = `Not trained: ${typeset(error.message)}${where}`;
  }

  /** Show run `id` (default: the one shown) on the grid, the Q-table and the stepper. */
  show(id = this.shown) {
    clearInterval(this.timer);
    const run = this.runs.find((one) => one.id === id && one.kind === "single");
    if (!run) return;
    this.shown = run.id;
    this.world = run.world;
    this.result = run.result;
    const result = this.result;
    const { evaluation, rollout, diagnosis } = result;
    this.status.className = "status ok";
    this.status.textContent = `Trained ${count(result.episodes, "episode")} of ${this.learners.get(result.algo).label} in ${result.seconds.toFixed(2)} s (${result.backend}). `
      + `Its learned path: ${typeset(rollout.verdict)}. In ${evaluation.episodes} test runs following its policy, ${this.endingsSaid(evaluation.endings)}.`;
    // Why the policy is (not) optimal, in the learner's words: a paragraph of its own.
    if (diagnosis) {
      const why = Object.assign(document.createElement("span"), { className: "diagnosis", textContent: typeset(diagnosis.text) });
      why.dataset.testid = "train-diagnosis";
      why.dataset.kind = diagnosis.kind;
      this.status.append(" ", why);
    }
    this.setResults(true);
    this.root.querySelector("#train-grid-title").textContent = `What run ${run.id} learned on “${run.mapName}”: the value of each cell and its best moves`;
    this.drawCurves();
    this.drawLearned(this.world.start, null);
    this.walkStatus(null);
    this.explainDiscount();
    this.drawQTable();
    this.compare();
    this.stepper.use(this.world, result);
  }

  /**
   * The shares of each ending in words, the goal first: "0% reached the goal and 100%
   * reached the small goal". The goal is always said (it is the success), and so is every
   * other way this world can end; the time limit when it happened.
   */
  endingsSaid(shares, world = this.world) {
    const possible = world.endings(this.words);
    const said = Object.keys(this.words.endings)
      .sort((a, b) => (b === "goal") - (a === "goal") || (a === "time_limit") - (b === "time_limit"))
      .filter((label) => label === "goal" || shares[label] > 0 || possible.has(label))
      .map((label) => `${percent(shares[label] ?? 0)} ${this.words.endings[label]}`);
    return listed(said);
  }

  /** The grid for the shown run: `robot` where it stands, `trail` the states it walked. */
  drawLearned(robot, trail, extra = {}) {
    drawGrid(this.gridBox, this.world, {
      robot, trail, values: extra.values ?? this.result.v, ties: extra.ties ?? this.result.best_actions,
      highlight: extra.highlight ?? null, maxCell: 64,
      label: "What the robot learned: the value of each cell and its best moves",
    });
  }

  drawCurves(fresh = null) {
    const box = this.root.querySelector("#train-curve");
    const labels = this.labels();
    const series = this.runs.map((run) => run.kind === "single"
      ? { id: run.id, label: labels.get(run.id), colour: run.colour, returns: run.result.returns, greedy: run.result.greedy }
      : { id: run.id, label: labels.get(run.id), colour: run.colour, mean: run.mean, low: run.low, high: run.high, greedy: run.greedy });
    const figure = this.root.querySelector("#train-figure");
    figure.hidden = series.length === 0;
    if (!series.length) return;
    drawChart(box, series, {
      selected: this.shown ?? fresh, zoomed: this.zoomed,
      onZoom: (zoomed) => {
        this.zoomed = zoomed;
        this.drawCurves();
      },
    });
    this.drawLegend(labels);
  }

  /** The legend: one entry per run, named by what differs; a button shows it on the grid. */
  drawLegend(labels) {
    const list = this.root.querySelector("#train-runs");
    const items = this.runs.map((run) => {
      const item = document.createElement("li");
      item.className = "run";
      item.dataset.testid = "run";
      const swatch = document.createElement("span");
      swatch.className = "swatch";
      swatch.setAttribute("aria-hidden", "true");
      swatch.style.setProperty("--colour", COLOURS[run.colour % COLOURS.length]);
      swatch.dataset.dash = `${run.colour % 8}`;
      const last = run.kind === "single"
        ? movingAverage(run.result.returns, windowFor(run.result.returns.length)).at(-1)
        : run.mean.at(-1);
      const name = document.createElement(run.kind === "single" ? "button" : "span");
      name.className = "run-name";
      name.textContent = `${run.id}. ${labels.get(run.id)}`;
      const final = document.createElement("span");
      final.className = "run-final";
      // The training return (exploring) next to what the learned policy earns (greedy): the
      // greedy line's last point, or (no greedy curve) the greedy walk's total.
      const walked = run.kind === "single"
        ? run.result.rollout.total_reward
        : run.result.runs.reduce((sum, one) => sum + one.path_return, 0) / run.result.runs.length;
      const greedy = (run.kind === "single" ? run.result.greedy : run.greedy)?.returns.at(-1) ?? walked;
      // Three pieces that each stay on one line, so a phone wraps between them.
      const pieces = ["at the end:", `${TRAINING_WORDS} ${formatReward(last)} ·`, `${GREEDY_WORDS} ${formatReward(greedy)}`];
      final.replaceChildren(...pieces.flatMap((text, i) => [...(i ? [" "] : []), Object.assign(document.createElement("span"), { textContent: text })]));
      final.title = `${TRAINING_WORDS}: the training episodes' return, averaged, exploration included. ${GREEDY_WORDS}: what the greedy policy earns from the start.`;
      if (run.kind === "single") {
        name.type = "button";
        name.setAttribute("aria-pressed", `${run.id === this.shown}`);
        name.title = "Show this run on the grid";
        name.addEventListener("click", () => this.show(run.id));
      }
      const remove = document.createElement("button");
      remove.type = "button";
      remove.className = "run-remove";
      remove.textContent = "×";
      remove.setAttribute("aria-label", `Remove run ${run.id} from the chart`);
      remove.addEventListener("click", () => {
        this.runs = this.runs.filter((one) => one.id !== run.id);
        if (this.shown === run.id) {
          this.shown = null;
          this.setResults(false);
        }
        this.drawCurves();
      });
      item.append(swatch, name, remove, final);
      return item;
    });
    list.replaceChildren(...items);
  }

  /**
   * Each run's name: the settings in which the runs on the chart differ ("ε = 0" and
   * "ε = 0.1"), or, for one run, its main settings.
   */
  labels() {
    const words = (run) => {
      const b = run.body;
      const schedule = SCHEDULE_WORDS[b.schedule] ?? { label: b.schedule };
      return {
        map: `map ${run.mapName}`,
        algo: this.learners.get(b.algo)?.label ?? b.algo,
        schedule: schedule.label,
        epsilon: b.epsilon === undefined || schedule.ignoresEpsilon ? null : `ε = ${setting(b.epsilon)}`,
        epsilon_min: b.epsilon_min === undefined ? null : `ε floor ${setting(b.epsilon_min)}`,
        temperature: b.temperature === undefined ? null : `τ = ${setting(b.temperature)}`,
        alpha: `α = ${setting(b.alpha)}`,
        gamma: `γ = ${setting(b.gamma)}`,
        episodes: count(b.episodes, "episode"),
        seed: run.kind === "seeds" ? `seeds ${b.seed}–${b.seed + b.seeds - 1}` : `seed ${b.seed}`,
        design: b.text ? `design “${run.mapName}”` : null,
      };
    };
    const all = this.runs.map(words);
    const keys = Object.keys(all[0] ?? {});
    const differing = keys.filter((key) => new Set(all.map((w) => w[key] ?? "")).size > 1);
    const labels = new Map();
    this.runs.forEach((run, index) => {
      const w = all[index];
      let parts = differing.map((key) => w[key]).filter(Boolean);
      if (!parts.length) {
        parts = this.runs.length > 1 ? ["same settings"] : [w.map, w.algo, w.epsilon ?? w.schedule].filter(Boolean);
      }
      if (run.kind === "seeds" && !differing.includes("seed")) parts.push(`mean of ${count(run.body.seeds, "seed")}`);
      labels.set(run.id, parts.join(", "));
    });
    return labels;
  }

  /** Why V(start) is not the path's total: it counts a reward t moves ahead only γ^t. */
  explainDiscount() {
    const { rollout, config, v } = this.result;
    const gamma = config.gamma;
    const discounted = rollout.rewards.reduce((sum, r, t) => sum + r * gamma ** t, 0);
    const last = rollout.rewards.at(-1) ?? 0;
    this.root.querySelector("#train-discount").textContent =
      `Why is V(start) = ${formatValue(v[this.world.start])} when the path pays ${formatReward(rollout.total_reward)}? `
      + `A value is a discounted total: a reward t moves ahead counts only γ^t of itself (γ = ${setting(gamma)}), so the last reward of this `
      + `${count(rollout.steps, "move")} path, ${formatReward(last)}, is worth ${signedValue(last * gamma ** Math.max(0, rollout.steps - 1))} from the start. `
      + `The path's rewards discounted this way add up to ${formatValue(discounted)}; the path's plain total is ${formatReward(rollout.total_reward)}.`;
  }

  drawQTable() {
    drawQTable(this.root.querySelector("#train-qtable"), this.world, this.result);
  }

  /** Ring state `state` on the grid and in the Q-table (null: neither). */
  point(state, from = null) {
    for (const node of this.root.querySelectorAll("#train-grid .highlight, #train-qtable .highlight")) node.classList.remove("highlight");
    if (state === null || state === undefined || !this.shown) return;
    this.gridBox.querySelector(`.cell[data-state="${state}"]`)?.classList.add("highlight");
    const row = this.root.querySelector(`#train-qtable tr[data-state="${state}"]`);
    if (!row) return;
    row.classList.add("highlight");
    if (from !== "table") {
      // Scroll the table's own box, never the page.
      const box = this.root.querySelector("#train-qtable");
      const top = row.offsetTop - box.clientHeight / 2;
      box.scrollTop = Math.max(0, top);
    }
  }

  compare() {
    if (!this.result) return;
    const run = this.shownRun();
    if (!run) return;
    const box = this.root.querySelector("#train-compare");
    const walk = this.result.rollout;
    const robot = `Trained robot: ${formatReward(walk.total_reward)} in ${count(walk.steps, "move")} (${this.words.endings[walk.ending] ?? walk.ending}).`;
    // The simulator keys a played design as "design:<name>", like run.mapKey.
    const mine = manualBest(run.mapKey);
    const you = mine === undefined
      ? ` You have not finished “${run.mapName}” by hand yet: play it in the simulator (8.9) to compare.`
      : ` Your best by hand on “${run.mapName}”: ${formatReward(mine)}. ${mine >= walk.total_reward ? "You matched or beat the robot!" : "The robot did better: can you find its route?"}`;
    box.textContent = robot + you;
  }

  walkStatus(index) {
    const status = this.root.querySelector("#train-path");
    if (index === null) {
      status.textContent = "";
      return;
    }
    const { rollout } = this.result;
    const steps = this.result.path.length - 1;
    const soFar = rollout.rewards.slice(0, index).reduce((sum, r) => sum + r, 0);
    const last = index === steps ? `: ${typeset(rollout.verdict)}.` : "";
    status.textContent = `Step ${index} of ${steps} · return so far ${formatReward(soFar)}${last}`;
  }

  animate() {
    clearInterval(this.timer);
    const states = this.result.path;
    let index = 0;
    const tick = () => {
      this.drawLearned(states[index], states.slice(0, index + 1));
      this.walkStatus(index);
      index += 1;
      if (index >= states.length) clearInterval(this.timer);
    };
    tick();
    this.timer = setInterval(tick, 320);
  }
}

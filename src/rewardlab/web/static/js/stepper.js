// The update stepper (8.8): one update of the run's learner at a time, said in that
// learner's own terms (Q-learning's best next value, SARSA's next move, Expected SARSA's
// weighted average, Double Q's other table, Monte Carlo's return), with its arithmetic, the
// cell it changes ringed on a grid of the table as it stood then, and that cell's Q-row. The
// sentences are the library's (each trace record's `move`, `result` and `formula`): the page
// only lays them out. Any episode of the run can be opened: the server trains the same run
// again (same seed, same bytes) and records that episode's updates, with the table just
// before them, so the page can replay them exactly.

import { api } from "./api.js";
import { drawGrid } from "./gridview.js";
import { value as formatValue, typeset } from "./format.js";

/**
 * Every action of `row` whose value equals its best: the learner's own tie rule (its kernel
 * compares exactly), so for a learner that chooses on the table being replayed these are
 * the ties its trace records as `best`.
 */
function tiedBest(row) {
  const best = Math.max(...row);
  return row.map((v, a) => (v === best ? a : -1)).filter((a) => a >= 0);
}

export class Stepper {
  constructor(root, trainer) {
    this.root = root;
    this.trainer = trainer;
    this.view = root.querySelector("#trace-view");
    this.grid = root.querySelector("#trace-grid");
    this.episode = root.querySelector("#trace-episode");
    this.episodeOut = root.querySelector("#trace-episode-out");
    root.querySelector("#trace-next").addEventListener("click", () => this.show(this.index + 1));
    root.querySelector("#trace-prev").addEventListener("click", () => this.show(this.index - 1));
    root.querySelector("#trace-go").addEventListener("click", () => this.jump(Number(this.episode.value) - 1));
    root.querySelector("#trace-last").addEventListener("click", () => this.jump(this.result.episodes - 1));
    root.querySelector("#trace-first").addEventListener("click", () => this.jump(0));
    this.spreadButton = root.querySelector("#trace-spread");
    this.spreadButton.addEventListener("click", () => this.spread());
    this.episode.addEventListener("input", () => {
      this.episodeOut.textContent = this.episode.value;
    });
    this.episode.addEventListener("change", () => this.jump(Number(this.episode.value) - 1));
  }

  /**
   * Open episodes 1, 2, 3, 5, 8, … up to the last, one after another: the small grid shows
   * the table before each, so the goal's reward can be seen flowing back toward the start.
   */
  async spread() {
    if (this.spreading) {
      this.spreading = false;
      return;
    }
    const result = this.result;
    const episodes = [];
    for (let e = 1, f = 2; e <= result.episodes; [e, f] = [f, e + f]) episodes.push(e);
    if (episodes.at(-1) !== result.episodes) episodes.push(result.episodes);
    this.spreading = true;
    this.spreadButton.textContent = "■ Stop";
    for (const episode of episodes) {
      if (!this.spreading || this.result !== result) break;
      await this.jump(episode - 1);
      await new Promise((done) => setTimeout(done, 700));
    }
    this.spreading = false;
    this.spreadButton.textContent = "▶ Watch the values spread";
  }

  /** A new run: its trace starts at episode 1. */
  use(world, result) {
    this.spreading = false;
    this.world = world;
    this.result = result;
    this.episode.min = "1";
    this.episode.max = `${result.episodes}`;
    this.episode.value = "1";
    this.episodeOut.textContent = "1";
    this.load(result.trace, null, 0);
  }

  /** The table before the first update: sent by the server, or all q_init from episode 1. */
  load(trace, startQ, from) {
    this.trace = trace;
    this.from = from;
    const nActions = this.world.action_names.length;
    const fresh = () => Array.from({ length: this.world.nStates }, () => Array(nActions).fill(this.result.config.q_init));
    this.startQ = startQ ?? (from === 0 ? fresh() : null);
    // A learner with two tables (Double Q) updates one of them at a time, and each record
    // names which: its trace cannot be replayed on one table (early on the replay can agree
    // by luck, both tables being all q_init). Any other trace is replayed once, and the
    // table kept only if every step agrees.
    if (trace.some((t) => t.table)) this.startQ = null;
    if (this.startQ) {
      const q = this.startQ.map((row) => [...row]);
      const agrees = trace.every((t) => {
        const same = Math.abs(q[t.state][t.action] - t.old_q) < 1e-9;
        q[t.state][t.action] = t.new_q;
        return same;
      });
      if (!agrees) this.startQ = null;
    }
    this.index = 0;
    this.show(0);
  }

  /** Train the same run again, recording episode `episode` (0-based) and on. */
  async jump(episode) {
    const target = Math.max(0, Math.min(this.result.episodes - 1, episode));
    const run = this.trainer.shownRun();
    if (!run) return;
    this.view.textContent = `Opening episode ${target + 1}…`;
    try {
      const again = await api("/api/train/trace", { ...run.body, trace_from: target });
      this.episode.value = `${target + 1}`;
      this.episodeOut.textContent = `${target + 1}`;
      this.load(again.trace, again.trace_q, target);
    } catch (error) {
      this.view.textContent = `Could not open episode ${target + 1}: ${typeset(error.message)}`;
    }
  }

  /** The Q-table just before update `index`, replayed from the start of the trace. */
  tableBefore(index) {
    if (!this.startQ) return null;
    const q = this.startQ.map((row) => [...row]);
    for (let i = 0; i < index; i += 1) q[this.trace[i].state][this.trace[i].action] = this.trace[i].new_q;
    return q;
  }

  show(index) {
    const trace = this.trace;
    if (!trace.length) {
      this.view.textContent = "This algorithm recorded no single updates.";
      this.grid.replaceChildren();
      return;
    }
    this.index = Math.max(0, Math.min(index, trace.length - 1));
    const t = trace[this.index];
    const arrows = this.world.arrows ?? this.world.action_names;
    const q = this.tableBefore(this.index);
    const row = q ? q[t.state] : null;
    const learner = this.trainer.learners.get(this.result.algo)?.label ?? this.result.algo;
    const head = `${learner} update ${this.index + 1} of ${trace.length} · episode ${t.episode + 1} of ${this.result.episodes}, move ${t.step + 1}`;
    const paragraph = (text, className = "") => Object.assign(document.createElement("p"), { textContent: text, className });
    const formula = paragraph(typeset(t.formula), "formula small");
    formula.dataset.testid = "trace-formula";
    const parts = [paragraph(head, "trace-head"), paragraph(typeset(t.move)), paragraph(typeset(t.result)), formula];
    for (const [node, testid] of [[parts[1], "trace-move"], [parts[2], "trace-result"]]) node.dataset.testid = testid;
    // SARSA picks its next move before it updates the last one, and Monte Carlo picks every
    // move before its end-of-episode updates: the record's ties are then those of an earlier
    // table than the one shown, which is said rather than left to look like a contradiction.
    const ties = row ? tiedBest(row) : null;
    if (row && (t.best_value !== Math.max(...row) || t.best.join() !== ties.join())) {
      const earlier = paragraph("It chose this move earlier, before the updates since then changed this cell's row: the grid and the row below show the table just before this update, not the one it chose on.", "note small");
      earlier.dataset.testid = "trace-earlier";
      parts.splice(3, 0, earlier);
    }
    if (row) parts.push(this.qRow(row, t, arrows));
    this.view.replaceChildren(...parts);
    if (q) {
      const values = q.map((r) => Math.max(...r));
      const ties = q.map((r, s) => (this.world.blocked[s] || this.world.terminal[s] ? [] : tiedBest(r)));
      drawGrid(this.grid, this.world, {
        robot: t.state, values, ties, highlight: t.state, maxCell: 56,
        label: `The Q-table as it stood before update ${this.index + 1}: the robot's cell is ringed`,
      });
    } else {
      this.grid.replaceChildren();
    }
    this.trainer.point(t.state, "stepper");
    this.root.querySelector("#trace-prev").disabled = this.index === 0;
    this.root.querySelector("#trace-next").disabled = this.index === trace.length - 1;
  }

  /** The updated cell's Q-row: before, and the one value the update changes. */
  qRow(row, t, arrows) {
    const table = document.createElement("table");
    table.className = "qtable qrow";
    table.dataset.testid = "trace-qrow";
    table.createCaption().textContent = "This cell's row of the Q-table";
    const head = table.createTHead().insertRow();
    const corner = document.createElement("th");
    corner.scope = "col";
    corner.textContent = "";
    head.append(corner);
    this.world.action_names.forEach((name, a) => {
      const th = document.createElement("th");
      th.scope = "col";
      th.textContent = `${arrows[a]} ${name}`;
      head.append(th);
    });
    const body = table.createTBody();
    const before = body.insertRow();
    before.append(Object.assign(document.createElement("th"), { scope: "row", textContent: "before" }));
    row.forEach((v) => {
      before.insertCell().textContent = formatValue(v);
    });
    const after = body.insertRow();
    after.append(Object.assign(document.createElement("th"), { scope: "row", textContent: "after" }));
    row.forEach((v, a) => {
      const cell = after.insertCell();
      cell.textContent = formatValue(a === t.action ? t.new_q : v);
      if (a === t.action) cell.className = "changed";
    });
    return table;
  }
}

// The update stepper (8.8): one Q-learning update at a time, with its arithmetic, the cell it
// changes ringed on a grid of the table as it stood then, and that cell's Q-row. Any
// episode of the run can be opened: the server trains the same run again (same seed, same
// bytes) and records that episode's updates, with the table just before them, so the page
// can replay them exactly. Ties are named as ties.

import { api } from "./api.js";
import { drawGrid } from "./gridview.js";
import { reward as formatReward, value as formatValue, typeset } from "./format.js";

const SAME = 1e-12;

function num(number) {
  // A reward inside the arithmetic: "−1", "10", "2.25" (no "+" inside brackets).
  return formatReward(number).replace(/^\+/, "");
}

function setting(number) {
  return `${+Number(number).toPrecision(6)}`;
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
    // A learner with two tables (Double Q) updates one of them at a time: its trace cannot
    // be replayed on one table. Replay it once and keep the table only if every step agrees.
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
    const names = this.world.action_names;
    const arrows = this.world.arrows ?? names;
    const where = (state) => {
      const { row, col } = this.world.position(state);
      return `row ${row + 1}, column ${col + 1}`;
    };
    const q = this.tableBefore(this.index);
    const row = q ? q[t.state] : null;
    let choice;
    if (t.explored) {
      choice = `explored: it tried a random move, ${names[t.action]}`;
    } else if (row) {
      const best = Math.max(...row);
      const tied = row.map((v, a) => (Math.abs(v - best) < SAME ? a : -1)).filter((a) => a >= 0);
      choice = tied.length > 1
        ? `had a tie: ${tied.map((a) => names[a]).join(", ")} were all its best at ${formatValue(best)}, so it picked one of them at random, ${names[t.action]}`
        : `exploited: it took its best-known move, ${names[t.action]} (Q = ${formatValue(best)})`;
    } else {
      choice = `exploited: it took its best-known move, ${names[t.action]}`;
    }
    // A negative number after "×" or "−" goes in brackets: "0.9 × (−0.96) − (−1.04)".
    const term = (number) => (number < 0 && formatValue(number).startsWith("−") ? `(${formatValue(number)})` : formatValue(number));
    const future = t.terminated
      ? `(${num(t.reward)} − ${term(t.old_q)})`
      : `(${num(t.reward)} + ${setting(t.gamma)} × ${term(t.future)} − ${term(t.old_q)})`;
    const lines = [
      `Update ${this.index + 1} of ${trace.length} · episode ${t.episode + 1} of ${this.result.episodes}, move ${t.step + 1}`,
      `In ${where(t.state)} the robot ${choice}.`,
      `It got ${formatReward(t.reward)} (${t.event}) and landed in ${where(t.next_state)}${t.terminated ? ", which ends the episode, so there is no future term" : `, where its best Q-value is ${formatValue(t.future)}`}.`,
    ];
    const paragraphs = lines.map((text, i) => Object.assign(document.createElement("p"), { textContent: text, className: i ? "" : "trace-head" }));
    const formula = document.createElement("p");
    formula.className = "formula small";
    formula.dataset.testid = "trace-formula";
    formula.textContent = `Q(s,a) ← ${formatValue(t.old_q)} + ${setting(t.alpha)} × ${future} = ${formatValue(t.new_q)}`;
    const parts = [...paragraphs, formula];
    if (row) parts.push(this.qRow(row, t, arrows));
    this.view.replaceChildren(...parts);
    if (q) {
      const values = q.map((r) => Math.max(...r));
      const ties = q.map((r, s) => {
        if (this.world.blocked[s] || this.world.terminal[s]) return [];
        const best = Math.max(...r);
        return r.map((v, a) => (Math.abs(v - best) < SAME ? a : -1)).filter((a) => a >= 0);
      });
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

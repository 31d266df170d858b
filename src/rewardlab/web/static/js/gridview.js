// Drawing a world as an HTML table: every cell says what it is in words, not just emoji or colour.

import { CELL, ROBOT, plain } from "./world.js";

/**
 * Render `world` into `box`.
 * options.robot: state of the robot; options.values: a number per state (heatmap);
 * options.policy: an action index per state (arrows); options.trail: states visited;
 * options.ties: per state, every action tied for best (several: all their arrows and "=").
 */
export function drawGrid(box, world, options = {}) {
  const { robot = null, values = null, policy = null, trail = null, ties = null, caption = "" } = options;
  const table = document.createElement("table");
  table.className = "world";
  table.style.setProperty("--cols", world.n_cols);
  if (world.n_cols > 10) table.classList.add("dense");
  if (caption) table.createCaption().textContent = caption;
  const scale = values ? valueScale(values, world) : null;
  const body = table.createTBody();
  for (let row = 0; row < world.n_rows; row += 1) {
    const tr = body.insertRow();
    for (let col = 0; col < world.n_cols; col += 1) {
      const state = row * world.n_cols + col;
      const kind = world.rows[row][col];
      const td = tr.insertCell();
      td.className = `cell kind-${kindClass(kind)}`;
      td.dataset.state = state;
      const words = [CELL[kind].word];
      let emoji = CELL[kind].emoji;
      if (state === robot) {
        td.classList.add("robot");
        emoji = ROBOT;
        words.unshift("robot");
      }
      if (trail && trail.includes(state) && state !== robot) td.classList.add("trail");
      const icon = document.createElement("span");
      icon.className = "icon";
      icon.setAttribute("aria-hidden", "true");
      icon.textContent = emoji;
      td.append(icon);
      const label = document.createElement("span");
      label.className = "word";
      label.textContent = state === robot ? "robot" : (kind === "." ? "" : CELL[kind].word);
      td.append(label);
      if (policy && policy[state] !== null && policy[state] !== undefined) {
        const tied = ties && ties[state].length > 1 ? ties[state] : [policy[state]];
        const names = tied.map((action) => world.action_names[action]);
        const arrow = document.createElement("span");
        arrow.className = tied.length > 1 ? "arrow tie" : "arrow";
        arrow.setAttribute("aria-hidden", "true");
        // The tables' arrows, one per action; without them no arrow is drawn (the words still say).
        const arrows = tied.map((action) => world.arrows?.[action] ?? "");
        arrow.textContent = (tied.length > 1 ? "=" : "") + arrows.join("");
        td.append(arrow);
        words.push(tied.length > 1 ? `best moves tie: ${names.join(" or ")}` : `best move ${names[0]}`);
      }
      if (values && !world.blocked[state]) {
        const number = document.createElement("span");
        number.className = "value";
        number.textContent = plain(values[state]);
        td.append(number);
        td.style.setProperty("--heat", scale(values[state]));
        td.classList.add("heat");
        words.push(`value ${plain(values[state])}`);
      }
      const hidden = document.createElement("span");
      hidden.className = "visually-hidden";
      hidden.textContent = `Row ${row + 1}, column ${col + 1}: ${words.join(", ")}`;
      td.append(hidden);
    }
  }
  box.replaceChildren(table);
  return table;
}

export function kindClass(kind) {
  return { S: "start", G: "goal", g: "small-goal", X: "danger", "#": "wall", ".": "empty" }[kind];
}

function valueScale(values, world) {
  const open = values.filter((_, state) => !world.blocked[state] && !world.terminal[state]);
  const low = Math.min(...open);
  const high = Math.max(...open);
  return (value) => (high > low ? (value - low) / (high - low) : 0.5).toFixed(3);
}

// The Q-table view: one row per cell the robot can stand in, one column per action, the best
// action(s) of each row starred. The trainer and the notebook's Trainer widget draw with it.

import { value as formatValue } from "./format.js";

const MARKS = { S: " 🚪", G: " 🏁", g: " ⭐", X: " ⚠️" };

/**
 * Draw the Q-table of `result` ({q, best_actions}) for `world` (a World from world.js)
 * into `box`, replacing what was there. Rows carry data-state, so a grid can point at them.
 */
export function drawQTable(box, world, result) {
  const { q, best_actions: ties } = result;
  const names = world.action_names;
  const arrows = world.arrows ?? names;
  const table = document.createElement("table");
  table.className = "qtable";
  table.createCaption().textContent = `Q-table: ${q.length} states × ${names.length} actions (★ best; several ★ in a row are a tie)`;
  const head = table.createTHead().insertRow();
  const cellHead = document.createElement("th");
  cellHead.scope = "col";
  cellHead.textContent = "Cell";
  head.append(cellHead);
  names.forEach((name, action) => {
    const th = document.createElement("th");
    th.scope = "col";
    const glyph = document.createElement("span");
    glyph.setAttribute("aria-hidden", "true");
    glyph.textContent = `${arrows[action]} `;
    const word = document.createElement("span");
    word.className = "qword";
    word.textContent = name;
    th.append(glyph, word);
    head.append(th);
  });
  const body = table.createTBody();
  q.forEach((values, state) => {
    if (world.blocked[state]) return;
    const row = body.insertRow();
    row.dataset.state = state;
    row.tabIndex = -1;
    const th = document.createElement("th");
    th.scope = "row";
    const { row: r, col: c } = world.position(state);
    th.textContent = `r${r + 1} c${c + 1}${MARKS[world.cell(state)] ?? ""}`;
    th.title = `row ${r + 1}, column ${c + 1}${world.terminal[state] ? " (ends the episode)" : ""}`;
    row.append(th);
    values.forEach((number, action) => {
      const cell = row.insertCell();
      const best = ties[state].includes(action);
      cell.textContent = `${formatValue(number)}${best ? "★" : ""}`;
      if (best) cell.className = "best";
    });
  });
  box.replaceChildren(table);
}

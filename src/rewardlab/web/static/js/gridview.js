// The one grid view of the lab: the simulator, the designer and the trainer all draw with it.
//
// Cells are HTML (each says what it is in words, not just emoji or colour); what is drawn
// on top of them (the best moves as arrows from the cell centre, the path as a trail) is
// one SVG laid over the cells. Everything is sized from the cell size, which is worked out
// from the width the grid has, so a 4 × 12 cliff or the largest design stays readable and
// nothing is text that can overflow its cell.
//
// Stacking order, bottom to top: a cell's shading, the trail, the arrows, the cell's icon
// and value (arrows keep out of the icon's disc, so they never cover it).

import { CELL, ROBOT } from "./world.js";
import { value as formatValue } from "./format.js";

const NS = "http://www.w3.org/2000/svg";
/** The arrow of each move name, drawn as a direction (dx, dy) from the cell centre. */
const DIRECTIONS = { up: [0, -1], right: [1, 0], down: [0, 1], left: [-1, 0] };
const WORDS = { up: "up", right: "right", down: "down", left: "left" };

/** Cells at least this wide show each value as a number; smaller ones show the shading only. */
const VALUE_CELL = 48;
/** Cells at least this wide show the word under the icon ("START", "GOAL"). */
const WORD_CELL = 56;

const drawn = new WeakMap();
const observer = typeof ResizeObserver === "undefined" ? null : new ResizeObserver((entries) => {
  for (const entry of entries) {
    const last = drawn.get(entry.target);
    if (last && Math.abs(entry.target.clientWidth - last.width) > 1) drawGrid(entry.target, last.layout, last.options);
  }
});

export function kindClass(kind) {
  return { S: "start", G: "goal", g: "small-goal", X: "danger", "#": "wall", ".": "empty" }[kind];
}

function svg(name, attributes = {}) {
  const node = document.createElementNS(NS, name);
  for (const [key, val] of Object.entries(attributes)) node.setAttribute(key, val);
  return node;
}

/** The cell size for `cols` columns in `width` pixels, within the grid's smallest and largest. */
export function cellSize(width, cols, { minCell = 10, maxCell = 72 } = {}) {
  const gap = (size) => (size >= 40 ? 4 : size >= 22 ? 2 : 1);
  let size = maxCell;
  while (size > minCell && cols * size + (cols - 1) * gap(size) > width) size -= 1;
  return { size, gap: gap(size) };
}

/**
 * Draw `layout` (a world's tables, or a designer's {rows, n_rows, n_cols}) into `box`.
 *
 * options.robot: the robot's state; options.values: a number per state (shading, and the
 * number on big cells); options.ties: per state, every action tied for best (one arrow
 * each, from the cell centre); options.trail: the states a walk visited, in order;
 * options.cue: {state, kind: "wall" | "danger" | "goal", move} flashes that cell;
 * options.highlight: a state to ring (the one the Q-table or the stepper points at);
 * options.interactive: a keyboard grid (the designer), with options.focus {row, col};
 * options.label: the grid's accessible name; options.minCell / maxCell: cell size bounds.
 */
export function drawGrid(box, layout, options = {}) {
  let { ties = null } = options;
  const {
    robot = null, values = null, trail = null, cue = null, highlight = null,
    interactive = false, focus = null, label = "", minCell, maxCell,
  } = options;
  const nRows = layout.n_rows ?? layout.rows.length;
  const nCols = layout.n_cols ?? layout.rows[0].length;
  // The view keeps a 4 px margin all round, for the rings drawn outside a cell.
  const width = box.clientWidth ? box.clientWidth - 8 : (maxCell ?? 72) * nCols;
  const { size, gap } = cellSize(width, nCols, { minCell, maxCell });
  const showValues = Boolean(values) && size >= VALUE_CELL;
  const showWords = !interactive && !values && !ties && size >= WORD_CELL;
  const pitch = size + gap;
  const kindAt = (state) => layout.rows[Math.floor(state / nCols)][state % nCols];
  // A danger cell that sends the robot back to the start is never stood in: no moves, no value.
  const unvisited = (state) => layout.danger === "restart" && kindAt(state) === "X";
  if (ties) ties = ties.map((tied, state) => (unvisited(state) ? [] : tied));
  const blocked = (state) => layout.blocked?.[state] ?? layout.rows[Math.floor(state / nCols)][state % nCols] === "#";

  const view = document.createElement("div");
  view.className = "gv";
  if (showValues) view.classList.add("with-values");
  if (ties) view.classList.add("with-arrows");
  if (showWords) view.classList.add("with-words");
  view.style.setProperty("--cell", `${size}px`);
  view.style.setProperty("--gap", `${gap}px`);
  const cells = document.createElement("div");
  cells.className = "gv-cells";
  cells.setAttribute("role", interactive ? "grid" : "table");
  if (label) cells.setAttribute("aria-label", label);
  const scale = values ? valueScale(values, layout, nCols) : null;
  /** The cells whose icon the arrows must keep out of. */
  const iconic = new Set();
  for (let row = 0; row < nRows; row += 1) {
    const line = document.createElement("div");
    line.className = "gv-row";
    line.setAttribute("role", "row");
    for (let col = 0; col < nCols; col += 1) {
      const state = row * nCols + col;
      const kind = layout.rows[row][col];
      const cell = document.createElement("div");
      cell.className = `cell kind-${kindClass(kind)}`;
      cell.setAttribute("role", interactive ? "gridcell" : "cell");
      cell.dataset.state = state;
      cell.dataset.row = row;
      cell.dataset.col = col;
      const words = [CELL[kind].word];
      let emoji = CELL[kind].emoji;
      if (state === robot) {
        cell.classList.add("robot");
        emoji = ROBOT;
        words.unshift("robot");
      }
      if (state === highlight) cell.classList.add("highlight");
      if (cue && cue.state === state) cell.classList.add(`cue-${cue.kind}`);
      if (emoji) {
        iconic.add(state);
        const icon = document.createElement("span");
        icon.className = "icon";
        icon.setAttribute("aria-hidden", "true");
        icon.textContent = emoji;
        cell.append(icon);
      }
      if (showWords && (kind !== "." || state === robot)) {
        const word = document.createElement("span");
        word.className = "word";
        word.setAttribute("aria-hidden", "true");
        word.textContent = state === robot ? "robot" : CELL[kind].word;
        cell.append(word);
      }
      const visited = !unvisited(state);
      const tied = ties?.[state] ?? [];
      if (tied.length) {
        const names = tied.map((action) => layout.action_names[action]);
        words.push(tied.length > 1 ? `best moves tie: ${names.join(" or ")}` : `best move ${names[0]}`);
      }
      // A cell that ends the episode has nothing ahead of it: its value says nothing.
      if (values && !blocked(state) && visited && !layout.terminal?.[state]) {
        const shaded = scale.shades(state);
        if (shaded) {
          cell.classList.add("heat");
          cell.style.setProperty("--heat", scale.of(values[state]));
        }
        words.push(`value ${formatValue(values[state])}`);
        if (showValues) {
          const number = document.createElement("span");
          number.className = "value";
          number.setAttribute("aria-hidden", "true");
          number.textContent = formatValue(values[state]);
          cell.append(number);
        }
      }
      if (interactive) {
        cell.tabIndex = focus && row === focus.row && col === focus.col ? 0 : -1;
        cell.setAttribute("aria-label", `Row ${row + 1}, column ${col + 1}: ${words.join(", ")}`);
      } else {
        const hidden = document.createElement("span");
        hidden.className = "visually-hidden";
        hidden.textContent = `Row ${row + 1}, column ${col + 1}: ${words.join(", ")}`;
        cell.append(hidden);
      }
      line.append(cell);
    }
    cells.append(line);
  }
  view.append(cells);

  const overlay = svg("svg", {
    class: "gv-overlay", "aria-hidden": "true", focusable: "false",
    width: nCols * pitch - gap, height: nRows * pitch - gap,
    viewBox: `0 0 ${nCols * pitch - gap} ${nRows * pitch - gap}`,
  });
  const centre = (state) => {
    const row = Math.floor(state / nCols);
    const col = state % nCols;
    // With a number on top of the cell, the icon and the arrows sit in the square below it.
    const cy = showValues ? 0.6 : (showWords ? 0.42 : 0.5);
    return [col * pitch + size / 2, row * pitch + size * cy];
  };
  if (trail && trail.length) overlay.append(drawTrail(trail, centre, layout, nCols, size));
  if (ties) overlay.append(drawArrows(ties, layout, centre, iconic, size, showValues));
  if (cue && cue.kind === "wall" && cue.move in DIRECTIONS) overlay.append(drawBump(cue, centre, size));
  view.append(overlay);
  box.replaceChildren(view);
  drawn.set(box, { layout, options, width: box.clientWidth });
  observer?.observe(box);
  return view;
}

/** The path as a line through the cell centres; a jump (back to the start) is dashed. */
function drawTrail(trail, centre, layout, nCols, size) {
  const group = svg("g", { class: "gv-trail" });
  const neighbours = (a, b) => {
    const [ra, ca, rb, cb] = [Math.floor(a / nCols), a % nCols, Math.floor(b / nCols), b % nCols];
    return Math.abs(ra - rb) + Math.abs(ca - cb) === 1;
  };
  let walked = "";
  let jumps = "";
  trail.forEach((state, index) => {
    const [x, y] = centre(state);
    const previous = trail[index - 1];
    if (index === 0) walked += `M${x},${y}`;
    else if (neighbours(previous, state)) walked += `L${x},${y}`;
    else if (previous !== state) {
      const [px, py] = centre(previous);
      jumps += `M${px},${py}L${x},${y}`;
      walked += `M${x},${y}`;
    }
  });
  const width = Math.max(2, size * 0.16);
  group.append(svg("path", { d: walked, class: "trail-line", "stroke-width": width, "data-testid": "trail" }));
  if (jumps) group.append(svg("path", { d: jumps, class: "trail-jump", "stroke-width": Math.max(1, width / 2) }));
  const [sx, sy] = centre(trail[0]);
  group.append(svg("circle", { cx: sx, cy: sy, r: width * 0.9, class: "trail-end" }));
  return group;
}

/**
 * One arrow per best move, pointing out of the cell centre. A cell with an icon keeps its
 * arrows outside the icon; a tie draws every tied arrow, in the tie colour.
 */
function drawArrows(ties, layout, centre, iconic, size, withValues) {
  const group = svg("g", { class: "gv-arrows" });
  const head = size * 0.09;
  const half = size * 0.07;
  const shaft = Math.max(1, size * 0.045);
  ties.forEach((tied, state) => {
    if (!tied || !tied.length) return;
    const [cx, cy] = centre(state);
    const inner = size * (iconic.has(state) ? (withValues ? 0.2 : 0.23) : 0.1);
    const outer = size * (withValues ? 0.36 : 0.44);
    for (const action of tied) {
      const name = layout.action_names[action];
      const [dx, dy] = DIRECTIONS[name] ?? [0, 0];
      if (!dx && !dy) continue;
      const [px, py] = [-dy, dx];
      const at = (along, across) => `${(cx + dx * along + px * across).toFixed(2)},${(cy + dy * along + py * across).toFixed(2)}`;
      const neck = outer - head;
      const points = [
        at(inner, -shaft / 2), at(neck, -shaft / 2), at(neck, -half), at(outer, 0),
        at(neck, half), at(neck, shaft / 2), at(inner, shaft / 2),
      ];
      group.append(svg("polygon", {
        points: points.join(" "),
        class: tied.length > 1 ? "gv-arrow tie" : "gv-arrow",
        "data-state": state,
        "data-move": WORDS[name] ?? name,
      }));
    }
  });
  return group;
}

/** A wall bump: a thick bar on the side of the cell the robot ran into. */
function drawBump(cue, centre, size) {
  const [cx, cy] = centre(cue.state);
  const [dx, dy] = DIRECTIONS[cue.move];
  const reach = size * 0.5 - 2;
  const half = size * 0.36;
  const [x, y] = [cx + dx * reach, cy + dy * reach];
  return svg("line", {
    x1: x - dy * half, y1: y - dx * half, x2: x + dy * half, y2: y + dx * half,
    class: "gv-bump", "stroke-width": Math.max(3, size * 0.08),
  });
}

/**
 * Shade by value among the cells where a value means "how good is it to be here": not the
 * walls, the cells that end an episode, or the danger cells (entering them is what costs;
 * shading them as valuable would say the opposite of what the map means).
 */
function valueScale(values, layout, nCols) {
  const kindOf = (state) => layout.rows[Math.floor(state / nCols)][state % nCols];
  const shades = (state) => !layout.blocked?.[state] && !layout.terminal?.[state] && kindOf(state) !== "X" && kindOf(state) !== "#";
  const open = values.filter((_, state) => shades(state));
  const low = Math.min(...open);
  const high = Math.max(...open);
  return {
    shades,
    of: (number) => (high > low ? (number - low) / (high - low) : 0.5).toFixed(3),
  };
}

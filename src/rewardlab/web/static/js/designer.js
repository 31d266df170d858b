// 8.5 and Activities 1–2: paint a grid, edit its rewards, check it on the server, save it.

import { ApiError, api } from "./api.js";
import { CELL } from "./world.js";
import { kindClass } from "./gridview.js";

const REWARDS = ["goal", "step", "wall", "danger", "small_goal"];
/** The rule controls: the API's field name → the form input's name. */
const RULES = { danger: "danger_mode", slip: "slip", max_steps: "max_steps" };
const MOVES = { ArrowUp: [-1, 0], ArrowDown: [1, 0], ArrowLeft: [0, -1], ArrowRight: [0, 1] };

export class Designer {
  /** `limits`: GET /api/meta's limits; `side` bounds the rows and the columns. */
  constructor(root, { play, train }, limits) {
    this.root = root;
    this.side = limits.fields.side;
    this.onPlay = play;
    this.onTrain = train;
    this.gridBox = root.querySelector("#design-grid");
    this.text = root.querySelector("#design-text");
    this.status = root.querySelector("[data-testid=design-status]");
    this.saved = root.querySelector("#design-saved");
    this.from = root.querySelector("#design-from");
    this.focus = { row: 0, col: 0 };
    this.compiled = null;
    root.querySelector("#design-resize").addEventListener("click", () => this.blank());
    root.querySelector("#design-copy").addEventListener("click", () => this.copy(this.from.value));
    root.querySelector("#design-save").addEventListener("click", () => this.save());
    root.querySelector("#design-load").addEventListener("click", () => this.load(this.saved.value));
    root.querySelector("#design-play").addEventListener("click", () => this.compiled && this.onPlay(this.compiled));
    // The trainer gets a way to read the design, not a copy: it trains on the design as it is then.
    root.querySelector("#design-train").addEventListener("click", () => this.compiled && this.onTrain(() => this.design()));
    this.text.addEventListener("input", () => this.fromText());
    for (const input of root.querySelectorAll("#design-rewards input, #design-rules input, #design-rules select")) {
      input.addEventListener(input.tagName === "SELECT" ? "change" : "input", () => this.check());
    }
    this.gridBox.addEventListener("click", (event) => {
      const cell = event.target.closest("[data-row]");
      if (cell) this.paint(Number(cell.dataset.row), Number(cell.dataset.col));
    });
    this.gridBox.addEventListener("keydown", (event) => this.onKey(event));
  }

  async start() {
    const { maps } = await api("/api/maps");
    for (const map of maps.filter((m) => m.n_rows > 1)) this.from.append(new Option(map.name, map.name));
    await this.copy("chapter");
    await this.refreshSaved();
  }

  paintKind() {
    return this.root.querySelector("input[name=paint]:checked").value;
  }

  blank() {
    const size = (id) => Number(this.root.querySelector(id).value);
    const rows = size("#design-rows");
    const cols = size("#design-cols");
    if (!this.fits(rows) || !this.fits(cols)) {
      this.report(false, `Rows and columns must each be ${this.side.words} (got ${rows} × ${cols}).`);
      return;
    }
    this.cells = Array.from({ length: rows }, () => Array(cols).fill("."));
    this.cells[0][0] = "S";
    this.cells[rows - 1][cols - 1] = "G";
    this.focus = { row: 0, col: 0 };
    this.changed();
  }

  /** Whether `count` rows (or columns) is a size the lab accepts. */
  fits(count) {
    return Number.isInteger(count) && count >= this.side.min && count <= this.side.max;
  }

  async copy(name) {
    const tables = await api(`/api/maps/${encodeURIComponent(name)}`);
    this.setRewards(tables.rewards);
    this.setRules(tables);
    this.cells = tables.rows.map((row) => [...row]);
    this.root.querySelector("#design-name").value = `my ${name}`;
    this.changed();
  }

  setRewards(rewards) {
    for (const name of REWARDS) {
      if (rewards[name] !== undefined) this.root.querySelector(`#design-rewards [name=${name}]`).value = rewards[name];
    }
  }

  /** Danger mode, slip and time limit, from a grid map's tables or a saved design (both carry all three). */
  setRules(rules) {
    for (const [field, input] of Object.entries(RULES)) {
      const value = rules[field];
      this.root.querySelector(`#design-rules [name=${input}]`).value = field === "slip" ? +value.toFixed(4) : value;
    }
  }

  rules() {
    const raw = (input) => this.root.querySelector(`#design-rules [name=${input}]`).value;
    const number = (input) => (raw(input) === "" ? null : Number(raw(input)));
    return { danger: raw("danger_mode"), slip: number("slip"), max_steps: number("max_steps") };
  }

  paint(row, col) {
    const kind = this.paintKind();
    // One start only: painting a new start moves it.
    if (kind === "S") this.cells = this.cells.map((line) => line.map((cell) => (cell === "S" ? "." : cell)));
    this.cells[row][col] = kind;
    this.focus = { row, col };
    this.changed();
  }

  onKey(event) {
    const cell = event.target.closest("[data-row]");
    if (!cell) return;
    const row = Number(cell.dataset.row);
    const col = Number(cell.dataset.col);
    if (event.key === "Enter" || event.key === " ") {
      event.preventDefault();
      this.paint(row, col);
      return;
    }
    const move = MOVES[event.key];
    if (!move) return;
    event.preventDefault();
    const next = {
      row: Math.max(0, Math.min(this.cells.length - 1, row + move[0])),
      col: Math.max(0, Math.min(this.cells[0].length - 1, col + move[1])),
    };
    this.focus = next;
    this.drawGrid();
  }

  changed() {
    this.text.value = this.cells.map((line) => line.join(" ")).join("\n");
    this.root.querySelector("#design-rows").value = this.cells.length;
    this.root.querySelector("#design-cols").value = this.cells[0].length;
    this.drawGrid();
    this.check();
  }

  fromText() {
    const lines = this.text.value.split("\n").map((line) => line.replace(/\s+/g, "")).filter(Boolean);
    const rectangular = lines.length && lines.every((line) => line.length === lines[0].length);
    const known = lines.every((line) => [...line].every((char) => char in CELL));
    // Too big a grid is not drawn; the server's check says why.
    if (rectangular && known && lines.length <= this.side.max && lines[0].length <= this.side.max) {
      this.cells = lines.map((line) => [...line]);
      this.focus = { row: 0, col: 0 };
      this.drawGrid();
    }
    this.check();
  }

  drawGrid() {
    // Redrawing replaces the cells, so a keyboard user's focus has to be put back.
    const hadFocus = this.gridBox.contains(document.activeElement);
    const wide = this.cells[0].length > 12;
    const rows = this.cells.map((line, row) => {
      const tr = document.createElement("div");
      tr.setAttribute("role", "row");
      tr.className = "design-row";
      line.forEach((kind, col) => {
        const cell = document.createElement("div");
        cell.setAttribute("role", "gridcell");
        cell.className = `dcell kind-${kindClass(kind)}`;
        cell.dataset.row = row;
        cell.dataset.col = col;
        cell.tabIndex = row === this.focus.row && col === this.focus.col ? 0 : -1;
        cell.setAttribute("aria-label", `Row ${row + 1}, column ${col + 1}: ${CELL[kind].word}`);
        cell.textContent = wide ? (kind === "." ? "" : kind) : CELL[kind].emoji;
        tr.append(cell);
      });
      return tr;
    });
    this.gridBox.style.setProperty("--cols", this.cells[0].length);
    this.gridBox.classList.toggle("wide", wide);
    this.gridBox.replaceChildren(...rows);
    if (hadFocus) this.focusedCell().focus();
  }

  focusedCell() {
    return this.gridBox.querySelector(`[data-row="${this.focus.row}"][data-col="${this.focus.col}"]`);
  }

  rewards() {
    const table = {};
    for (const name of REWARDS) {
      const raw = this.root.querySelector(`#design-rewards [name=${name}]`).value;
      table[name] = raw === "" ? null : Number(raw);
    }
    return table;
  }

  design() {
    return {
      name: this.root.querySelector("#design-name").value.trim() || "my grid",
      text: this.text.value,
      rewards: this.rewards(),
      ...this.rules(),
    };
  }

  check() {
    clearTimeout(this.pending);
    this.pending = setTimeout(() => this.validate(), 200);
  }

  async validate() {
    const design = this.design();
    const ticket = (this.ticket = (this.ticket ?? 0) + 1);
    try {
      const tables = await api("/api/maps/compile", design);
      if (ticket !== this.ticket) return;
      this.compiled = tables;
      this.report(true, `✓ Valid ${tables.n_rows} × ${tables.n_cols} grid: the goal can be reached from the start.`);
    } catch (error) {
      if (ticket !== this.ticket) return;
      this.compiled = null;
      this.report(false, `✗ ${error.message}`, error instanceof ApiError ? error.field : null);
    }
  }

  /** The input a refusal's field names: a reward entry or a rule (null for the map text). */
  inputFor(field) {
    if (REWARDS.includes(field)) return this.root.querySelector(`#design-rewards [name=${field}]`);
    if (field in RULES && field !== "danger") return this.root.querySelector(`#design-rules [name=${RULES[field]}]`);
    return null;
  }

  report(ok, message, field = null) {
    this.status.className = `status ${ok ? "ok" : "error"}`;
    for (const node of this.root.querySelectorAll("[aria-invalid]")) node.removeAttribute("aria-invalid");
    for (const node of this.root.querySelectorAll(".field-error")) node.textContent = "";
    const input = ok ? null : this.inputFor(field);
    if (input) {
      // The message goes next to its field once; the status line only points there.
      input.setAttribute("aria-invalid", "true");
      this.root.querySelector(`#err-${input.name}`).textContent = message;
      this.status.textContent = "✗ Not valid yet: one setting needs fixing (marked in red, with the reason beside it).";
    } else {
      this.status.textContent = message;
      if (!ok) this.text.setAttribute("aria-invalid", "true");
    }
    for (const id of ["#design-play", "#design-train", "#design-save"]) this.root.querySelector(id).disabled = !ok;
  }

  async save() {
    try {
      const saved = await api("/api/designs", this.design());
      await this.refreshSaved(saved.id);
      this.report(true, `✓ Saved “${saved.name}”. Load it again any time from the list.`);
    } catch (error) {
      this.report(false, `✗ Not saved: ${error.message}`, error.field);
    }
  }

  async refreshSaved(selected) {
    const { designs } = await api("/api/designs");
    const options = designs.map((design) => new Option(design.name, `${design.id}`));
    this.saved.replaceChildren(...(options.length ? options : [new Option("(none yet)", "")]));
    if (selected !== undefined) this.saved.value = `${selected}`;
  }

  async load(id) {
    if (!id) return;
    const design = await api(`/api/designs/${id}`);
    this.root.querySelector("#design-name").value = design.name;
    this.setRewards(design.rewards);
    this.setRules(design);
    this.text.value = design.text.trimEnd();
    this.fromText();
  }
}

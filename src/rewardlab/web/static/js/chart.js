// Learning curves as hand-drawn SVG: real axes with gridlines and episode ticks, several
// runs overlaid (each a colour and a dash, named in a legend), a band for a run over several
// seeds, a y-range that shows the learning (one terrible first episode is clipped and
// marked, not allowed to squash the rest flat), a hover and keyboard read-out, and the final
// average written at the end of the line.
//
// A run's training return includes its exploration, so it is not what the run learned: on
// two-goals ε = 0 "wins" on it while ε = 0.5 is the one that learned the better route. When
// a run brings its greedy policy's return as it learned (`greedy`), that is drawn beside it
// in the same colour, thinner and beaded with a dot at each measurement.
//
// Why not a charting library: the page ships inside the Python wheel with no network and no
// third-party files in git, and what it needs (clipping with markers, a seed band, a
// read-out in the lab's own number format) is a few hundred lines of SVG.

import { reward as formatReward } from "./format.js";

const NS = "http://www.w3.org/2000/svg";
/** Okabe–Ito colours (safe for colour-blind readers), each run also gets its own dash. */
export const COLOURS = ["#0b5fa5", "#c4470a", "#0a7d5c", "#a0457d", "#8a6100", "#3d8ec9", "#222222", "#6b5bb5"];
const DASHES = ["", "7 4", "2 3", "10 3 2 3", "4 4", "1 2", "12 4", "6 2 2 2"];
/** What the two lines of a run are called, in the key, the legend and the read-out. */
export const TRAINING_WORDS = "training return, exploring";
export const GREEDY_WORDS = "greedy policy, no exploring";

function element(name, attributes = {}, text) {
  const node = document.createElementNS(NS, name);
  for (const [key, val] of Object.entries(attributes)) node.setAttribute(key, val);
  if (text !== undefined) node.textContent = text;
  return node;
}

export function movingAverage(values, window) {
  const out = [];
  let sum = 0;
  values.forEach((val, index) => {
    sum += val;
    if (index >= window) sum -= values[index - window];
    out.push(sum / Math.min(index + 1, window));
  });
  return out;
}

/** The smoothing window for `n` episodes: about 25 points of average across the run. */
export function windowFor(n) {
  return Math.max(1, Math.round(n / 25));
}

export function percentile(values, p) {
  const sorted = [...values].sort((a, b) => a - b);
  if (!sorted.length) return 0;
  const at = (sorted.length - 1) * p;
  const low = Math.floor(at);
  return sorted[low] + (sorted[Math.min(low + 1, sorted.length - 1)] - sorted[low]) * (at - low);
}

/** About `count` round tick values covering [low, high]: 1, 2 or 5 times a power of ten. */
export function niceTicks(low, high, count = 5) {
  if (high <= low) return [low];
  const raw = (high - low) / count;
  const power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw) ?? 10 * power;
  const ticks = [];
  for (let t = Math.ceil(low / step) * step; t <= high + step * 1e-9; t += step) ticks.push(Math.round(t / step) * step);
  return ticks;
}

/** The series' curves: the raw returns (one run) or the seeds' mean and spread (several). */
function prepare(series) {
  return series.map((one) => {
    // A greedy curve with no point (or none at all) is no curve.
    const greedy = one.greedy?.episodes?.length ? one.greedy : null;
    if (one.returns) {
      const window = windowFor(one.returns.length);
      return { ...one, greedy, window, smooth: movingAverage(one.returns, window), n: one.returns.length };
    }
    return { ...one, greedy, smooth: one.mean, n: one.mean.length };
  });
}

/** The greedy measurement in force at episode `index` (0-based): the last one taken by then. */
function greedyAt(greedy, index) {
  let at = -1;
  for (let i = 0; i < greedy.episodes.length && greedy.episodes[i] <= index + 1; i += 1) at = i;
  return at;
}

/** When a greedy measurement was taken: "before any training", "after 1 episode", "after 300 episodes". */
function measuredSaid(trained) {
  return trained === 0 ? "before any training" : `after ${trained} episode${trained === 1 ? "" : "s"}`;
}

/**
 * Draw `series` into `box`. Each entry: {id, label, colour index, returns} for one run, or
 * {id, label, mean, low, high, window} for a run over several seeds; either may add
 * `greedy`: {episodes, returns}, its greedy policy's return after `episodes[i]` episodes of
 * training (POST /api/train's `greedy`), drawn as a second, beaded line. options.selected:
 * the run whose every episode is drawn too; options.zoomed: clip to the learning (default);
 * options.onZoom(zoomed): the "show all" toggle was pressed.
 */
export function drawChart(box, series, options = {}) {
  const { selected = null, zoomed = true, onZoom = null } = options;
  const curves = prepare(series);
  const width = Math.max(280, Math.round(box.clientWidth || 560));
  const phone = width < 480;
  const height = phone ? 240 : 280;
  const pad = { left: phone ? 46 : 56, right: phone ? 58 : 76, top: 14, bottom: 44 };
  const episodes = Math.max(1, ...curves.map((c) => c.n));
  const chosen = curves.find((c) => c.id === selected && c.returns) ?? null;

  // The y-range: everything, or (zoomed) the 5th percentile of every episode up, so that a
  // few terrible early episodes are clipped and marked instead of squashing the rest.
  // A greedy policy that loops early on pays the time limit's worth (−100 a run on the
  // chapter's map): like a terrible episode it is clipped and marked, not a scale setter.
  const every = curves.flatMap((c) => (c.returns ? c.returns : [...c.low, ...c.high]));
  const smooths = curves.flatMap((c) => c.smooth);
  const greedies = curves.flatMap((c) => c.greedy?.returns ?? []);
  const high = Math.max(...every, ...smooths, ...greedies);
  const fullLow = Math.min(...every, ...smooths, ...greedies);
  let low = fullLow;
  if (zoomed) {
    const robust = Math.min(percentile(every, 0.05), percentile(smooths, 0.02));
    low = Math.max(fullLow, robust - 0.08 * (high - robust || 1));
  }
  if (high - low < 1e-9) low = high - 1;
  const span = high - low;
  const top = high + span * 0.04;
  const bottom = low;
  const plotW = width - pad.left - pad.right;
  const plotH = height - pad.top - pad.bottom;
  const x = (index) => pad.left + (episodes === 1 ? plotW / 2 : (index / (episodes - 1)) * plotW);
  // A greedy measurement after e episodes of training sits on episode e (before any: the first).
  const xTrained = (trained) => x(Math.max(0, trained - 1));
  const y = (val) => pad.top + ((top - Math.max(bottom, val)) / (top - bottom)) * plotH;

  const svg = element("svg", {
    width, height, viewBox: `0 0 ${width} ${height}`, class: "curve", role: "img",
    "aria-label": summary(curves),
  });
  // Gridlines and ticks.
  const grid = element("g", { class: "grid" });
  for (const tick of niceTicks(bottom, top, phone ? 4 : 6)) {
    if (tick < bottom - 1e-9 || tick > top + 1e-9) continue;
    grid.append(element("line", { x1: pad.left, x2: width - pad.right, y1: y(tick), y2: y(tick), class: tick === 0 ? "zero" : "gridline" }));
    grid.append(element("text", { x: pad.left - 6, y: y(tick) + 4, "text-anchor": "end", class: "tick" }, formatReward(tick)));
  }
  const xTicks = niceTicks(1, episodes, phone ? 4 : 7).filter((t) => t >= 1 && t <= episodes && Number.isInteger(t));
  if (!xTicks.includes(1)) xTicks.unshift(1);
  for (const tick of xTicks) {
    const at = x(tick - 1);
    grid.append(element("line", { x1: at, x2: at, y1: pad.top, y2: height - pad.bottom, class: "gridline" }));
    grid.append(element("line", { x1: at, x2: at, y1: height - pad.bottom, y2: height - pad.bottom + 5, class: "axisline" }));
    grid.append(element("text", { x: at, y: height - pad.bottom + 18, "text-anchor": "middle", class: "tick" }, `${tick}`));
  }
  grid.append(element("line", { x1: pad.left, x2: pad.left, y1: pad.top, y2: height - pad.bottom, class: "axisline" }));
  grid.append(element("line", { x1: pad.left, x2: width - pad.right, y1: height - pad.bottom, y2: height - pad.bottom, class: "axisline" }));
  grid.append(element("text", { x: pad.left + plotW / 2, y: height - 6, "text-anchor": "middle", class: "axis" }, "episode"));
  grid.append(element("text", { x: 13, y: pad.top + plotH / 2, transform: `rotate(-90 13 ${pad.top + plotH / 2})`, "text-anchor": "middle", class: "axis" }, "return (total reward)"));
  svg.append(grid);

  const line = (values) => values.map((val, index) => `${index ? "L" : "M"}${x(index).toFixed(1)},${y(val).toFixed(1)}`).join("");
  const plot = element("g", { class: "plot" });
  // The chosen run's every episode, thin, under the averages.
  if (chosen) {
    plot.append(element("path", { d: line(chosen.returns), class: "raw", stroke: COLOURS[chosen.colour % COLOURS.length] }));
  }
  for (const curve of curves) {
    const colour = COLOURS[curve.colour % COLOURS.length];
    if (curve.mean) {
      const band = `${line(curve.high)}${curve.low.map((val, index) => `L${x(curve.low.length - 1 - index).toFixed(1)},${y(curve.low[curve.low.length - 1 - index]).toFixed(1)}`).join("")}Z`;
      plot.append(element("path", { d: band, class: "band", fill: colour, "data-series": curve.id }));
    }
    plot.append(element("path", {
      d: line(curve.smooth), class: `smooth${curve.id === selected ? " chosen" : ""}`, stroke: colour,
      "stroke-dasharray": DASHES[curve.colour % DASHES.length], "data-series": curve.id, "data-testid": "curve",
    }));
    // A single episode is a point, which a path does not draw: mark it with a dot.
    if (curve.n === 1) plot.append(element("circle", { cx: x(0), cy: y(curve.smooth[0]), r: 5, class: "dot", fill: colour }));
  }
  // The greedy lines above the training ones: thinner, in the run's colour and dash, a dot
  // at every measurement.
  for (const curve of curves.filter((c) => c.greedy)) {
    const colour = COLOURS[curve.colour % COLOURS.length];
    const { episodes: trained, returns } = curve.greedy;
    const path = returns.map((val, i) => `${i ? "L" : "M"}${xTrained(trained[i]).toFixed(1)},${y(val).toFixed(1)}`).join("");
    const group = element("g", { class: `greedy${curve.id === selected ? " chosen" : ""}`, "data-series": curve.id, "data-testid": "greedy-curve" });
    group.append(element("path", { d: path, class: "greedy-line", stroke: colour, "stroke-dasharray": DASHES[curve.colour % DASHES.length] }));
    returns.forEach((val, i) => {
      group.append(element("circle", {
        cx: xTrained(trained[i]).toFixed(1), cy: y(val).toFixed(1), r: phone ? 2.2 : 2.6, class: "greedy-dot", stroke: colour,
        "data-episodes": trained[i], "data-return": val,
      }));
    });
    plot.append(group);
  }
  svg.append(plot);

  // Episodes below the clipped range: a marker on the bottom edge for each.
  const clipped = [];
  const clippedGreedy = [];
  for (const curve of curves) {
    const colour = COLOURS[curve.colour % COLOURS.length];
    (curve.returns ?? curve.low).forEach((val, index) => {
      if (val < bottom - 1e-9) clipped.push({ at: x(index), val, colour });
    });
    curve.greedy?.returns.forEach((val, i) => {
      if (val < bottom - 1e-9) clippedGreedy.push({ at: xTrained(curve.greedy.episodes[i]), val, colour });
    });
  }
  if (clipped.length || clippedGreedy.length) {
    const marks = element("g", { class: "clipped", "data-testid": "clipped-marks" });
    for (const { at, colour } of [...clipped, ...clippedGreedy]) {
      const cy = height - pad.bottom - 1;
      marks.append(element("path", { d: `M${at - 4},${cy - 7}L${at + 4},${cy - 7}L${at},${cy}Z`, fill: colour }));
    }
    svg.append(marks);
  }

  // The final average at the end of each line (labels pushed apart so none overlaps).
  const ends = [
    ...curves.map((curve) => ({ curve, val: curve.smooth[curve.n - 1], testid: "final-average", kind: "end-label" })),
    ...curves.filter((c) => c.greedy).map((curve) => ({
      curve, val: curve.greedy.returns.at(-1), testid: "greedy-final", kind: "end-label greedy-label",
    })),
  ].map((end) => ({ ...end, at: y(end.val) })).sort((a, b) => a.at - b.at);
  for (let i = 1; i < ends.length; i += 1) ends[i].at = Math.max(ends[i].at, ends[i - 1].at + 13);
  const labels = element("g", { class: "ends" });
  for (const end of ends) {
    labels.append(element("text", {
      x: x(end.curve.n - 1) + 6, y: Math.min(end.at, height - pad.bottom) + 4, class: end.kind,
      fill: COLOURS[end.curve.colour % COLOURS.length], "data-testid": end.testid, "data-series": end.curve.id,
    }, formatReward(end.val)));
  }
  svg.append(labels);

  // The read-out: hover, or focus the chart and use the arrow keys.
  const cursor = element("line", { y1: pad.top, y2: height - pad.bottom, class: "cursor", visibility: "hidden" });
  svg.append(cursor);
  const catcher = element("rect", { x: pad.left, y: pad.top, width: plotW, height: plotH, class: "catcher" });
  svg.append(catcher);

  const wrap = document.createElement("div");
  wrap.className = "chart";
  const readout = document.createElement("p");
  readout.className = "readout-line";
  readout.dataset.testid = "curve-readout";
  readout.setAttribute("aria-live", "polite");
  const hint = "Point at the chart (or focus it and press ← →) to read any episode.";
  readout.textContent = hint;
  const show = (index) => {
    const at = Math.max(0, Math.min(episodes - 1, index));
    cursor.setAttribute("x1", x(at));
    cursor.setAttribute("x2", x(at));
    cursor.setAttribute("visibility", "visible");
    const parts = curves.filter((c) => at < c.n).map((c) => {
      const own = c.returns && c.id === selected ? formatReward(c.returns[at]) : null;
      const average = formatReward(c.smooth[at]);
      if (!c.greedy) return `${c.label}: ${own ? `return ${own}, ` : ""}average ${average}`;
      const g = greedyAt(c.greedy, at);
      const greedy = g < 0 ? "" : `; ${GREEDY_WORDS} ${formatReward(c.greedy.returns[g])} ${measuredSaid(c.greedy.episodes[g])}`;
      return `${c.label}: ${TRAINING_WORDS}${own ? ` ${own} this episode` : ""}, average ${average}${greedy}`;
    });
    readout.textContent = `Episode ${at + 1} · ${parts.join(" · ")}`;
    wrap.dataset.episode = at + 1;
  };
  const fromPointer = (event) => {
    const rect = svg.getBoundingClientRect();
    const px = ((event.clientX - rect.left) / rect.width) * width;
    return Math.round(((px - pad.left) / plotW) * (episodes - 1));
  };
  catcher.addEventListener("pointermove", (event) => show(fromPointer(event)));
  catcher.addEventListener("pointerleave", () => {
    cursor.setAttribute("visibility", "hidden");
    readout.textContent = hint;
  });
  const holder = document.createElement("div");
  holder.className = "chart-svg";
  holder.tabIndex = 0;
  holder.setAttribute("role", "group");
  holder.setAttribute("aria-label", "Learning curves: press the left and right arrow keys to read the episodes");
  holder.addEventListener("keydown", (event) => {
    const step = { ArrowRight: 1, ArrowLeft: -1, PageUp: 10, PageDown: -10 }[event.key];
    if (step === undefined && event.key !== "Home" && event.key !== "End") return;
    event.preventDefault();
    const now = Number(wrap.dataset.episode ?? 0) - 1;
    if (event.key === "Home") show(0);
    else if (event.key === "End") show(episodes - 1);
    else show((now < 0 ? 0 : now) + step);
  });
  holder.append(svg);
  wrap.append(holder);
  if (curves.some((c) => c.greedy)) wrap.append(key());
  wrap.append(readout);
  if (clipped.length || clippedGreedy.length || !zoomed) {
    const note = document.createElement("p");
    note.className = "clip-note";
    const lowest = (marks) => formatReward(Math.min(...marks.map((c) => c.val)));
    const button = document.createElement("button");
    button.type = "button";
    button.className = "small";
    button.dataset.testid = "curve-zoom";
    if (zoomed) {
      const below = [
        ...(clipped.length ? [`${clipped.length} ${clipped.length === 1 ? "episode" : "episodes"} (lowest ${lowest(clipped)})`] : []),
        ...(clippedGreedy.length ? [`${clippedGreedy.length} greedy ${clippedGreedy.length === 1 ? "measurement" : "measurements"} (lowest ${lowest(clippedGreedy)})`] : []),
      ];
      const are = clipped.length + clippedGreedy.length === 1 ? "is" : "are";
      note.append(`▼ ${below.join(" and ")} ${are} below ${formatReward(Math.round(bottom))}, drawn on the bottom edge so the learning stays readable. `);
      button.textContent = "Show every episode";
    } else {
      note.append("Showing every episode: the worst ones set the scale. ");
      button.textContent = "Zoom to the learning";
    }
    button.addEventListener("click", () => onZoom?.(!zoomed));
    note.append(button);
    wrap.append(note);
  }
  box.replaceChildren(wrap);
  return wrap;
}

/** Which line is which: a thick one for the training return, a beaded one for the greedy policy. */
function key() {
  const list = document.createElement("ul");
  list.className = "chart-key";
  list.dataset.testid = "curve-key";
  list.setAttribute("aria-label", "How to read the lines");
  const sample = (greedy) => {
    const svg = element("svg", { width: 34, height: 12, viewBox: "0 0 34 12", "aria-hidden": "true", class: "key-sample" });
    if (greedy) {
      svg.append(element("path", { d: "M2,6L32,6", class: "greedy-line" }));
      for (const cx of [4, 17, 30]) svg.append(element("circle", { cx, cy: 6, r: 2.6, class: "greedy-dot" }));
    } else {
      svg.append(element("path", { d: "M2,6L32,6", class: "smooth" }));
    }
    return svg;
  };
  for (const [greedy, words, how] of [
    [false, TRAINING_WORDS, "each episode's return while it learned, averaged"],
    [true, GREEDY_WORDS, "what its best-known moves earn, measured as it learned"],
  ]) {
    const item = document.createElement("li");
    const name = document.createElement("strong");
    name.textContent = words;
    const said = document.createElement("span");
    said.append(name, `: ${how}`);
    item.append(sample(greedy), said);
    list.append(item);
  }
  return list;
}

function summary(curves) {
  return curves.map((c) => {
    const first = c.smooth[Math.min(c.window ?? 1, c.n) - 1];
    const last = c.smooth[c.n - 1];
    const greedy = c.greedy
      ? `; its ${GREEDY_WORDS} went from ${formatReward(c.greedy.returns[0])} to ${formatReward(c.greedy.returns.at(-1))}`
      : "";
    return `${c.label}: over ${c.n} episodes the average return went from ${formatReward(first)} to ${formatReward(last)}${greedy}`;
  }).join("; ");
}

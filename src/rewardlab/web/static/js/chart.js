// A learning curve as inline SVG: every episode's return, and a moving average on top.

const NS = "http://www.w3.org/2000/svg";

function element(name, attributes, text) {
  const node = document.createElementNS(NS, name);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
  if (text !== undefined) node.textContent = text;
  return node;
}

export function movingAverage(values, window) {
  const out = [];
  let sum = 0;
  values.forEach((value, index) => {
    sum += value;
    if (index >= window) sum -= values[index - window];
    out.push(sum / Math.min(index + 1, window));
  });
  return out;
}

export function drawCurve(box, returns) {
  const width = 560;
  const height = 260;
  const pad = { left: 52, right: 12, top: 14, bottom: 40 };
  const window = Math.max(1, Math.round(returns.length / 25));
  const smooth = movingAverage(returns, window);
  const low = Math.min(...returns, 0);
  const high = Math.max(...returns, 0);
  const span = high - low || 1;
  const x = (index) => pad.left + (index / Math.max(1, returns.length - 1)) * (width - pad.left - pad.right);
  const y = (value) => pad.top + ((high - value) / span) * (height - pad.top - pad.bottom);
  const first = smooth[Math.min(window, smooth.length) - 1];
  const last = smooth[smooth.length - 1];
  const svg = element("svg", {
    viewBox: `0 0 ${width} ${height}`, role: "img", class: "curve",
    "aria-label": `Learning curve over ${returns.length} episodes: the average return went from ${first.toFixed(1)} to ${last.toFixed(1)}.`,
  });
  svg.append(element("line", { x1: pad.left, x2: width - pad.right, y1: y(0), y2: y(0), class: "zero" }));
  for (const value of [low, high]) {
    svg.append(element("text", { x: pad.left - 6, y: y(value) + 4, "text-anchor": "end", class: "tick" }, value.toFixed(0)));
  }
  // A "0" tick only where it does not collide with the low or high one.
  if (Math.min(y(0) - y(high), y(low) - y(0)) > 16) {
    svg.append(element("text", { x: pad.left - 6, y: y(0) + 4, "text-anchor": "end", class: "tick" }, "0"));
  }
  const path = (values) => values.map((value, index) => `${index ? "L" : "M"}${x(index).toFixed(1)},${y(value).toFixed(1)}`).join("");
  svg.append(element("path", { d: path(returns), class: "raw" }));
  svg.append(element("path", { d: path(smooth), class: "smooth" }));
  // A single episode is a point, which a path does not draw: mark it with a dot.
  if (returns.length === 1) {
    svg.append(element("circle", { cx: x(0), cy: y(returns[0]), r: 5, class: "dot" }));
  }
  svg.append(element("text", { x: (width + pad.left) / 2, y: height - 8, "text-anchor": "middle", class: "axis" }, `episode (1 to ${returns.length})`));
  svg.append(element("text", { x: 14, y: height / 2, transform: `rotate(-90 14 ${height / 2})`, "text-anchor": "middle", class: "axis" }, "return"));
  const legend = document.createElement("p");
  legend.className = "legend";
  legend.innerHTML = `<span class="key raw">thin line</span>: each episode · <span class="key smooth">thick line</span>: average of ${window}`;
  box.replaceChildren(svg, legend);
}

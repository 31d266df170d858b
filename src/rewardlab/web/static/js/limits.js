// The lab's limits, as GET /api/meta serves them, put on the page's inputs and range labels.
// The HTML names which limit each input or label shows (data-limit, data-range,
// data-maxlength) but holds no number itself, so the page and the server cannot disagree.

/** A bound as a short range for a label: "min–max", or "min to below max" when max is excluded. */
export function rangeText(bound) {
  if (bound.max_exclusive) return `${bound.min} to below ${bound.max}`;
  if (bound.min_exclusive) return `above ${bound.min}, up to ${bound.max}`;
  return `${bound.min}–${bound.max}`;
}

/** Give every marked input its min, max or maxlength, and every marked label its range. */
export function applyLimits(root, limits) {
  for (const input of root.querySelectorAll("[data-limit]")) {
    const bound = limits.fields[input.dataset.limit];
    // An HTML max is inclusive: an excluded top is left to the server, which names it.
    input.min = `${bound.min}`;
    input.max = `${bound.max}`;
  }
  for (const label of root.querySelectorAll("[data-range]")) {
    label.textContent = rangeText(limits.fields[label.dataset.range]);
  }
  for (const input of root.querySelectorAll("[data-maxlength]")) {
    input.maxLength = limits.constants[input.dataset.maxlength];
  }
}

// Every glyph of a grid view (icons, values, arrows) and the cell it belongs to: each must lie
// inside its cell and meet no other glyph there. Cells do not overlap, so glyphs inside their
// own cells can only meet each other inside one cell.
(box) => {
  const cells = new Map();
  for (const cell of box.querySelectorAll(".cell")) cells.set(cell.dataset.state, cell.getBoundingClientRect());
  const glyphs = [];
  for (const node of box.querySelectorAll(".cell .icon, .cell .value")) {
    glyphs.push({ state: node.closest(".cell").dataset.state, kind: node.className, r: node.getBoundingClientRect() });
  }
  for (const node of box.querySelectorAll(".gv-arrow")) {
    glyphs.push({ state: node.dataset.state, kind: `arrow ${node.dataset.move}`, r: node.getBoundingClientRect() });
  }
  const problems = [];
  const inside = (a, b) => a.left >= b.left - 0.5 && a.right <= b.right + 0.5
    && a.top >= b.top - 0.5 && a.bottom <= b.bottom + 0.5;
  const overlap = (a, b) => Math.min(a.right, b.right) - Math.max(a.left, b.left) > 0.5
    && Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 0.5;
  const byState = new Map();
  for (const g of glyphs) {
    if (!inside(g.r, cells.get(g.state))) problems.push(`${g.kind} leaves cell ${g.state}`);
    if (!byState.has(g.state)) byState.set(g.state, []);
    byState.get(g.state).push(g);
  }
  for (const [state, list] of byState) {
    for (let i = 0; i < list.length; i += 1) {
      for (let j = i + 1; j < list.length; j += 1) {
        if (overlap(list[i].r, list[j].r)) problems.push(`${list[i].kind} meets ${list[j].kind} in cell ${state}`);
      }
    }
  }
  return {
    glyphs: glyphs.length,
    arrows: glyphs.filter((g) => g.kind.startsWith("arrow")).length,
    problems: problems.slice(0, 10),
  };
}

// What the sections share: the best return a learner has played by hand on each map.

const manual = new Map();
export const events = new EventTarget();

/** Remember a finished manual episode's return (only the best one per map counts). */
export function recordManual(mapName, total) {
  const best = manual.get(mapName);
  if (best === undefined || total > best) manual.set(mapName, total);
  events.dispatchEvent(new CustomEvent("manual", { detail: { mapName, total } }));
}

export function manualBest(mapName) {
  return manual.get(mapName);
}

// Wires the page's sections together once the DOM is ready.

import { api } from "./api.js";
import { Designer } from "./designer.js";
import { showExamples } from "./examples.js";
import { applyLimits } from "./limits.js";
import { Quiz } from "./quiz.js";
import { Simulator } from "./simulator.js";
import { Trainer } from "./trainer.js";

async function start() {
  // The lab's limits, learners, words and marks, read once: the page restates none of them.
  const [meta, { maps }] = await Promise.all([api("/api/meta"), api("/api/maps")]);
  applyLimits(document, meta.limits);
  const simulator = new Simulator(document.querySelector("#simulator"), meta);
  const trainer = new Trainer(document.querySelector("#trainer"), meta);
  for (const picker of [simulator.picker, trainer.picker]) {
    for (const map of maps) picker.append(new Option(`${map.name} (${map.n_rows} × ${map.n_cols})`, map.name));
  }
  const designer = new Designer(document.querySelector("#designer"), {
    play: (tables) => {
      simulator.use(tables, true);
      document.querySelector("#s8-9").scrollIntoView();
      simulator.gridBox.focus();
    },
    train: (designSource) => {
      trainer.useDesign(designSource);
      document.querySelector("#trainer").scrollIntoView();
    },
  }, meta.limits);
  await Promise.all([
    simulator.loadBuiltin("chapter"),
    new Quiz(document.querySelector("#quiz-form")).load(),
    designer.start(),
    showExamples(),
  ]);
  document.body.dataset.ready = "yes";
}

start().catch((error) => {
  const banner = document.createElement("p");
  banner.className = "banner";
  banner.setAttribute("role", "alert");
  banner.textContent = `The lab could not start: ${error.message}`;
  document.body.prepend(banner);
});

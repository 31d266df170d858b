// 8.10–8.13 and Activity 3: the chapter's code next to what Python really printed.

import { api } from "./api.js";

function block(title, text, className) {
  const figure = document.createElement("figure");
  figure.className = className;
  const caption = document.createElement("figcaption");
  caption.textContent = title;
  const pre = document.createElement("pre");
  pre.tabIndex = 0;
  const code = document.createElement("code");
  code.textContent = text;
  pre.append(code);
  figure.append(caption, pre);
  return figure;
}

export async function showExamples() {
  const { examples } = await api("/api/examples");
  for (const example of examples) {
    const box = document.querySelector(`[data-example="${example.id}"]`);
    if (!box) continue;
    const seed = example.seed === null ? "" : ` (seed ${example.seed})`;
    const parts = [
      block("Python", example.code, "code"),
      block(`Real output${seed}`, example.output, "output"),
    ];
    if (example.note) {
      const note = document.createElement("p");
      note.className = "note";
      note.textContent = `The chapter says “${example.chapter_output.trim()}”. ${example.note}`;
      parts.push(note);
    }
    if (example.follow_up) parts.push(block("What the lab adds", example.follow_up, "output"));
    box.replaceChildren(...parts);
  }
}

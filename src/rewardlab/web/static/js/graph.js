// The interactive reward graph: one labelled bar per action, up for rewards, down for penalties.

import { reward as signed } from "./format.js";

export class RewardGraph {
  constructor(box) {
    this.box = box;
    this.clear();
  }

  clear() {
    this.largest = 1;
    this.box.replaceChildren();
    const empty = document.createElement("p");
    empty.className = "graph-empty";
    empty.textContent = "No moves yet: each move adds a bar here.";
    this.box.append(empty);
  }

  /** Add the bar of move number `index` (1-based): `reward` for `what` (e.g. "right"). */
  add(index, reward, what) {
    this.box.querySelector(".graph-empty")?.remove();
    this.largest = Math.max(this.largest, Math.abs(reward));
    const bar = document.createElement("div");
    bar.className = `bar ${reward > 0 ? "positive" : reward < 0 ? "negative" : "zero"}`;
    bar.setAttribute("data-testid", "reward-bar");
    bar.setAttribute("role", "listitem");
    bar.dataset.reward = reward;
    bar.setAttribute("aria-label", `Move ${index}, ${what}: reward ${signed(reward)}`);
    const column = document.createElement("span");
    column.className = "column";
    const value = document.createElement("span");
    value.className = "bar-value";
    value.textContent = signed(reward);
    const label = document.createElement("span");
    label.className = "bar-label";
    label.textContent = `${index}`;
    bar.append(value, column, label);
    this.box.append(bar);
    this.rescale();
    // Scroll the graph's own box to the newest bar; scrolling the page would move it on phones.
    this.box.scrollLeft = this.box.scrollWidth;
  }

  rescale() {
    for (const bar of this.box.querySelectorAll(".bar")) {
      const size = Math.abs(Number(bar.dataset.reward)) / this.largest;
      bar.style.setProperty("--size", size.toFixed(3));
    }
  }
}

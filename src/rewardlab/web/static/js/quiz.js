// 8.17: the quiz. Questions come without answers, their options in an order the server picks
// per visit; answers are option ids, which the server grades and stores.

import { api } from "./api.js";

/** A mark as the quiz prints it: signed, with a true minus sign as in the chapter, and 0 bare. */
function mark(value) {
  const rounded = Math.round(value * 1000) / 1000;
  if (rounded === 0) return "0";
  return rounded > 0 ? `+${rounded}` : `−${-rounded}`;
}

/** What a blind guess scores on average, for each number of options the questions offer. */
function guessing(questions, marks) {
  const counts = [...new Set(questions.map((question) => question.options.length))].sort((a, b) => a - b);
  const parts = counts.map((n) => {
    // One chance in n of the right mark, else the wrong one.
    const value = marks.wrong + (marks.right - marks.wrong) / n;
    const outcome = value > 0 ? "pays" : value < 0 ? "costs" : "breaks even";
    return `${mark(value)} among ${n} options (one chance in ${n} of ${mark(marks.right)}, `
      + `otherwise ${mark(marks.wrong)}), so guessing ${outcome}`;
  });
  return `On average a blind guess scores ${parts.join("; ")}.`;
}

export class Quiz {
  constructor(form) {
    this.form = form;
    this.list = form.querySelector("#quiz-questions");
    this.score = form.querySelector("[data-testid=quiz-score]");
    this.summary = form.querySelector("#quiz-summary");
    this.attempts = document.querySelector("#quiz-attempts");
    form.addEventListener("submit", (event) => {
      event.preventDefault();
      this.submit();
    });
    // Clearing unticks the answers but keeps the learner's name (a form reset would wipe it).
    form.querySelector("#quiz-clear").addEventListener("click", () => {
      for (const input of this.list.querySelectorAll("input:checked")) input.checked = false;
      for (const item of this.list.querySelectorAll(".feedback")) item.replaceChildren();
      for (const item of this.list.children) item.className = "question";
      this.score.textContent = "0";
      this.summary.textContent = "";
    });
  }

  async load() {
    const { questions, marks } = await api("/api/quiz");
    this.questions = questions;
    this.marks = marks;
    // The rules above the questions quote the same marks, and what they make a guess worth.
    const section = this.form.closest("section");
    for (const node of section.querySelectorAll("[data-mark]")) node.textContent = mark(marks[node.dataset.mark]);
    section.querySelector("#quiz-guessing").textContent = guessing(questions, marks);
    this.list.replaceChildren(...questions.map((question) => this.render(question)));
    await this.showAttempts();
  }

  render(question) {
    const item = document.createElement("li");
    item.className = "question";
    item.dataset.testid = "quiz-question";
    item.dataset.id = question.id;
    const fieldset = document.createElement("fieldset");
    const legend = document.createElement("legend");
    legend.textContent = question.text;
    fieldset.append(legend);
    // Each option answers by its id: the server grades ids, never places, since the order
    // of the options changes from visit to visit.
    for (const option of question.options) {
      const label = document.createElement("label");
      const input = document.createElement("input");
      input.type = "radio";
      input.name = question.id;
      input.value = option.id;
      label.append(input, ` ${option.text}`);
      fieldset.append(label);
    }
    const feedback = document.createElement("p");
    feedback.className = "feedback";
    feedback.setAttribute("aria-live", "polite");
    item.append(fieldset, feedback);
    return item;
  }

  async submit() {
    const answers = {};
    for (const question of this.questions) {
      const chosen = this.form.querySelector(`input[name="${question.id}"]:checked`);
      answers[question.id] = chosen ? chosen.value : null;
    }
    const name = this.form.querySelector("#quiz-name").value.trim();
    if (Object.values(answers).every((answer) => answer === null)) {
      this.score.textContent = "0";
      this.summary.textContent = " Nothing answered yet, so nothing was saved: choose an answer for at least one question, then submit.";
      return;
    }
    try {
      const result = await api("/api/quiz/grade", { answers, name });
      this.score.textContent = `${result.score}`;
      const { right, wrong, blank } = this.marks;
      this.summary.textContent = ` out of ${result.max_score}: ${result.correct} right (${mark(result.correct * right)}), `
        + `${result.wrong} wrong (${mark(result.wrong * wrong)}), ${result.blank} blank (${mark(result.blank * blank)}).`;
      for (const item of result.feedback) this.showFeedback(item);
      await this.showAttempts();
    } catch (error) {
      this.summary.textContent = ` ${error.message}`;
    }
  }

  showFeedback(item) {
    const node = this.list.querySelector(`[data-id="${item.id}"]`);
    node.className = `question ${item.verdict}`;
    const { right, wrong, blank } = this.marks;
    const verdict = {
      correct: `✓ Right (${mark(right)}).`,
      wrong: `✗ Wrong (${mark(wrong)}).`,
      blank: `○ Left blank (${mark(blank)}).`,
    }[item.verdict];
    const strong = document.createElement("strong");
    strong.textContent = verdict;
    const question = this.questions.find((each) => each.id === item.id);
    const place = 1 + question.options.findIndex((option) => option.id === item.answer);
    const answer = item.verdict === "correct" ? "" : ` The answer is option ${place}, “${item.answer_text}”.`;
    node.querySelector(".feedback").replaceChildren(strong, `${answer} ${item.explanation}`);
  }

  async showAttempts() {
    const { attempts } = await api("/api/quiz/attempts");
    this.attempts.replaceChildren(...attempts.map((attempt) => {
      const li = document.createElement("li");
      const when = new Date(attempt.created_at).toLocaleString();
      li.textContent = `${attempt.name || "anonymous"}: ${attempt.score} (${when})`;
      return li;
    }));
    if (!attempts.length) this.attempts.append(Object.assign(document.createElement("li"), { textContent: "No attempts yet." }));
  }
}

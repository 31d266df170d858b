// 8.17: the quiz. Questions come without answers; the server grades and stores each attempt.

import { api } from "./api.js";

/** A mark as the quiz prints it: signed, with a true minus sign as in the chapter, and 0 bare. */
function mark(value) {
  const rounded = Math.round(value * 1000) / 1000;
  if (rounded === 0) return "0";
  return rounded > 0 ? `+${rounded}` : `−${-rounded}`;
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
    // The rules above the questions quote the same marks.
    for (const node of this.form.closest("section").querySelectorAll("[data-mark]")) node.textContent = mark(marks[node.dataset.mark]);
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
    question.options.forEach((option, index) => {
      const label = document.createElement("label");
      const input = document.createElement("input");
      input.type = "radio";
      input.name = question.id;
      input.value = `${index}`;
      label.append(input, ` ${option}`);
      fieldset.append(label);
    });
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
      answers[question.id] = chosen ? Number(chosen.value) : null;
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
    const answer = item.verdict === "correct" ? "" : ` The answer is “${item.answer_text}”.`;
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

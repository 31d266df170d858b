// Classroom mode: a bar at the top of the page to join the class with a name, and to hand
// in the mini project ("Robot Path Learner"). Outside classroom mode it shows nothing.

import { api, ApiError } from "./api.js";
import { reward as formatReward } from "./format.js";

function element(tag, props = {}, ...children) {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children);
  return node;
}

function addStyleSheet() {
  const link = element("link", { rel: "stylesheet", href: "/static/css/classroom.css" });
  document.head.append(link);
}

function joinForm(bar, meta) {
  const input = element("input", {
    id: "class-name", name: "name", required: true, maxLength: meta.limits.constants.name_length, autocomplete: "nickname",
  });
  const message = element("p", { className: "class-message", role: "alert" });
  const form = element(
    "form",
    { className: "class-join" },
    element("label", { htmlFor: "class-name" }, "Your name "),
    input,
    " ",
    element("button", { type: "submit" }, "Join the class"),
    message,
  );
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    message.textContent = "";
    try {
      await api("/api/class/join", { name: input.value });
      location.reload();
    } catch (error) {
      message.textContent = error.message;
    }
  });
  bar.replaceChildren(element("p", { className: "class-hello" }, "This lab is a class: join with your name so your quiz and designs are yours."), form);
}

function signedIn(bar, student, meta) {
  const leave = element("button", { type: "button" }, "Leave");
  leave.addEventListener("click", async () => {
    await fetch("/api/class/leave", { method: "POST" });
    location.reload();
  });
  const learner = element("select", { id: "class-algo", name: "algo" },
    ...meta.algorithms.map((algo) => new Option(algo.label || algo.name, algo.name)));
  const bound = meta.limits.fields.episodes;
  const episodes = element("input", { id: "class-episodes", name: "episodes", type: "number", min: bound.min, max: bound.max, value: 500 });
  const result = element("p", { className: "class-result", role: "status", ariaLive: "polite" });
  result.dataset.testid = "class-result";
  const submit = element(
    "form",
    { className: "class-submit" },
    element("strong", {}, "Mini project, Robot Path Learner: "),
    element("label", { htmlFor: "class-algo" }, "learner "),
    learner,
    " ",
    element("label", { htmlFor: "class-episodes" }, "episodes "),
    episodes,
    " ",
    element("button", { type: "submit" }, "Train and hand in my robot"),
    result,
  );
  submit.addEventListener("submit", async (event) => {
    event.preventDefault();
    result.textContent = "Training your robot on the class map…";
    try {
      const sent = await api("/api/class/submit", { algo: learner.value, episodes: Number(episodes.value) });
      // The store's label of how the walk ended: a small goal is said, and is no success.
      const where = { small_goal: "at the small goal", danger: "in danger", time_limit: "at the time limit" };
      const goal = sent.reached_goal
        ? "reached the goal"
        : `did not reach the goal (its walk ended ${where[sent.ending] ?? "elsewhere"})`;
      const best = sent.optimal ? "the best possible route" : "not yet the best route";
      result.textContent = `Handed in: on ${sent.map} your robot ${goal} in ${sent.steps} steps with return ${formatReward(sent.total_return)} (${best}).`;
    } catch (error) {
      result.textContent = error.message;
    }
  });
  const hello = element("p", { className: "class-hello" }, "You are ", element("strong", {}, student.name), " in this class. ", leave);
  hello.querySelector("strong").dataset.testid = "class-student";
  bar.replaceChildren(hello, submit);
}

async function start() {
  let student;
  try {
    student = await api("/api/class/me");
  } catch (error) {
    if (!(error instanceof ApiError) || error.status !== 401) return; // not a class: nothing to show
  }
  const meta = await api("/api/meta");
  addStyleSheet();
  const bar = element("aside", { className: "class-bar", ariaLabel: "Classroom" });
  bar.dataset.testid = "class-bar";
  // After the skip link, which stays the first thing a keyboard reaches.
  const skip = document.querySelector("body > .skip");
  if (skip) skip.after(bar);
  else document.body.prepend(bar);
  if (student) signedIn(bar, student, meta);
  else joinForm(bar, meta);
}

start();

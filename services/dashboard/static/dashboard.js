// The dashboard page: one EventSource on /events. A `snapshot` (sent first, and again after every reconnect)
// rebuilds the page; `workers`, `worker-gone`, `frame` and `progress` events update it in place.
"use strict";

const workersEl = document.getElementById("workers");
const runsEl = document.getElementById("runs");
const sentencesEl = document.querySelector("#sentences tbody");
const connectionEl = document.getElementById("connection");
const runs = new Map();  // run name -> {points, element, chart}

function fmt(value, digits) {
  return value === null || value === undefined ? "-" : Number(value).toFixed(digits);
}

function element(tag, attributes, text) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes || {})) node.setAttribute(key, value);
  if (text !== undefined) node.textContent = text;
  return node;
}

function workerElement(worker) {
  let node = workersEl.querySelector(`[data-worker="${CSS.escape(worker.worker)}"]`);
  if (!node) {
    node = element("div", {class: "worker", "data-worker": worker.worker, "data-steps": "0"});
    node.append(element("div", {class: "task"}, worker.task), element("div", {class: "name"}, worker.worker));
    const figures = element("dl");
    for (const [key, label] of [["steps", "env-steps"], ["rate", "steps/s"], ["episodes", "episodes"],
                                ["return", "last return"], ["metric", "metric"]]) {
      figures.append(element("dt", {}, label), element("dd", {"data-field": key}, "-"));
    }
    node.append(figures, element("img", {alt: `frame of ${worker.worker}`, hidden: ""}),
                element("p", {class: "no-frame", hidden: ""}, "no frame for this env"));
    workersEl.querySelector(".empty")?.remove();
    workersEl.append(node);
  }
  return node;
}

function updateWorker(worker) {
  const node = workerElement(worker);
  node.dataset.steps = String(worker.steps);
  const set = (key, text) => { node.querySelector(`[data-field="${key}"]`).textContent = text; };
  set("steps", worker.steps.toLocaleString());
  set("rate", fmt(worker.steps_per_second, 0));
  set("episodes", worker.episodes.toLocaleString());
  set("return", fmt(worker.last_return, 2));
  set("metric", fmt(worker.metric, 4));
  if (worker.frame !== 0) showFrame(worker.worker, worker.frame);
}

function showFrame(worker, version) {
  const node = workersEl.querySelector(`[data-worker="${CSS.escape(worker)}"]`);
  if (!node) return;
  const img = node.querySelector("img");
  if (node.dataset.frame === String(version)) return;  // already shown
  node.querySelector(".no-frame").hidden = version >= 0;
  if (version < 0) {  // the worker's env draws no picture
    img.hidden = true;
    node.dataset.frame = String(version);
    return;
  }
  if (img.dataset.loading === "1") return;  // one request at a time: a slow network skips frames
  img.dataset.loading = "1";
  img.onload = img.onerror = () => { img.dataset.loading = "0"; img.hidden = !img.naturalWidth; };
  img.src = `/frames/${encodeURIComponent(worker)}?v=${version}`;
  node.dataset.frame = String(version);
}

function removeWorker(worker) {
  workersEl.querySelector(`[data-worker="${CSS.escape(worker)}"]`)?.remove();
  if (!workersEl.children.length) workersEl.append(element("p", {class: "empty"}, "no worker is up"));
}

function traces(points) {
  const steps = points.map(p => p.steps);
  const result = [{x: steps, y: points.map(p => p.physical_return), name: "physical return", mode: "lines+markers"}];
  if (points.some(p => p.semantic_reward !== null)) {  // runs on the physical reward have none
    result.push({x: steps, y: points.map(p => p.semantic_reward), name: "semantic reward / step", yaxis: "y2",
                 mode: "lines+markers"});
  }
  return result;
}

function drawRun(run) {
  let entry = runs.get(run.run);
  if (!entry) {
    const node = element("div", {class: "run", "data-run": run.run});
    node.append(element("div", {class: "title"}, `${run.task} · ${run.reward} · ${run.run}`),
                element("div", {class: "chart"}));
    runsEl.querySelector(".empty")?.remove();
    runsEl.append(node);
    entry = {element: node, points: []};
    runs.set(run.run, entry);
  }
  entry.points = run.points.slice();
  entry.element.dataset.points = String(entry.points.length);
  const layout = {
    // automargin: each axis title goes beyond its tick labels, however wide they are (they overlapped at 55 px)
    margin: {l: 10, r: 10, t: 10, b: 10}, legend: {orientation: "h", y: -0.3},
    xaxis: {title: {text: "timesteps"}, range: [0, Math.max(run.total_steps, 1)], automargin: true},
    yaxis: {title: {text: "return", standoff: 8}, automargin: true},
    yaxis2: {overlaying: "y", side: "right", title: {text: "cosine", standoff: 8}, automargin: true, tickformat: ".3f"},
  };
  Plotly.react(entry.element.querySelector(".chart"), traces(entry.points), layout,
               {displayModeBar: false, responsive: true});
  if (run.samples && run.samples.length) showSentences(run.run, run.samples);
}

function progress(event) {
  const entry = runs.get(event.run);
  const points = entry && !event.restarted ? [...entry.points, event.point] : [event.point];
  drawRun({...event, points});
}

function showSentences(run, samples) {
  sentencesEl.replaceChildren(...samples.map(sample => {
    const row = element("tr");
    row.append(element("td", {}, run), element("td", {}, sample.sentence),
               element("td", {class: "number"}, fmt(sample.semantic_reward, 3)),
               element("td", {class: "number"}, fmt(sample.physical_reward, 3)));
    return row;
  }));
}

function snapshot(state) {
  workersEl.replaceChildren();
  runsEl.replaceChildren();
  runs.clear();
  if (!state.workers.length) workersEl.append(element("p", {class: "empty"}, "no worker is up"));
  if (!state.runs.length) runsEl.append(element("p", {class: "empty"}, "no trainer has published progress yet"));
  state.workers.forEach(updateWorker);
  state.runs.forEach(drawRun);
}

function connect() {
  const source = new EventSource("/events");
  const on = (name, handler) => source.addEventListener(name, e => handler(JSON.parse(e.data)));
  source.onopen = () => { connectionEl.dataset.state = "live"; connectionEl.textContent = "live"; };
  source.onerror = () => { connectionEl.dataset.state = "lost"; connectionEl.textContent = "reconnecting..."; };
  on("snapshot", snapshot);
  on("workers", data => data.workers.forEach(updateWorker));
  on("worker-gone", data => removeWorker(data.worker));
  on("frame", data => showFrame(data.worker, data.version));
  on("progress", progress);
}

connect();

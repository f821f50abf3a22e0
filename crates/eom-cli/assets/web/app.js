// The page of `eom serve`: edit a model, derive it (every method the server lists), simulate
// it with sliders, watch it move. Talks only to the server that served it.
"use strict";

const $ = (id) => document.getElementById(id);
const client = (crypto.randomUUID ? crypto.randomUUID() : String(Math.random()).slice(2)).slice(0, 64);
const state = { models: [], name: "", derived: null, controls: {}, maxT: 30, selected: null };

async function post(path, body) {
  const response = await fetch(path, {
    method: "POST",
    headers: { "Content-Type": "application/json", "X-Eom-Client": client },
    body: JSON.stringify(body),
  });
  try {
    return await response.json();
  } catch (e) {
    return { ok: false, error: `the server answered ${response.status}` };
  }
}

// One job of a kind at a time; while one runs, only the latest request waits.
function serial(fn) {
  let running = false;
  let queued = null;
  const go = async (args) => {
    running = true;
    try {
      await fn(args);
    } finally {
      running = false;
      if (queued) {
        const next = queued.args;
        queued = null;
        go(next);
      }
    }
  };
  return (args) => (running ? (queued = { args }) : go(args));
}

function debounce(fn, ms) {
  let timer = null;
  return (...args) => {
    clearTimeout(timer);
    timer = setTimeout(() => fn(...args), ms);
  };
}

function status(text) {
  $("status").textContent = text;
}

// ---- the editor: line numbers, and each diagnostic at its line ----

const text = $("text");

function lines() {
  return text.value.split("\n").length;
}

function drawGutter(errorLines) {
  const gutter = $("gutter");
  const n = lines();
  const html = [];
  for (let i = 1; i <= n; i++) {
    const cls = errorLines.has(i) ? ' class="error"' : "";
    html.push(`<div data-line="${i}"${cls}>${i}</div>`);
  }
  gutter.innerHTML = html.join("");
  gutter.scrollTop = text.scrollTop;
}

let diagnostics = [];

function lineHeight() {
  return parseFloat(getComputedStyle(text).lineHeight) || 20;
}

function drawLens() {
  const lens = $("lens");
  lens.textContent = "";
  const lh = lineHeight();
  const top = parseFloat(getComputedStyle(text).paddingTop) || 0;
  for (const d of diagnostics) {
    const band = document.createElement("div");
    band.dataset.line = d.line;
    band.style.top = `${top + (d.line - 1) * lh - text.scrollTop}px`;
    const message = document.createElement("span");
    message.textContent = `${d.line}:${d.column}: ${d.message}`;
    band.appendChild(message);
    lens.appendChild(band);
  }
}

function showDiagnostics(list, error) {
  diagnostics = list || [];
  const box = $("diagnostics");
  box.textContent = "";
  if (error && !diagnostics.length) {
    const p = document.createElement("p");
    p.className = "note";
    p.textContent = error;
    box.appendChild(p);
  }
  for (const d of diagnostics) {
    const pre = document.createElement("pre");
    pre.className = "diagnostic";
    pre.dataset.line = d.line;
    pre.textContent = d.rendered;
    pre.title = "Go to the line";
    pre.addEventListener("click", () => goToLine(d.line, d.column));
    box.appendChild(pre);
  }
  drawGutter(new Set(diagnostics.map((d) => d.line)));
  drawLens();
}

function goToLine(line, column) {
  const rows = text.value.split("\n");
  let at = 0;
  for (let i = 0; i < line - 1 && i < rows.length; i++) at += rows[i].length + 1;
  at += Math.max(0, (column || 1) - 1);
  text.focus();
  text.setSelectionRange(at, at);
  text.scrollTop = Math.max(0, (line - 3) * lineHeight());
}

text.addEventListener("scroll", () => {
  $("gutter").scrollTop = text.scrollTop;
  drawLens();
});

// ---- the derivation: one tab per method, mathematics by KaTeX ----

function typeset(root) {
  for (const el of root.querySelectorAll(".math")) {
    const tex = el.textContent;
    try {
      katex.render(tex, el, { displayMode: el.classList.contains("display"), throwOnError: false });
    } catch (e) {
      el.textContent = tex;
    }
  }
}

function selectTab(id) {
  state.selected = id;
  for (const b of $("tabs").querySelectorAll("button")) {
    b.setAttribute("aria-selected", String(b.dataset.method === id));
  }
  for (const p of $("panels").children) p.hidden = p.dataset.method !== id;
}

function showDerivation(answer) {
  const tabs = $("tabs");
  const panels = $("panels");
  tabs.textContent = "";
  panels.textContent = "";
  for (const m of answer.methods) {
    const b = document.createElement("button");
    b.setAttribute("role", "tab");
    b.dataset.method = m.id;
    b.id = `tab-${m.id}`;
    b.textContent = m.label;
    b.addEventListener("click", () => selectTab(m.id));
    tabs.appendChild(b);
    const p = document.createElement("div");
    p.setAttribute("role", "tabpanel");
    p.dataset.method = m.id;
    p.id = `panel-${m.id}`;
    if (m.html) {
      p.innerHTML = m.html;
      typeset(p);
    } else {
      p.className = "error";
      p.textContent = `${m.label}: ${m.error}`;
    }
    panels.appendChild(p);
  }
  const keep = answer.methods.some((m) => m.id === state.selected);
  selectTab(keep ? state.selected : answer.methods[0].id);
  const verdict = $("verdict");
  verdict.textContent = answer.verdicts.map((v) => v.text).join(" ");
  verdict.className = answer.verdicts.every((v) => v.equal) ? "ok" : "differ";
  $("derivation-section").classList.remove("stale");
}

// ---- the simulation: sliders for parameters, inputs, initial values, time ----

function range(value) {
  if (value > 0) return [0, 3 * value, value / 100];
  if (value < 0) return [3 * value, 0, -value / 100];
  return [-1, 1, 0.01];
}

function addSlider(group, key, label, unit, value, [min, max, step], title) {
  const id = `slider-${group}-${key}`;
  const l = document.createElement("label");
  l.htmlFor = id;
  l.textContent = unit ? `${label} [${unit}]` : label;
  if (title) l.title = title;
  const input = document.createElement("input");
  Object.assign(input, { type: "range", id, min, max, step, value });
  input.dataset.group = group;
  input.dataset.name = key;
  const out = document.createElement("output");
  out.htmlFor = id;
  out.id = `${id}-value`;
  const show = () => (out.textContent = Number(input.value).toPrecision(4).replace(/\.?0+$/, ""));
  show();
  input.addEventListener("input", () => {
    show();
    state.controls[`${group}:${key}`] = Number(input.value);
    simulateSoon();
  });
  $("controls").append(l, input, out);
}

function buildControls(answer) {
  const controls = $("controls");
  const previous = state.controls;
  state.controls = {};
  controls.textContent = "";
  const keep = (group, name, value) => {
    const k = `${group}:${name}`;
    const v = k in previous ? previous[k] : value;
    state.controls[k] = v;
    return v;
  };
  const heading = (t) => {
    const h = document.createElement("h4");
    h.textContent = t;
    controls.appendChild(h);
  };
  heading("Parameters");
  for (const p of answer.parameters) {
    const r = range(p.value);
    const v = keep("parameters", p.name, p.value);
    addSlider("parameters", p.name, p.name, p.unit, v, [Math.min(r[0], v), Math.max(r[1], v), r[2]], p.description);
  }
  if (answer.inputs.length) heading("Inputs (constant from t = 0)");
  for (const u of answer.inputs) {
    const v = keep("inputs", u.name, 0);
    addSlider("inputs", u.name, u.name, u.unit, v, [-2, 2, 0.01], u.description);
  }
  heading("Initial values");
  for (const c of answer.coordinates) {
    const v = keep("initial", c.name, c.unit === "rad" ? 0.1 : 0);
    addSlider("initial", c.name, `${c.name}(0)`, c.unit, v, [-1, 1, 0.01], c.description);
  }
  heading("Time");
  const t = keep("time", "t_end", 2);
  addSlider("time", "t_end", "t_end", "s", t, [0.5, Math.min(10, state.maxT), 0.1], "Simulated time");
}

function request() {
  const r = { name: state.name, text: text.value, parameters: {}, inputs: {}, initial: {}, t_end: 2 };
  const other = $("compare").value;
  if (other !== "") {
    const m = state.models[Number(other)];
    r.compare = { name: m.name, text: m.text };
  }
  for (const [k, v] of Object.entries(state.controls)) {
    const [group, name] = k.split(":");
    if (group === "time") r.t_end = v;
    else r[group][name] = v;
  }
  return r;
}

let animationUrl = null;

const simulate = serial(async () => {
  status("simulating…");
  const answer = await post("/api/simulate", request());
  const error = $("run-error");
  if (!answer.ok) {
    error.hidden = false;
    error.textContent = answer.error;
    status("the simulation failed");
    return;
  }
  error.hidden = true;
  $("plot").innerHTML = answer.plot;
  if (animationUrl) URL.revokeObjectURL(animationUrl);
  animationUrl = URL.createObjectURL(new Blob([answer.animation], { type: "image/svg+xml" }));
  $("animation").src = animationUrl;
  $("animation").alt = `Animation of the simulated motion: ${answer.models.join(" and ")}`;
  $("run-section").classList.remove("stale");
  status(`simulated in ${answer.elapsed_ms} ms`);
  document.body.dataset.simulations = String(Number(document.body.dataset.simulations || 0) + 1);
});
const simulateSoon = debounce(() => simulate(null), 150);

const derive = serial(async () => {
  status("deriving…");
  const answer = await post("/api/derive", { name: state.name, text: text.value });
  if (!answer.ok) {
    showDiagnostics(answer.diagnostics, answer.error);
    $("derivation-section").classList.add("stale");
    $("run-section").classList.add("stale");
    status(answer.error);
    document.body.dataset.derivations = String(Number(document.body.dataset.derivations || 0) + 1);
    return;
  }
  showDiagnostics([], null);
  showDerivation(answer);
  const shape = JSON.stringify([answer.parameters.map((p) => p.name), answer.inputs.map((u) => u.name), answer.coordinates.map((c) => c.name)]);
  if (shape !== state.shape) {
    state.shape = shape;
    buildControls(answer);
  }
  status(`derived in ${answer.elapsed_ms} ms`);
  document.body.dataset.derivations = String(Number(document.body.dataset.derivations || 0) + 1);
  simulate(null);
});
const deriveSoon = debounce(() => derive(null), 350);

text.addEventListener("input", () => {
  drawGutter(new Set());
  diagnostics = [];
  drawLens();
  deriveSoon();
});

function openModel(i) {
  const m = state.models[i];
  state.name = m.name;
  state.shape = null;
  state.controls = {};
  $("model-name").textContent = m.name;
  text.value = m.text;
  text.scrollTop = 0;
  showDiagnostics([], null);
  derive(null);
}

async function start() {
  const response = await fetch("/api/models");
  const answer = await response.json();
  state.models = answer.models;
  state.maxT = answer.max_t_end;
  const select = $("model");
  answer.models.forEach((m, i) => select.add(new Option(m.name, String(i))));
  select.addEventListener("change", () => openModel(Number(select.value)));
  const compare = $("compare");
  answer.models.forEach((m, i) => compare.add(new Option(m.name, String(i))));
  compare.addEventListener("change", () => simulate(null));
  openModel(0);
}

start().catch((e) => status(`cannot start: ${e}`));

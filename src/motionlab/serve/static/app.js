// motionlab playground: a hand-written ES module over the JSON API (no libraries).
//
// World coordinates are drawn with y up: every point (x, y) goes to SVG (x, -y).
// The world is kept as a world-file mapping (DESIGN.md section 6) and every
// edit re-plans through POST /api/plan; the page draws what the API returns.

const SVG = "http://www.w3.org/2000/svg";
const TAU = 2 * Math.PI;
const EVENT_COLOURS = { hit: "#d62728", leave: "#2ca02c", m_line: "#9467bd", switch: "#ff7f0e", closest: "#17becf" };
const CRITICAL_MARKS = { minimum: "#2ca02c", saddle: "#ff7f0e", maximum: "#d62728" };
const COMPONENT_COLOURS = ["#cfe8cf", "#cfdcf5", "#f7e3c4", "#e7d4f0", "#d4f0ee", "#f5d0d6", "#e9efc9", "#e0e0e0"];
const WALL_COLOURS = ["#4c566a", "#7a5c3e", "#5e3c6e", "#3e6e5c", "#6e3e3e", "#3e4e6e"];
const FIELD_STOPS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];

const state = {
  world: null,        // the world on screen (may be invalid while editing)
  name: "world",
  specs: [],
  planner: "bug2",
  options: {},
  result: null,       // last valid plan result
  selected: null,     // index of the selected obstacle
  compare: new Set(),
  view: "plan",
  s: 0,               // animation position along the path (length units)
  playing: false,
  field: null,
  cspace: null,
  q: null,            // configuration shown in the C-space view
  elbow: 1,           // +1: elbow up (q2 > 0), -1: elbow down
  torusPlaying: false,
};

const $ = (id) => document.getElementById(id);

// ------------------------------------------------------------------ API

async function api(path, body) {
  const init = body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  };
  const response = await fetch(path, init);
  const data = await response.json();
  if (!response.ok) throw new Error(data.error || `HTTP ${response.status}`);
  return data;
}

function showError(message) {
  const box = $("error");
  box.textContent = message;
  box.hidden = false;
}

function clearError() {
  $("error").hidden = true;
  $("error").textContent = "";
}

// ------------------------------------------------------------------ SVG helpers

function el(name, attrs = {}, parent = null) {
  const node = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (parent) parent.appendChild(node);
  return node;
}

// Numbers to d decimals; JSON's non-finite numbers arrive as the strings "inf", "nan".
const fmt = (v, d = 4) => (typeof v === "number" && Number.isFinite(v) ? v.toFixed(d) : String(v));
const num = (v) => (v === "inf" ? Infinity : v === "-inf" ? -Infinity : Number(v));

function worldBounds(world) {
  const b = world.boundary;
  if (b && b.circle) {
    const [cx, cy] = b.circle.center || [0, 0];
    const r = b.circle.radius;
    return [cx - r, cy - r, cx + r, cy + r];
  }
  if (b && b.box) return [b.box.min[0], b.box.min[1], b.box.max[0], b.box.max[1]];
  const pts = [];
  if (b && b.polygon) pts.push(...b.polygon);
  for (const o of world.obstacles || []) {
    if (o.circle) {
      const [x, y] = o.circle.center;
      const r = o.circle.radius;
      pts.push([x - r, y - r], [x + r, y + r]);
    } else pts.push(...ring(o));
  }
  if (world.start) pts.push(world.start);
  if (world.goal) pts.push(world.goal);
  if (world.arm) {
    const reach = world.arm.links.reduce((a, b) => a + b, 0);
    const [bx, by] = world.arm.base;
    pts.push([bx - reach, by - reach], [bx + reach, by + reach]);
  }
  if (!pts.length) return [-10, -10, 10, 10];
  const xs = pts.map((p) => p[0]);
  const ys = pts.map((p) => p[1]);
  const pad = 0.08 * Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 1);
  return [Math.min(...xs) - pad, Math.min(...ys) - pad, Math.max(...xs) + pad, Math.max(...ys) + pad];
}

function setViewBox(svg, bounds) {
  const [x0, y0, x1, y1] = bounds;
  const pad = 0.03 * Math.max(x1 - x0, y1 - y0);
  svg.setAttribute("viewBox", `${x0 - pad} ${-y1 - pad} ${x1 - x0 + 2 * pad} ${y1 - y0 + 2 * pad}`);
  svg.setAttribute("preserveAspectRatio", "xMidYMid meet");
  return Math.max(x1 - x0, y1 - y0);
}

function ring(obstacle) {
  const p = obstacle.polygon;
  return Array.isArray(p) ? p : p.shell;
}

function polyD(points) {
  return points.map((p, k) => `${k ? "L" : "M"}${p[0]} ${-p[1]}`).join(" ") + " Z";
}

// The exact path: SVG line and arc commands from the result's pieces, else its polyline.
function pathD(result) {
  if (result.pieces && result.pieces.length) {
    let d = "";
    for (const piece of result.pieces) {
      if (piece.kind === "segment") {
        d += `M${piece.start[0]} ${-piece.start[1]} L${piece.end[0]} ${-piece.end[1]} `;
        continue;
      }
      const [cx, cy] = piece.center;
      const r = piece.radius;
      // Arcs of a full turn or more are drawn as halves (SVG needs distinct ends).
      const parts = Math.max(1, Math.ceil(Math.abs(piece.sweep) / Math.PI - 1e-9));
      let a = piece.start_angle;
      d += `M${cx + r * Math.cos(a)} ${-(cy + r * Math.sin(a))} `;
      for (let k = 0; k < parts; k++) {
        const b = a + piece.sweep / parts;
        const large = Math.abs(b - a) > Math.PI ? 1 : 0;
        // y is flipped, so a counter-clockwise arc in the world is sweep-flag 0 in SVG.
        const sweep = piece.sweep > 0 ? 0 : 1;
        d += `A${r} ${r} 0 ${large} ${sweep} ${cx + r * Math.cos(b)} ${-(cy + r * Math.sin(b))} `;
        a = b;
      }
    }
    return d;
  }
  return result.path.map((p, k) => `${k ? "L" : "M"}${p[0]} ${-p[1]}`).join(" ");
}

// The point at distance s along a result: exact on pieces, else on the polyline.
function pointAt(result, s) {
  if (result.pieces && result.pieces.length) {
    let left = s;
    for (const piece of result.pieces) {
      const len = piece.kind === "segment"
        ? Math.hypot(piece.end[0] - piece.start[0], piece.end[1] - piece.start[1])
        : Math.abs(piece.sweep) * piece.radius;
      if (left <= len || piece === result.pieces[result.pieces.length - 1]) {
        const t = len > 0 ? Math.min(1, Math.max(0, left / len)) : 0;
        if (piece.kind === "segment") {
          return [piece.start[0] + t * (piece.end[0] - piece.start[0]), piece.start[1] + t * (piece.end[1] - piece.start[1])];
        }
        const a = piece.start_angle + t * piece.sweep;
        return [piece.center[0] + piece.radius * Math.cos(a), piece.center[1] + piece.radius * Math.sin(a)];
      }
      left -= len;
    }
  }
  const path = result.path;
  let left = s;
  for (let k = 1; k < path.length; k++) {
    const len = Math.hypot(path[k][0] - path[k - 1][0], path[k][1] - path[k - 1][1]);
    if (left <= len) {
      const t = len > 0 ? left / len : 0;
      return [path[k - 1][0] + t * (path[k][0] - path[k - 1][0]), path[k - 1][1] + t * (path[k][1] - path[k - 1][1])];
    }
    left -= len;
  }
  return path[path.length - 1];
}

function drawBoundary(svg, world) {
  const b = world.boundary;
  if (!b) return;
  const attrs = { fill: "none", stroke: "#1d2330", "stroke-width": "0.6%", "vector-effect": "non-scaling-stroke" };
  if (b.circle) {
    const [cx, cy] = b.circle.center || [0, 0];
    el("circle", { ...attrs, cx, cy: -cy, r: b.circle.radius, "data-testid": "boundary" }, svg);
  } else if (b.box) {
    const [x0, y0] = b.box.min;
    const [x1, y1] = b.box.max;
    el("rect", { ...attrs, x: x0, y: -y1, width: x1 - x0, height: y1 - y0, "data-testid": "boundary" }, svg);
  } else if (b.polygon) {
    el("path", { ...attrs, d: polyD(b.polygon), "data-testid": "boundary" }, svg);
  }
}

function drawObstacles(svg, world, size, editable) {
  (world.obstacles || []).forEach((o, i) => {
    const selected = editable && state.selected === i;
    const attrs = {
      class: "obstacle", fill: selected ? "#8fa3c7" : "#9aa3b2", stroke: selected ? "#2f6fd6" : "#4c566a",
      "stroke-width": 2, "vector-effect": "non-scaling-stroke", "data-testid": `obstacle-${i}`,
    };
    if (editable) Object.assign(attrs, { "data-drag": "obstacle", "data-index": i });
    if (o.circle) {
      const [x, y] = o.circle.center;
      el("circle", { ...attrs, cx: x, cy: -y, r: o.circle.radius }, svg);
    } else {
      const p = o.polygon;
      let d = polyD(ring(o));
      if (!Array.isArray(p)) for (const hole of p.holes || []) d += " " + polyD(hole);
      el("path", { ...attrs, d, "fill-rule": "evenodd" }, svg);
    }
    if (!editable) return;
    const h = 0.008 * size;
    const handle = { class: "handle", fill: "#fff", stroke: "#2f6fd6", "stroke-width": 1.5, "vector-effect": "non-scaling-stroke" };
    if (o.circle) {
      const [x, y] = o.circle.center;
      el("circle", { ...handle, cx: x + o.circle.radius, cy: -y, r: h, "data-drag": "radius", "data-index": i, "data-testid": `radius-${i}` }, svg);
    } else {
      ring(o).forEach((v, k) => el("circle", {
        ...handle, cx: v[0], cy: -v[1], r: h, "data-drag": "vertex", "data-index": i, "data-vertex": k, "data-testid": `vertex-${i}-${k}`,
      }, svg));
    }
  });
}

function drawPoint(svg, p, colour, testid, size, drag) {
  if (!p) return;
  const attrs = { cx: p[0], cy: -p[1], r: 0.014 * size, fill: colour, stroke: "#fff", "stroke-width": 1.5, "vector-effect": "non-scaling-stroke", "data-testid": testid, class: "handle" };
  if (drag) attrs["data-drag"] = testid;
  el("circle", attrs, svg);
}

// ------------------------------------------------------------------ plan view

function drawPlan() {
  const svg = $("world");
  svg.replaceChildren();
  const world = state.world;
  if (!world) return;
  const size = setViewBox(svg, worldBounds(world));
  drawBoundary(svg, world);
  drawObstacles(svg, world, size, true);
  const result = state.result;
  if (result) {
    if (world.start && world.goal && result.planner.startsWith("bug2")) {
      el("line", { x1: world.start[0], y1: -world.start[1], x2: world.goal[0], y2: -world.goal[1], stroke: "#9467bd", "stroke-dasharray": "6 4", "stroke-width": 1, "vector-effect": "non-scaling-stroke", "data-testid": "m-line" }, svg);
    }
    el("path", { d: pathD(result), fill: "none", stroke: "#2f6fd6", "stroke-width": 2.5, "vector-effect": "non-scaling-stroke", "data-testid": "path", "stroke-linejoin": "round" }, svg);
    result.events.forEach((e, j) => {
      const mark = el("circle", { cx: e.point[0], cy: -e.point[1], r: 0.011 * size, fill: EVENT_COLOURS[e.kind] || "#000", stroke: "#fff", "stroke-width": 1, "vector-effect": "non-scaling-stroke", "data-testid": `event-${j}`, "data-kind": e.kind }, svg);
      el("title", {}, mark).textContent = `${e.kind} at s = ${fmt(e.s)}`;
    });
    const current = Number($("event-slider").value);
    const e = result.events[current];
    if (e) el("circle", { cx: e.point[0], cy: -e.point[1], r: 0.022 * size, fill: "none", stroke: EVENT_COLOURS[e.kind] || "#000", "stroke-width": 2, "vector-effect": "non-scaling-stroke", "data-testid": "event-current" }, svg);
    const robot = pointAt(result, state.s);
    el("circle", { cx: robot[0], cy: -robot[1], r: 0.014 * size, fill: "#ffb000", stroke: "#1d2330", "stroke-width": 1, "vector-effect": "non-scaling-stroke", "data-testid": "robot" }, svg);
  }
  drawPoint(svg, world.start, "#2ca02c", "start", size, true);
  drawPoint(svg, world.goal, "#d62728", "goal", size, true);
}

function showResult() {
  const r = state.result;
  $("status").textContent = r ? r.status : "–";
  $("length").textContent = r ? fmt(num(r.length), 6) : "–";
  $("steps").textContent = r ? String(r.steps) : "–";
  $("time").textContent = r ? `${(r.elapsed_s * 1000).toFixed(1)} ms` : "–";
  const slider = $("event-slider");
  const n = r ? r.events.length : 0;
  slider.max = String(Math.max(0, n - 1));
  if (Number(slider.value) > n - 1) slider.value = "0";
  slider.disabled = n === 0;
  showEvent();
}

function showEvent() {
  const r = state.result;
  const label = $("event-label");
  if (!r || !r.events.length) {
    label.textContent = "no events";
    return;
  }
  const j = Number($("event-slider").value);
  const e = r.events[j];
  const obstacle = e.obstacle === null || e.obstacle === undefined ? "" : e.obstacle === -1 ? ", boundary" : `, obstacle ${e.obstacle}`;
  label.textContent = `${j + 1}/${r.events.length}: ${e.kind} at (${fmt(e.point[0], 3)}, ${fmt(e.point[1], 3)})${obstacle}, s = ${fmt(e.s, 3)}${e.note ? ` (${e.note})` : ""}`;
}

function optionValue(option, text) {
  if (text === "") return undefined;
  // Words such as "inf" or "auto" go as text: the server reads them as the CLI does.
  if (option.type === "choice") return text;
  const n = Number(text);
  return Number.isFinite(n) ? n : text;
}

function buildOptions() {
  const spec = state.specs.find((s) => s.name === state.planner);
  const box = $("options");
  box.replaceChildren();
  $("planner-summary").textContent = spec ? `${spec.summary} (${spec.reference}; budget: ${spec.budget_unit})` : "";
  if (!spec) return;
  for (const option of spec.options) {
    const label = document.createElement("label");
    label.title = option.help || "";
    label.append(option.name);
    let input;
    // A select for a choice; a text field for a number (which may also take words
    // such as kappa's "auto", listed in its placeholder).
    if (option.type === "choice") {
      input = document.createElement("select");
      for (const c of option.choices) {
        const o = document.createElement("option");
        o.value = String(c);
        o.textContent = String(c);
        input.appendChild(o);
      }
      input.value = String(state.options[option.name] ?? option.default);
    } else {
      input = document.createElement("input");
      input.type = option.type === "int" ? "number" : "text";
      if (option.type === "int" && option.min !== undefined) input.min = String(option.min);
      const words = (option.choices || []).join(" | ");
      const fallback = option.default === null || option.default === undefined ? "world/default" : String(option.default);
      input.placeholder = words ? `${fallback} (or ${words})` : fallback;
      input.value = state.options[option.name] ?? "";
    }
    input.dataset.testid = `option-${option.name}`;
    input.addEventListener("change", () => {
      const v = optionValue(option, input.value);
      if (v === undefined) delete state.options[option.name];
      else state.options[option.name] = v;
      schedulePlan(0);
    });
    label.appendChild(input);
    box.appendChild(label);
  }
}

let planSeq = 0;
let planTimer = null;

function schedulePlan(delay = 60) {
  clearTimeout(planTimer);
  planTimer = setTimeout(plan, delay);
}

// One plan request in flight at a time: edits made meanwhile are planned, as one
// request for the latest world, when it returns (a slow planner never queues a
// backlog of stale requests on the server while dragging).
let planBusy = false;
let planAgain = false;

async function plan() {
  if (planBusy) {
    planAgain = true;
    return;
  }
  planBusy = true;
  try {
    await planOnce();
  } finally {
    planBusy = false;
    if (planAgain) {
      planAgain = false;
      plan();
    }
  }
}

async function planOnce() {
  const seq = ++planSeq;
  const world = structuredClone(state.world);
  if (!world.start || !world.goal) {
    state.result = null;
    showResult();
    drawPlan();
    showError("this world has no start and goal to plan between (an arm world: see the C-space view)");
    return;
  }
  try {
    const result = await api("/api/plan", { world, planner: state.planner, options: state.options });
    if (seq !== planSeq) return;
    state.result = result;
    state.s = Math.min(state.s, Number(result.length) || 0);
    clearError();
    showResult();
    if (!dragging) compare();
  } catch (err) {
    if (seq !== planSeq) return;
    showError(err.message);  // the last valid result stays on screen
  }
  drawPlan();
}

// ------------------------------------------------------------------ comparison

function buildCompareChoices() {
  const box = $("compare-choices");
  box.replaceChildren();
  for (const spec of state.specs) {
    const label = document.createElement("label");
    const input = document.createElement("input");
    input.type = "checkbox";
    input.value = spec.name;
    input.dataset.testid = `compare-${spec.name}`;
    input.checked = state.compare.has(spec.name);
    input.addEventListener("change", () => {
      if (input.checked) state.compare.add(spec.name);
      else state.compare.delete(spec.name);
      for (const other of box.querySelectorAll("input")) other.disabled = !other.checked && state.compare.size >= 4;
      compare();
    });
    label.append(input, ` ${spec.name}`);
    box.appendChild(label);
  }
}

let compareSeq = 0;

async function compare() {
  const seq = ++compareSeq;
  const body = $("compare").querySelector("tbody");
  const names = [...state.compare];
  if (!names.length || !state.world.start || !state.world.goal) {
    body.replaceChildren();
    return;
  }
  const world = structuredClone(state.world);
  const run = (planner) => api("/api/plan", { world, planner, options: {} }).then((r) => r, (err) => ({ planner, error: err.message }));
  const [optimum, ...results] = await Promise.all([run("shortest"), ...names.map(run)]);
  if (seq !== compareSeq) return;
  const best = optimum.status === "reached" ? Number(optimum.length) : NaN;
  body.replaceChildren();
  for (const r of results) {
    const row = document.createElement("tr");
    row.dataset.testid = `compare-row-${r.planner}`;
    const cells = r.error
      ? [r.planner, r.error, "", "", "", ""]
      : [r.planner, r.status, fmt(num(r.length), 3), Number.isFinite(best) && r.status === "reached" ? fmt(Number(r.length) / best, 3) : "–", String(r.steps), (r.elapsed_s * 1000).toFixed(1)];
    for (const c of cells) {
      const td = document.createElement("td");
      td.textContent = c;
      row.appendChild(td);
    }
    body.appendChild(row);
  }
}

// ------------------------------------------------------------------ editing

let dragging = null;

function svgPoint(svg, event) {
  const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(svg.getScreenCTM().inverse());
  return [p.x, -p.y];
}

function setupEditing() {
  const svg = $("world");
  svg.addEventListener("pointerdown", (event) => {
    const target = event.target.closest("[data-drag]");
    if (!target) {
      state.selected = null;
      $("delete").disabled = true;
      drawPlan();
      return;
    }
    const kind = target.dataset.drag;
    const index = target.dataset.index === undefined ? null : Number(target.dataset.index);
    if (index !== null) {
      state.selected = index;
      $("delete").disabled = false;
    }
    dragging = { kind, index, vertex: Number(target.dataset.vertex), last: svgPoint(svg, event) };
    svg.setPointerCapture(event.pointerId);
    event.preventDefault();
    drawPlan();
  });
  svg.addEventListener("pointermove", (event) => {
    if (!dragging) return;
    const p = svgPoint(svg, event);
    const dx = p[0] - dragging.last[0];
    const dy = p[1] - dragging.last[1];
    dragging.last = p;
    const w = state.world;
    const o = dragging.index === null ? null : w.obstacles[dragging.index];
    if (dragging.kind === "start" || dragging.kind === "goal") w[dragging.kind] = p;
    else if (dragging.kind === "radius") o.circle.radius = Math.max(1e-3, Math.hypot(p[0] - o.circle.center[0], p[1] - o.circle.center[1]));
    else if (dragging.kind === "vertex") ring(o)[dragging.vertex] = p;
    else if (o.circle) o.circle.center = [o.circle.center[0] + dx, o.circle.center[1] + dy];
    else {
      const move = (pts) => pts.forEach((v) => { v[0] += dx; v[1] += dy; });
      move(ring(o));
      if (!Array.isArray(o.polygon)) (o.polygon.holes || []).forEach(move);
    }
    drawPlan();
    schedulePlan();
  });
  const release = () => {
    if (!dragging) return;
    dragging = null;
    schedulePlan(0);
  };
  svg.addEventListener("pointerup", release);
  svg.addEventListener("pointercancel", release);
  $("add-circle").addEventListener("click", () => {
    const [x0, y0, x1, y1] = worldBounds(state.world);
    const size = Math.max(x1 - x0, y1 - y0);
    state.world.obstacles = state.world.obstacles || [];
    state.world.obstacles.push({ circle: { center: [(x0 + x1) / 2, (y0 + y1) / 2], radius: 0.06 * size } });
    state.selected = state.world.obstacles.length - 1;
    $("delete").disabled = false;
    drawPlan();
    schedulePlan(0);
  });
  $("add-polygon").addEventListener("click", () => {
    const [x0, y0, x1, y1] = worldBounds(state.world);
    const s = 0.06 * Math.max(x1 - x0, y1 - y0);
    const cx = (x0 + x1) / 2;
    const cy = y0 + 0.25 * (y1 - y0);
    state.world.obstacles = state.world.obstacles || [];
    state.world.obstacles.push({ polygon: [[cx - s, cy - s], [cx + s, cy - s], [cx, cy + s]] });
    state.selected = state.world.obstacles.length - 1;
    $("delete").disabled = false;
    drawPlan();
    schedulePlan(0);
  });
  const remove = () => {
    if (state.selected === null) return;
    state.world.obstacles.splice(state.selected, 1);
    state.selected = null;
    $("delete").disabled = true;
    drawPlan();
    schedulePlan(0);
  };
  $("delete").addEventListener("click", remove);
  document.addEventListener("keydown", (event) => {
    if ((event.key === "Delete" || event.key === "Backspace") && event.target === document.body) remove();
  });
}

// ------------------------------------------------------------------ animation

function setS(s) {
  const r = state.result;
  if (!r) return;
  const length = Number(r.length) || 0;
  state.s = Math.max(0, Math.min(length, s));
  $("anim-slider").value = String(length > 0 ? Math.round((1000 * state.s) / length) : 0);
  drawPlan();
}

function setupAnimation() {
  $("event-slider").addEventListener("input", () => {
    const r = state.result;
    showEvent();
    if (r && r.events.length) setS(r.events[Number($("event-slider").value)].s);
  });
  $("anim-slider").addEventListener("input", () => {
    const r = state.result;
    if (r) setS((Number($("anim-slider").value) / 1000) * (Number(r.length) || 0));
  });
  let last = null;
  const tick = (time) => {
    if (!state.playing || !state.result) return;
    const length = Number(state.result.length) || 0;
    if (last !== null) setS(state.s + ((time - last) / 4000) * length);
    last = time;
    if (state.s >= length) {
      state.playing = false;
      $("play").textContent = "▶ play";
      return;
    }
    requestAnimationFrame(tick);
  };
  $("play").addEventListener("click", () => {
    state.playing = !state.playing;
    $("play").textContent = state.playing ? "❚❚ pause" : "▶ play";
    if (state.playing) {
      if (state.result && state.s >= Number(state.result.length)) state.s = 0;
      last = null;
      requestAnimationFrame(tick);
    }
  });
}

// ------------------------------------------------------------------ fields view

function fieldColour(t) {
  const x = Math.max(0, Math.min(1, t)) * (FIELD_STOPS.length - 1);
  const k = Math.min(FIELD_STOPS.length - 2, Math.floor(x));
  const f = x - k;
  return FIELD_STOPS[k].map((c, i) => Math.round(c + f * (FIELD_STOPS[k + 1][i] - c)));
}

// Equal-count level sets: each band holds the same number of grid values.
function levelImage(values, n, bands = 18) {
  const finite = values.filter((v) => v !== null).sort((a, b) => a - b);
  const levels = [];
  for (let k = 1; k < bands; k++) levels.push(finite[Math.floor((k * finite.length) / bands)]);
  const canvas = document.createElement("canvas");
  canvas.width = n;
  canvas.height = n;
  const ctx = canvas.getContext("2d");
  const image = ctx.createImageData(n, n);
  for (let iy = 0; iy < n; iy++) {
    for (let ix = 0; ix < n; ix++) {
      const v = values[iy * n + ix];
      const at = 4 * ((n - 1 - iy) * n + ix);
      if (v === null) {
        image.data.set([255, 255, 255, 0], at);
        continue;
      }
      let band = 0;
      while (band < levels.length && v > levels[band]) band++;
      image.data.set([...fieldColour(band / (bands - 1)), 255], at);
    }
  }
  ctx.putImageData(image, 0, 0);
  return canvas.toDataURL();
}

let fieldSeq = 0;
let fieldTimer = null;

function scheduleField(delay = 120) {
  clearTimeout(fieldTimer);
  fieldTimer = setTimeout(loadField, delay);
}

async function loadField() {
  const seq = ++fieldSeq;
  const kind = $("field-kind").value;
  const params = kind === "navigation" ? { kappa: Number($("kappa").value) } : {};
  $("kappa-row").hidden = kind !== "navigation";
  $("field-status").textContent = "computing…";
  drawField();
  const body = { world: state.world, kind, params, resolution: 120, arrows: 18 };
  try {
    // The grid and the descent first, then the (slower) critical-point search.
    const grid = await api("/api/field", { ...body, critical: false });
    if (seq !== fieldSeq) return;
    state.field = grid;
    clearError();
    drawField();
    $("field-status").textContent = "searching critical points…";
    const data = await api("/api/field", body);
    if (seq !== fieldSeq) return;
    state.field = data;
    const counts = {};
    for (const c of data.critical_points) counts[c.kind] = (counts[c.kind] || 0) + 1;
    const descent = data.descent ? `; descent: ${data.descent.status}, length ${fmt(num(data.descent.length), 3)}` : "";
    $("field-status").textContent = `${data.critical_points.length} critical points (${Object.entries(counts).map(([k, n]) => `${n} ${k}`).join(", ")})${descent}`;
    const list = $("critical");
    list.replaceChildren();
    for (const c of data.critical_points) {
      const li = document.createElement("li");
      li.textContent = `${c.kind} (${fmt(c.point[0], 3)}, ${fmt(c.point[1], 3)}) value ${Number(c.value).toPrecision(4)}`;
      list.appendChild(li);
    }
  } catch (err) {
    if (seq !== fieldSeq) return;
    $("field-status").textContent = "";
    showError(err.message);
  }
  drawField();
}

function drawField() {
  const svg = $("field");
  svg.replaceChildren();
  const data = state.field;
  const world = state.world;
  const b = worldBounds(world);
  // One box order everywhere: [xmin, ymin, xmax, ymax], as worldBounds.
  const [x0, y0, x1, y1] = data ? data.region : b;
  const size = setViewBox(svg, [x0, y0, x1, y1]);
  if (data) {
    el("image", { href: levelImage(data.values, data.resolution), x: x0, y: -y1, width: x1 - x0, height: y1 - y0, preserveAspectRatio: "none", "data-testid": "field-image" }, svg);
  }
  drawBoundary(svg, world);
  drawObstacles(svg, world, size, false);
  if (data) {
    const len = 0.025 * size;
    // vector-effect is not inherited: it is set on every line.
    const g = el("g", { stroke: "#ffffff", opacity: 0.8, "data-testid": "gradient" }, svg);
    data.gradient.points.forEach((p, k) => {
      const [dx, dy] = data.gradient.directions[k];
      const tip = [p[0] + len * dx, p[1] + len * dy];
      el("line", { x1: p[0], y1: -p[1], x2: tip[0], y2: -tip[1], "stroke-width": 1.2, "vector-effect": "non-scaling-stroke" }, g);
      el("circle", { cx: tip[0], cy: -tip[1], r: 0.004 * size, fill: "#ffffff", stroke: "none" }, g);
    });
    if (data.descent) el("path", { d: pathD(data.descent), fill: "none", stroke: "#ff4fa0", "stroke-width": 2.5, "vector-effect": "non-scaling-stroke", "data-testid": "descent" }, svg);
    (data.critical_points || []).forEach((c, k) => {
      const [x, y] = c.point;
      const r = 0.016 * size;
      const attrs = { fill: CRITICAL_MARKS[c.kind], stroke: "#1d2330", "stroke-width": 1, "vector-effect": "non-scaling-stroke", "data-testid": `critical-${k}`, "data-kind": c.kind };
      if (c.kind === "minimum") el("circle", { ...attrs, cx: x, cy: -y, r }, svg);
      else if (c.kind === "maximum") el("path", { ...attrs, d: `M${x} ${-y - r} L${x + r} ${-y + r} L${x - r} ${-y + r} Z` }, svg);
      else el("path", { ...attrs, fill: "none", stroke: CRITICAL_MARKS.saddle, "stroke-width": 3, d: `M${x - r} ${-y - r} L${x + r} ${-y + r} M${x - r} ${-y + r} L${x + r} ${-y - r}` }, svg);
    });
  }
  drawPoint(svg, world.start, "#2ca02c", "field-start", size, false);
  drawPoint(svg, world.goal, "#d62728", "field-goal", size, false);
}

// ------------------------------------------------------------------ C-space view

const wrap = (a) => ((a % TAU) + TAU) % TAU;

function unRle(runs, size) {
  const out = new Int32Array(size);
  let at = 0;
  for (let k = 0; k < runs.length; k += 2) {
    out.fill(runs[k], at, at + runs[k + 1]);
    at += runs[k + 1];
  }
  return out;
}

function armJoints(arm, q) {
  const [bx, by] = arm.base;
  const [l1, l2] = arm.links;
  const elbow = [bx + l1 * Math.cos(q[0]), by + l1 * Math.sin(q[0])];
  const tip = [elbow[0] + l2 * Math.cos(q[0] + q[1]), elbow[1] + l2 * Math.sin(q[0] + q[1])];
  return [arm.base, elbow, tip];
}

// Two-link inverse kinematics: both elbows for a tip position (clamped into the reach).
function inverseKinematics(arm, p) {
  const [l1, l2] = arm.links;
  const dx = p[0] - arm.base[0];
  const dy = p[1] - arm.base[1];
  const d = Math.min(l1 + l2, Math.max(Math.abs(l1 - l2), Math.hypot(dx, dy)));
  const c2 = Math.max(-1, Math.min(1, (d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2)));
  const heading = Math.atan2(dy, dx);
  return [1, -1].map((sign) => {
    const q2 = sign * Math.acos(c2);
    const q1 = heading - Math.atan2(l2 * Math.sin(q2), l1 + l2 * Math.cos(q2));
    return [wrap(q1), wrap(q2)];
  });
}

function cellOf(q) {
  const n = state.cspace.resolution;
  const i1 = Math.floor((wrap(q[0]) / TAU) * n) % n;
  const i2 = Math.floor((wrap(q[1]) / TAU) * n) % n;
  return i1 * n + i2;
}

async function loadCspace() {
  if (!state.world.arm) {
    state.cspace = null;
    $("cspace-status").textContent = "this world has no arm (open problem 1 for an RR arm)";
    drawCspace();
    return;
  }
  $("cspace-status").textContent = "computing…";
  state.cspace = null;
  drawCspace();
  try {
    const data = await api("/api/cspace", { world: state.world, resolution: 128 });
    const n = data.resolution;
    data.labelGrid = unRle(data.labels, n * n);
    data.ownerGrid = unRle(data.owner, n * n);
    data.image = cspaceImage(data);
    state.cspace = data;
    state.q = data.arm.start || data.components[0]?.representative || [0, 0];
    clearError();
    const path = data.path ? `; torus path: ${data.path.status}${data.path.length ? `, length ${fmt(data.path.length, 3)}` : ""}` : "";
    $("cspace-status").textContent = `${data.components.length} free components, free fraction ${fmt(data.free_fraction, 3)}${path}`;
    const list = $("components");
    list.replaceChildren();
    for (const c of data.components) {
      const li = document.createElement("li");
      li.textContent = `component ${c.id}: ${c.cells} cells, representative (${fmt(c.representative[0], 3)}, ${fmt(c.representative[1], 3)})`;
      li.dataset.testid = `component-${c.id}`;
      list.appendChild(li);
    }
  } catch (err) {
    $("cspace-status").textContent = "";
    showError(err.message);
  }
  drawCspace();
}

function hexRgb(hex) {
  return [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
}

function cspaceImage(data) {
  const n = data.resolution;
  const canvas = document.createElement("canvas");
  canvas.width = n;
  canvas.height = n;
  const ctx = canvas.getContext("2d");
  const image = ctx.createImageData(n, n);
  for (let i1 = 0; i1 < n; i1++) {
    for (let i2 = 0; i2 < n; i2++) {
      const label = data.labelGrid[i1 * n + i2];
      const colour = label > 0
        ? hexRgb(COMPONENT_COLOURS[(label - 1) % COMPONENT_COLOURS.length])
        : hexRgb(WALL_COLOURS[(data.ownerGrid[i1 * n + i2] - 1) % WALL_COLOURS.length]);
      image.data.set([...colour, 255], 4 * ((n - 1 - i2) * n + i1));
    }
  }
  ctx.putImageData(image, 0, 0);
  return canvas.toDataURL();
}

function drawArm(svg, arm, q, attrs, testid) {
  const joints = armJoints(arm, q);
  el("polyline", { points: joints.map((p) => `${p[0]},${-p[1]}`).join(" "), fill: "none", "stroke-linecap": "round", "stroke-linejoin": "round", "vector-effect": "non-scaling-stroke", "data-testid": testid, ...attrs }, svg);
  return joints;
}

function drawCspace() {
  const armSvg = $("arm");
  const torus = $("torus");
  armSvg.replaceChildren();
  torus.replaceChildren();
  const world = state.world;
  const size = setViewBox(armSvg, worldBounds(world));
  drawBoundary(armSvg, world);
  drawObstacles(armSvg, world, size, false);
  torus.setAttribute("viewBox", `${-0.05} ${-TAU - 0.05} ${TAU + 0.1} ${TAU + 0.1}`);
  const data = state.cspace;
  if (!data || !world.arm) return;
  const arm = world.arm;
  const reach = arm.links[0] + arm.links[1];
  el("circle", { cx: arm.base[0], cy: -arm.base[1], r: reach, fill: "none", stroke: "#c0c6d0", "stroke-dasharray": "4 4", "vector-effect": "non-scaling-stroke" }, armSvg);
  el("image", { href: data.image, x: 0, y: -TAU, width: TAU, height: TAU, preserveAspectRatio: "none", "image-rendering": "pixelated", "data-testid": "cspace-image" }, torus);
  el("rect", { x: 0, y: -TAU, width: TAU, height: TAU, fill: "none", stroke: "#1d2330", "vector-effect": "non-scaling-stroke" }, torus);
  if (data.path && data.path.configurations.length) {
    const clip = el("clipPath", { id: "torus-clip" }, el("defs", {}, torus));
    el("rect", { x: 0, y: -TAU, width: TAU, height: TAU }, clip);
    const g = el("g", { stroke: "#2f6fd6", fill: "none", "clip-path": "url(#torus-clip)", "data-testid": "torus-path" }, torus);
    const qs = data.path.configurations;
    // The path is unwrapped; each segment is drawn in the nine copies of the square
    // around it, clipped to the torus's one square.
    for (let k = 1; k < qs.length; k++) {
      const o1 = Math.floor(qs[k - 1][0] / TAU) * TAU;
      const o2 = Math.floor(qs[k - 1][1] / TAU) * TAU;
      for (const s1 of [-TAU, 0, TAU]) for (const s2 of [-TAU, 0, TAU]) {
        el("line", { x1: qs[k - 1][0] - o1 + s1, y1: -(qs[k - 1][1] - o2 + s2), x2: qs[k][0] - o1 + s1, y2: -(qs[k][1] - o2 + s2), "stroke-width": 2.5, "vector-effect": "non-scaling-stroke" }, g);
      }
    }
    const trace = qs.map((q) => armJoints(arm, q)[2]);
    el("polyline", { points: trace.map((p) => `${p[0]},${-p[1]}`).join(" "), fill: "none", stroke: "#2f6fd6", "stroke-width": 1.5, "stroke-dasharray": "3 3", "vector-effect": "non-scaling-stroke", "data-testid": "tip-trace" }, armSvg);
  }
  for (const [name, q, colour] of [["start", arm.start, "#2ca02c"], ["goal", arm.goal, "#d62728"]]) {
    if (!q) continue;
    el("circle", { cx: wrap(q[0]), cy: -wrap(q[1]), r: 0.07, fill: colour, stroke: "#fff", "vector-effect": "non-scaling-stroke", "data-testid": `torus-${name}` }, torus);
    drawArm(armSvg, arm, q, { stroke: colour, "stroke-width": 2, opacity: 0.5 }, `arm-${name}`);
  }
  const q = state.q;
  const free = data.labelGrid[cellOf(q)] > 0;
  const ik = inverseKinematics(arm, armJoints(arm, q)[2]);
  ik.forEach((alt, k) => el("circle", { cx: alt[0], cy: -alt[1], r: 0.09, fill: "none", stroke: "#1d2330", "stroke-width": 1.5, "stroke-dasharray": k ? "2 2" : "", "vector-effect": "non-scaling-stroke", "data-testid": `ik-${k ? "down" : "up"}` }, torus));
  el("circle", { cx: wrap(q[0]), cy: -wrap(q[1]), r: 0.06, fill: free ? "#1d2330" : "#d62728", stroke: "#fff", "vector-effect": "non-scaling-stroke", "data-testid": "torus-q" }, torus);
  const joints = drawArm(armSvg, arm, q, { stroke: free ? "#1d2330" : "#d62728", "stroke-width": 5 }, "arm-pose");
  el("circle", { cx: joints[2][0], cy: -joints[2][1], r: 0.025 * size, fill: "#ffb000", stroke: "#1d2330", "vector-effect": "non-scaling-stroke", class: "handle", "data-testid": "arm-tip" }, armSvg);
  el("circle", { cx: arm.base[0], cy: -arm.base[1], r: 0.015 * size, fill: "#1d2330" }, armSvg);
  $("config").textContent = `q1 = ${fmt(wrap(q[0]), 3)}, q2 = ${fmt(wrap(q[1]), 3)}: ${free ? `free (component ${data.labelGrid[cellOf(q)]})` : "collides"}`;
}

function setupCspace() {
  const torus = $("torus");
  torus.addEventListener("pointermove", (event) => {
    if (!state.cspace || state.torusPlaying) return;
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(torus.getScreenCTM().inverse());
    if (p.x < 0 || p.x >= TAU || -p.y < 0 || -p.y >= TAU) return;
    state.q = [p.x, -p.y];
    state.elbow = wrap(state.q[1]) <= Math.PI ? 1 : -1;
    $("elbow").textContent = `elbow: ${state.elbow > 0 ? "up" : "down"}`;
    drawCspace();
  });
  const armSvg = $("arm");
  let tipDrag = false;
  armSvg.addEventListener("pointerdown", (event) => {
    if (!event.target.closest("[data-testid='arm-tip']")) return;
    tipDrag = true;
    armSvg.setPointerCapture(event.pointerId);
    event.preventDefault();
  });
  armSvg.addEventListener("pointermove", (event) => {
    if (!tipDrag || !state.cspace) return;
    const [up, down] = inverseKinematics(state.world.arm, svgPoint(armSvg, event));
    state.q = state.elbow > 0 ? up : down;
    drawCspace();
  });
  armSvg.addEventListener("pointerup", () => { tipDrag = false; });
  $("elbow").addEventListener("click", () => {
    state.elbow = -state.elbow;
    $("elbow").textContent = `elbow: ${state.elbow > 0 ? "up" : "down"}`;
    if (state.cspace) {
      const [up, down] = inverseKinematics(state.world.arm, armJoints(state.world.arm, state.q)[2]);
      state.q = state.elbow > 0 ? up : down;
      drawCspace();
    }
  });
  $("torus-play").addEventListener("click", () => {
    const path = state.cspace && state.cspace.path;
    if (!path || !path.configurations.length || state.torusPlaying) return;
    const qs = path.configurations;
    const lengths = [0];
    for (let k = 1; k < qs.length; k++) lengths.push(lengths[k - 1] + Math.hypot(qs[k][0] - qs[k - 1][0], qs[k][1] - qs[k - 1][1]));
    const total = lengths[lengths.length - 1];
    state.torusPlaying = true;
    let t0 = null;
    const tick = (time) => {
      t0 = t0 ?? time;
      const s = Math.min(total, ((time - t0) / 4000) * total);
      let k = 1;
      while (k < qs.length - 1 && lengths[k] < s) k++;
      const span = lengths[k] - lengths[k - 1];
      const t = span > 0 ? (s - lengths[k - 1]) / span : 1;
      state.q = [qs[k - 1][0] + t * (qs[k][0] - qs[k - 1][0]), qs[k - 1][1] + t * (qs[k][1] - qs[k - 1][1])];
      drawCspace();
      if (s < total) requestAnimationFrame(tick);
      else state.torusPlaying = false;
    };
    requestAnimationFrame(tick);
  });
}

// ------------------------------------------------------------------ loading worlds

function showView(view) {
  state.view = view;
  for (const tab of document.querySelectorAll(".tab")) tab.classList.toggle("active", tab.dataset.view === view);
  for (const name of ["plan", "fields", "cspace"]) $(`view-${name}`).hidden = name !== view;
  if (view === "fields") loadField();
  if (view === "cspace") loadCspace();
}

function openWorld(world, name) {
  state.world = world;
  state.name = name || world.name || "world";
  state.result = null;
  state.selected = null;
  state.s = 0;
  state.field = null;
  state.cspace = null;
  $("event-slider").value = "0";
  showResult();
  clearError();
  if (world.arm && !(world.start && world.goal)) showView("cspace");
  else {
    if (state.view !== "plan") showView(state.view);
    schedulePlan(0);
  }
  drawPlan();
}

async function loadText(text, name) {
  try {
    const checked = await api("/api/check", { world: text });
    openWorld(checked.world, name);
  } catch (err) {
    showError(err.message);
  }
}

function setupLoading() {
  $("example").addEventListener("change", async () => {
    const name = $("example").value;
    if (!name) return;
    const data = await api(`/api/examples/${encodeURIComponent(name)}`);
    openWorld(data.world, name);
  });
  $("upload").addEventListener("change", async () => {
    const file = $("upload").files[0];
    if (!file) return;
    await loadText(await file.text(), file.name.replace(/\.(ya?ml|json)$/i, ""));
    $("upload").value = "";
  });
  $("paste-toggle").addEventListener("click", () => { $("paste-box").hidden = !$("paste-box").hidden; });
  $("paste-load").addEventListener("click", () => loadText($("paste").value, "pasted"));
  $("download").addEventListener("click", async () => {
    try {
      const checked = await api("/api/check", { world: state.world });
      const url = URL.createObjectURL(new Blob([checked.yaml], { type: "application/x-yaml" }));
      const link = document.createElement("a");
      link.href = url;
      link.download = `${state.name.replace(/[^\w.-]+/g, "_")}.yaml`;
      document.body.appendChild(link);
      link.click();
      link.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    } catch (err) {
      showError(`cannot download: ${err.message}`);
    }
  });
  for (const tab of document.querySelectorAll(".tab")) tab.addEventListener("click", () => showView(tab.dataset.view));
  $("planner").addEventListener("change", () => {
    state.planner = $("planner").value;
    state.options = {};
    buildOptions();
    schedulePlan(0);
  });
  $("field-kind").addEventListener("change", () => scheduleField(0));
  $("kappa").addEventListener("input", () => {
    $("kappa-value").textContent = $("kappa").value;
    scheduleField();
  });
}

async function main() {
  const [specs, examples, world] = await Promise.all([api("/api/planners"), api("/api/examples"), api("/api/world")]);
  // Planners of the arm's torus (space "cspace") belong to the C-space view.
  state.specs = specs.filter((s) => (s.space || "workspace") === "workspace");
  const select = $("planner");
  for (const spec of state.specs) {
    const o = document.createElement("option");
    o.value = spec.name;
    o.textContent = spec.name;
    select.appendChild(o);
  }
  select.value = state.planner;
  for (const e of examples) {
    const o = document.createElement("option");
    o.value = e.name;
    o.textContent = e.title;
    $("example").appendChild(o);
  }
  $("kappa-row").hidden = true;
  buildOptions();
  buildCompareChoices();
  setupLoading();
  setupEditing();
  setupAnimation();
  setupCspace();
  openWorld(world, world.name);
  document.body.dataset.ready = "true";
}

main().catch((err) => showError(`the playground could not start: ${err.message}`));

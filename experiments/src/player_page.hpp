#pragma once
// The rollout player's page (peglab render). PEGLAB_PLAYER_DATA is replaced by the
// episode's JSON. No external resource: the page must open with no network.

namespace peglab {

inline constexpr const char* kPlayerPage = R"PAGE(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>peglab rollout player</title>
<style>
  body { font-family: sans-serif; margin: 12px; color: #222; }
  #panels { display: flex; gap: 10px; flex-wrap: wrap; }
  .panel { border: 1px solid #bbb; }
  .panel h2 { font-size: 14px; margin: 4px 6px; }
  #controls { margin: 10px 0; display: flex; gap: 12px; align-items: center; }
  #scrub { width: 480px; }
  #legend { font-size: 12px; color: #555; }
</style>
</head>
<body>
<div id="title"></div>
<div id="controls">
  <button id="play" type="button">play</button>
  <input id="scrub" type="range" min="0" max="0" value="0">
  <span id="clock"></span>
</div>
<div id="panels"></div>
<p id="legend">grey: fixed bodies; blue: the actuated body; green: tracked bodies; orange:
other moving bodies; red: contact points with their normals (from body a to body b) at
the end of the control step.</p>
<script>
"use strict";
const data = PEGLAB_PLAYER_DATA;
const panelWidth = 420, panelHeight = 360;
const colours = { fixed: "#9a9a9a", actuated: "#2f62c8", tracked: "#2e9d4a", dynamic: "#e08a1e" };

// one view for every engine: the box around every pose of every frame, equal aspect
let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
for (const engine of data.engines) {
  for (const frame of engine.frames) {
    data.bodies.forEach((b, i) => {
      const r = Math.hypot(b.half_width, b.half_height);
      const x = frame[3 * i], y = frame[3 * i + 1];
      if (!isFinite(x) || !isFinite(y)) return;
      xmin = Math.min(xmin, x - r); xmax = Math.max(xmax, x + r);
      ymin = Math.min(ymin, y - r); ymax = Math.max(ymax, y + r);
    });
  }
}
const margin = 0.05 * Math.max(xmax - xmin, ymax - ymin);
xmin -= margin; xmax += margin; ymin -= margin; ymax += margin;
const scale = Math.min(panelWidth / (xmax - xmin), panelHeight / (ymax - ymin));
const toPixel = (x, y) => [panelWidth / 2 + (x - (xmin + xmax) / 2) * scale,
                           panelHeight / 2 - (y - (ymin + ymax) / 2) * scale];

const maxSteps = Math.max(...data.engines.map(e => e.steps));
const panels = data.engines.map(engine => {
  const div = document.createElement("div");
  div.className = "panel";
  const title = document.createElement("h2");
  div.appendChild(title);
  const canvas = document.createElement("canvas");
  canvas.width = panelWidth; canvas.height = panelHeight;
  div.appendChild(canvas);
  document.getElementById("panels").appendChild(div);
  return { engine, title, context: canvas.getContext("2d") };
});

function drawBox(ctx, b, x, y, theta, colour) {
  const c = Math.cos(theta), s = Math.sin(theta);
  ctx.beginPath();
  [[-1, -1], [1, -1], [1, 1], [-1, 1]].forEach(([u, v], k) => {
    const px = x + c * u * b.half_width - s * v * b.half_height;
    const py = y + s * u * b.half_width + c * v * b.half_height;
    const [X, Y] = toPixel(px, py);
    if (k === 0) ctx.moveTo(X, Y); else ctx.lineTo(X, Y);
  });
  ctx.closePath();
  ctx.fillStyle = colour + "55"; ctx.fill();
  ctx.strokeStyle = colour; ctx.lineWidth = 1.5; ctx.stroke();
}

function draw(step) {
  for (const { engine, title, context: ctx } of panels) {
    const t = Math.min(step, engine.steps);
    ctx.clearRect(0, 0, panelWidth, panelHeight);
    const frame = engine.frames[t];
    data.bodies.forEach((b, i) => {
      drawBox(ctx, b, frame[3 * i], frame[3 * i + 1], frame[3 * i + 2], colours[b.role]);
    });
    ctx.fillStyle = "#d62020"; ctx.strokeStyle = "#d62020"; ctx.lineWidth = 1.5;
    for (const [x, y, nx, ny] of engine.contacts[t]) {
      const [X, Y] = toPixel(x, y);
      ctx.beginPath(); ctx.arc(X, Y, 3, 0, 2 * Math.PI); ctx.fill();
      ctx.beginPath(); ctx.moveTo(X, Y); ctx.lineTo(X + 18 * nx, Y - 18 * ny); ctx.stroke();
    }
    let state = engine.success ? "success" : "no success";
    if (engine.diverged) state = "diverged after control step " + engine.diverged_at;
    title.textContent = engine.name + ": " + state + (step > engine.steps ? " (ended)" : "");
  }
  document.getElementById("clock").textContent =
    "step " + step + " / " + maxSteps + ", t = " + (step * data.control_period).toFixed(2) + " s";
}

const scrub = document.getElementById("scrub");
const play = document.getElementById("play");
scrub.max = String(maxSteps);
let playing = false, last = 0;
function tick(now) {
  if (!playing) return;
  if (now - last >= 1000 * data.control_period) {
    last = now;
    const next = Number(scrub.value) + 1;
    if (next > maxSteps) { playing = false; play.textContent = "play"; return; }
    scrub.value = String(next);
    draw(next);
  }
  requestAnimationFrame(tick);
}
play.addEventListener("click", () => {
  playing = !playing;
  play.textContent = playing ? "pause" : "play";
  if (playing) {
    if (Number(scrub.value) >= maxSteps) scrub.value = "0";
    requestAnimationFrame(tick);
  }
});
scrub.addEventListener("input", () => draw(Number(scrub.value)));
document.getElementById("title").textContent = "task " + data.task + ", policy " + data.policy +
  ", seed " + data.seed + ": " + data.control_period + " s control steps of " + data.substeps +
  " physics steps";
// #step=N opens paused at step N (the browser test scrubs this way)
const wanted = /step=(\d+)/.exec(window.location.hash);
scrub.value = String(wanted ? Math.min(Number(wanted[1]), maxSteps) : 0);
draw(Number(scrub.value));
console.log("peglab-player ready: " + data.engines.length + " engines, " + maxSteps + " steps");
</script>
</body>
</html>
)PAGE";

}  // namespace peglab

#pragma once

#include <string_view>

namespace pilesafe::cli {

/// The page `pilesafe web` serves at / (docs/operations.md, "The web page"). It polls
/// /state.json twice a second and draws the decision's markers in 3D (an isometric view of the
/// world frame, painter's order), the ranking, the unexplained objects and every service's
/// health. No script or style from elsewhere: it works on a cell without internet.
inline constexpr std::string_view kWebPage = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>pilesafe</title>
<style>
  body { font: 14px system-ui, sans-serif; margin: 1em; background: #1e1f22; color: #ddd; }
  h1 { font-size: 18px; margin: 0 0 .5em; }
  #layout { display: flex; gap: 1.5em; flex-wrap: wrap; }
  canvas { background: #2b2d31; border-radius: 4px; }
  table { border-collapse: collapse; margin-bottom: 1em; }
  th, td { padding: 2px 8px; text-align: left; border-bottom: 1px solid #3a3c42; }
  .safe { color: #6c6; } .unsafe { color: #e66; } .stale { color: #fa0; }
  #status { font-weight: bold; }
</style>
</head>
<body>
<h1>pilesafe: <span id="status">waiting for a decision</span></h1>
<div id="layout">
  <canvas id="pile" width="640" height="480"></canvas>
  <div>
    <div id="scan"></div>
    <h2>Ranking</h2>
    <table id="ranking"><thead><tr><th>#</th><th>object</th><th>class</th><th>p_safe</th><th>expected cost</th><th>moves</th></tr></thead><tbody></tbody></table>
    <div>Unexplained: <span id="unexplained">none</span></div>
    <h2>Health</h2>
    <table id="health"><thead><tr><th>service</th><th>state</th><th>last scan</th><th>ms</th><th>heard</th><th>detail</th></tr></thead><tbody></tbody></table>
  </div>
</div>
<script>
"use strict";
const CUBE = 1, CYLINDER = 3, TRIANGLE_LIST = 11, ARROW = 0;
function rotate(q, v) {  // q = [w, x, y, z]
  const [w, x, y, z] = q, [vx, vy, vz] = v;
  const tx = 2 * (y * vz - z * vy), ty = 2 * (z * vx - x * vz), tz = 2 * (x * vy - y * vx);
  return [vx + w * tx + y * tz - z * ty, vy + w * ty + z * tx - x * tz, vz + w * tz + x * ty - y * tx];
}
function place(m, v) {
  const r = rotate(m.q, [v[0] * m.scale[0], v[1] * m.scale[1], v[2] * m.scale[2]]);
  return [r[0] + m.p[0], r[1] + m.p[1], r[2] + m.p[2]];
}
// Triangles of a marker in the world frame.
function triangles(m) {
  const out = [];
  if (m.type === CUBE) {
    const c = [];
    for (const x of [-0.5, 0.5]) for (const y of [-0.5, 0.5]) for (const z of [-0.5, 0.5]) c.push(place(m, [x, y, z]));
    const quads = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]];
    for (const [a, b, d, e] of quads) { out.push([c[a], c[b], c[d]], [c[a], c[d], c[e]]); }
  } else if (m.type === CYLINDER) {
    const n = 16, top = [], bottom = [];
    for (let k = 0; k < n; ++k) {
      const a = 2 * Math.PI * k / n;
      top.push(place(m, [0.5 * Math.cos(a), 0.5 * Math.sin(a), 0.5]));
      bottom.push(place(m, [0.5 * Math.cos(a), 0.5 * Math.sin(a), -0.5]));
    }
    for (let k = 0; k < n; ++k) {
      const j = (k + 1) % n;
      out.push([top[k], bottom[k], bottom[j]], [top[k], bottom[j], top[j]]);
      out.push([top[0], top[k], top[j]], [bottom[0], bottom[j], bottom[k]]);
    }
  } else if (m.type === TRIANGLE_LIST) {
    for (let k = 0; k + 2 < m.points.length; k += 3) out.push([m.points[k], m.points[k + 1], m.points[k + 2]]);
  }
  return out;
}
// Isometric view from the container's open end, above and to the side.
const view = { yaw: -0.75, pitch: 0.6 };
function project(v) {
  const cy = Math.cos(view.yaw), sy = Math.sin(view.yaw), cp = Math.cos(view.pitch), sp = Math.sin(view.pitch);
  const x = cy * v[0] - sy * v[1], y = sy * v[0] + cy * v[1];
  return { sx: y, sy: -(cp * v[2] - sp * x), near: cp * x + sp * v[2] };  // near: toward the viewer
}
function draw(markers) {
  const canvas = document.getElementById("pile"), g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  const faces = [], lines = [];
  for (const m of markers) {
    if (m.type === ARROW && m.points.length === 2) { lines.push(m); continue; }
    for (const t of triangles(m)) {
      const p = t.map(project);
      if (m.ns !== "container") p.forEach(q => (q.fit = true));
      const e1 = [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]];
      const e2 = [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]];
      const nz = e1[0] * e2[1] - e1[1] * e2[0], len = Math.hypot(e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], nz) || 1;
      faces.push({ p, near: (p[0].near + p[1].near + p[2].near) / 3, color: m.color, light: 0.55 + 0.45 * Math.abs(nz / len) });
    }
  }
  // Fitted to the pile, not the container: its floor and walls reach beyond the view.
  let all = faces.flatMap(f => f.p).filter(p => p.fit);
  if (all.length === 0) all = faces.flatMap(f => f.p);
  if (all.length === 0) return;
  const minx = Math.min(...all.map(p => p.sx)), maxx = Math.max(...all.map(p => p.sx));
  const miny = Math.min(...all.map(p => p.sy)), maxy = Math.max(...all.map(p => p.sy));
  const s = 0.6 * Math.min(canvas.width / (maxx - minx || 1), canvas.height / (maxy - miny || 1));
  const X = p => (p.sx - (minx + maxx) / 2) * s + canvas.width / 2, Y = p => (p.sy - (miny + maxy) / 2) * s + canvas.height / 2;
  faces.sort((a, b) => a.near - b.near);  // painter's order: the farthest first
  for (const f of faces) {
    const [r, gr, b, a] = f.color;
    g.fillStyle = `rgba(${255 * r * f.light},${255 * gr * f.light},${255 * b * f.light},${a})`;
    g.beginPath(); g.moveTo(X(f.p[0]), Y(f.p[0])); g.lineTo(X(f.p[1]), Y(f.p[1])); g.lineTo(X(f.p[2]), Y(f.p[2]));
    g.closePath(); g.fill();
  }
  for (const l of lines) {
    const [a, b] = l.points.map(project);
    const [r, gr, bl, al] = l.color;
    g.strokeStyle = `rgba(${255 * r},${255 * gr},${255 * bl},${al})`; g.lineWidth = 3;
    g.beginPath(); g.moveTo(X(a), Y(a)); g.lineTo(X(b), Y(b)); g.stroke();
  }
}
function cell(row, text, cls) { const td = row.insertCell(); td.textContent = text; if (cls) td.className = cls; }
function show(state) {
  const c = state.candidates;
  if (c) {
    const status = document.getElementById("status");
    status.textContent = c.status + (c.ranking.length ? `: remove ${c.ranking[0].id}` : "") + (c.reason ? ` (${c.reason})` : "");
    status.className = c.status === "OK" ? "safe" : c.status === "STALE_INPUT" ? "stale" : "unsafe";
    document.getElementById("scan").textContent = `decision ${c.decision_id}, scan ${c.scan_id}, ${c.scan_age_s.toFixed(2)} s old when received`;
    const body = document.querySelector("#ranking tbody");
    body.replaceChildren();
    c.ranking.forEach((r, k) => {
      const row = body.insertRow();
      cell(row, k + 1); cell(row, r.id); cell(row, r.object_class);
      cell(row, r.p_safe.toFixed(2), r.p_safe >= 0.9 ? "safe" : "unsafe");
      cell(row, r.expected_cost.toFixed(2)); cell(row, r.would_move.join(", ") || "nothing");
    });
    document.getElementById("unexplained").textContent = c.unexplained.length ? c.unexplained.join(", ") : "none";
  }
  draw(state.markers);
  const health = document.querySelector("#health tbody");
  health.replaceChildren();
  for (const h of state.health) {
    const row = health.insertRow();
    cell(row, h.service); cell(row, h.state, h.state === "OK" ? "safe" : "unsafe"); cell(row, h.last_scan_id);
    cell(row, h.processing_time_ms.toFixed(1)); cell(row, `${h.age_s.toFixed(1)} s ago`); cell(row, h.detail);
  }
}
async function poll() {
  try { show(await (await fetch("state.json", { cache: "no-store" })).json()); } catch (e) { /* the server restarts */ }
  setTimeout(poll, 500);
}
poll();
</script>
</body>
</html>
)HTML";

}  // namespace pilesafe::cli

#include "experiments/report/walk_animation.hpp"
#include "biped/support/atomic_file.hpp"
#include "biped/support/xml_text.hpp"

#include "biped/support/text_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace biped {

namespace {

// A number with at most `decimals` decimals, trailing zeros dropped ("0.1", "-1.25", "0").
std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  std::string s = buffer;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

// Every point of a posture moved by `offset`.
Posture shifted(Posture p, const Point2& offset) {
  for (int i = 0; i < p.n; ++i) {
    p.joint[i] += offset;
    p.end[i] += offset;
    p.com[i] += offset;
  }
  p.swing_contact += offset;
  return p;
}

// The flat per-frame point list of the page: per link joint x, y, end x, y; then the swing contact.
void appendPoints(std::string& out, const Posture& p, bool& first) {
  auto add = [&](double v) {
    if (!first) out += ',';
    first = false;
    out += fixed(v, 4);  // 0.1 mm
  };
  for (int i = 0; i < p.n; ++i) {
    add(p.joint[i].x()), add(p.joint[i].y());
    add(p.end[i].x()), add(p.end[i].y());
  }
  add(p.swing_contact.x()), add(p.swing_contact.y());
}

// The page. @TITLE@ (HTML-escaped) and @DATA@ (JSON, no "<") are filled in by walkHtml.
const char* const kPage = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>@TITLE@</title>
<script>
window.onerror = function (message, source, line) {
  var text = "error: " + message + (line ? " (line " + line + ")" : "");
  (document.body || document.documentElement).dataset.status = text;
  var box = document.getElementById("readout");
  if (box) box.textContent = text;
};
</script>
<style>
html { height: 100%; }
/* The page fills the window and the drawing takes what the title, controls and legend leave: no
   scrolling at any window size (data-fits-window says whether it fits). */
body { font-family: sans-serif; margin: 0; padding: 12px; box-sizing: border-box; height: 100%; color: #222;
       display: flex; flex-direction: column; }
h1 { font-size: 15px; font-weight: normal; margin: 0 0 8px 0; }
#controls { display: flex; flex-wrap: wrap; align-items: center; gap: 10px; margin-bottom: 6px; font-size: 13px; }
#slider { flex: 1 1 300px; }
#readout { font-family: monospace; font-size: 13px; white-space: pre; }
#view { flex: 1 1 0; min-height: 120px; width: 100%; border: 1px solid #ddd; background: white; display: block; }
.legend { font-size: 12px; color: #555; margin: 6px 0; }
</style>
</head>
<body data-status="loading">
<h1 id="title">@TITLE@</h1>
<div id="controls">
<button id="play" type="button">Play</button>
<label>speed <select id="speed">
<option value="0.05">0.05x</option><option value="0.1">0.1x</option><option value="0.25">0.25x</option>
<option value="0.5">0.5x</option><option value="1" selected>1x</option><option value="2">2x</option><option value="4">4x</option>
</select></label>
<input id="slider" type="range" min="0" max="1" step="any" value="0" aria-label="time (s)">
<label><input id="follow" type="checkbox" checked> follow the robot</label>
<span id="readout"></span>
</div>
<svg id="view" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 16 10" preserveAspectRatio="xMidYMid meet"></svg>
<p class="legend">Solid: the actual posture (q); dashed black, on top: the planned posture (q_d). Right leg dark blue, left leg
orange, torso grey, the stance leg thick; grey line: the planned hip path, black: the actual one. Axes in metres (x forward,
y up, the ground at y = 0). Keys: space plays and pauses, arrows step one frame. Open with <code>#t=0.35</code> to start
paused at 0.35 s, <code>#play=1</code> to start playing.</p>
<script id="walk-data" type="application/json">@DATA@</script>
<script>
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("walk-data").textContent);
  var n = D.n, F = D.t.length, W = 4 * n + 2;
  var NS = "http://www.w3.org/2000/svg";
  var svg = document.getElementById("view");
  var slider = document.getElementById("slider"), button = document.getElementById("play");
  var speedBox = document.getElementById("speed"), follow = document.getElementById("follow");
  var readout = document.getElementById("readout");
  var BLUE = "#1f4e79", ORANGE = "#d9822b", GREY = "#555555";
  var t0 = D.t[0], tEnd = D.t[F - 1];

  function el(name, attrs, parent) {
    var e = document.createElementNS(NS, name);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    (parent || svg).appendChild(e);
    return e;
  }
  // The window: every point of the run in height; in width, 1.6 times that around the hip
  // (following) or the whole walk.
  var aspect = 1.6, margin = 0.15;
  var yLo = Math.min(D.box[2], 0) - 0.12, yHi = D.box[3] + margin, H = yHi - yLo, Wf = H * aspect;
  var spanX = D.box[1] - D.box[0] + 2 * margin;
  var Ww = Math.max(Wf, spanX), Hw = Ww / aspect;
  // The planned posture on top of the actual one, thin and dashed: it shows where tracking is exact.
  var gridLayer = el("g", {}), pathLayer = el("g", {}), actualLayer = el("g", {}), plannedLayer = el("g", {id: "planned"});
  var ground = el("line", {stroke: "#333", "stroke-width": 1.5, "vector-effect": "non-scaling-stroke"});

  function px(f, k) { return D.a[f * W + k]; }
  function pathPoints(data) {
    var out = [];
    for (var f = 0; f < F; ++f) out.push(data[f * W + 4 * D.hip] + "," + (-data[f * W + 4 * D.hip + 1]));
    return out.join(" ");
  }
  el("polyline", {points: pathPoints(D.d), fill: "none", stroke: "#aaaaaa", "stroke-width": 1.5, "vector-effect": "non-scaling-stroke"}, pathLayer);
  el("polyline", {points: pathPoints(D.a), fill: "none", stroke: "#000000", "stroke-width": 1, "vector-effect": "non-scaling-stroke"}, pathLayer);

  function figure(layer, planned) {
    var fig = {links: [], joints: [], contact: null};
    for (var i = 0; i < n; ++i) {
      var width = D.parts[i] === "s" ? 4 : D.parts[i] === "w" ? 2 : 6;
      fig.links.push(el("line", planned ? {"stroke-width": 1.4, "stroke-dasharray": "6 4", opacity: 0.9, "vector-effect": "non-scaling-stroke", "stroke-linecap": "butt"}
                                        : {"stroke-width": width, "vector-effect": "non-scaling-stroke", "stroke-linecap": "round"}, layer));
    }
    if (!planned) {
      for (var j = 0; j < n; ++j) fig.joints.push(el("circle", {fill: "white", "stroke-width": 1.5, "vector-effect": "non-scaling-stroke"}, layer));
      fig.contact = el("circle", {fill: "white", "stroke-width": 1.5, "vector-effect": "non-scaling-stroke"}, layer);
    }
    return fig;
  }
  var planned = figure(plannedLayer, true), actual = figure(actualLayer, false);

  function colour(part, stance) {
    if (part === "t") return GREY;
    var right = (part === "s") === (stance === "r");  // the stance leg is the right one at a right stance
    return right ? BLUE : ORANGE;
  }
  function draw(fig, data, f, r) {
    var base = f * W, stance = D.stance[f];
    for (var i = 0; i < n; ++i) {
      var line = fig.links[i], c = fig.joints.length ? colour(D.parts[i], stance) : "#111111";
      line.setAttribute("x1", data[base + 4 * i]);
      line.setAttribute("y1", -data[base + 4 * i + 1]);
      line.setAttribute("x2", data[base + 4 * i + 2]);
      line.setAttribute("y2", -data[base + 4 * i + 3]);
      line.setAttribute("stroke", c);
      if (fig.joints.length) {
        var circle = fig.joints[i];
        circle.setAttribute("cx", data[base + 4 * i]);
        circle.setAttribute("cy", -data[base + 4 * i + 1]);
        circle.setAttribute("r", r);
        circle.setAttribute("stroke", c);
      }
    }
    if (fig.contact) {
      fig.contact.setAttribute("cx", data[base + 4 * n]);
      fig.contact.setAttribute("cy", -data[base + 4 * n + 1]);
      fig.contact.setAttribute("r", r);
      fig.contact.setAttribute("stroke", colour("w", stance));
    }
  }
  function niceStep(span) {
    var raw = span / 8, p = Math.pow(10, Math.floor(Math.log10(raw)));
    var m = [1, 2, 5, 10];
    for (var i = 0; i < m.length; ++i) if (m[i] * p >= raw) return m[i] * p;
    return 10 * p;
  }
  function decimals(step) { return Math.max(0, -Math.floor(Math.log10(step) + 1e-9)); }
  function drawAxes(x0, x1, y0, y1) {
    while (gridLayer.firstChild) gridLayer.removeChild(gridLayer.firstChild);
    var fs = (y1 - y0) * 0.03, step = niceStep(Math.max(x1 - x0, y1 - y0)), dx = decimals(step);
    var k, v;
    for (k = Math.ceil(x0 / step); k * step <= x1; ++k) {
      v = k * step;
      el("line", {x1: v, y1: -y1, x2: v, y2: -y0, stroke: "#eeeeee", "stroke-width": 1, "vector-effect": "non-scaling-stroke"}, gridLayer);
      // A label near an edge is anchored inside the window, not cut in half by it.
      var anchor = v - x0 < 1.5 * fs ? "start" : x1 - v < 1.5 * fs ? "end" : "middle";
      var tx = el("text", {x: v, y: -(y0 + 0.4 * fs), "font-size": fs, "text-anchor": anchor, fill: "#777", "class": "tick-x"}, gridLayer);
      tx.textContent = v.toFixed(dx);
    }
    for (k = Math.ceil(y0 / step); k * step <= y1; ++k) {
      v = k * step;
      el("line", {x1: x0, y1: -v, x2: x1, y2: -v, stroke: "#eeeeee", "stroke-width": 1, "vector-effect": "non-scaling-stroke"}, gridLayer);
      var ty = el("text", {x: x0 + 0.3 * fs, y: -v - 0.2 * fs, "font-size": fs, fill: "#777"}, gridLayer);
      ty.textContent = v.toFixed(dx);
    }
    // One row above the tick labels, so that it never covers the last one.
    var unit = el("text", {x: x1 - 0.3 * fs, y: -(y0 + 1.6 * fs), "font-size": fs, "text-anchor": "end", fill: "#444", id: "unit-x"}, gridLayer);
    unit.textContent = "x (m)";
    var unitY = el("text", {x: x0 + 3 * fs, y: -(y1 - 1.2 * fs), "font-size": fs, fill: "#444"}, gridLayer);
    unitY.textContent = "y (m)";
    ground.setAttribute("x1", x0); ground.setAttribute("x2", x1);
    ground.setAttribute("y1", 0); ground.setAttribute("y2", 0);
  }

  function frameAt(time) {
    var lo = 0, hi = F - 1;
    if (time <= D.t[0]) return 0;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (D.t[mid] <= time + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  var time = t0, playing = false, last = null, view = null, timer = null;
  function render() {
    var f = frameAt(time), x0, x1, y0, y1;
    if (follow.checked) {
      var hip = px(f, 4 * D.hip);
      x0 = hip - Wf / 2; x1 = hip + Wf / 2; y0 = yLo; y1 = yHi;
    } else {
      x0 = D.box[0] - margin - (Ww - spanX) / 2; x1 = x0 + Ww; y0 = yLo; y1 = yLo + Hw;
    }
    var key = [x0, x1, y0, y1].join(" ");
    if (key !== view) {
      view = key;
      svg.setAttribute("viewBox", x0 + " " + (-y1) + " " + (x1 - x0) + " " + (y1 - y0));
      drawAxes(x0, x1, y0, y1);
    }
    var r = (y1 - y0) * 0.006;
    draw(planned, D.d, f, r);
    draw(actual, D.a, f, r);
    slider.value = time;
    readout.textContent = "t = " + time.toFixed(3) + " s (sample " + D.t[f].toFixed(4) + " s)   step " + D.step[f] +
      "   stance " + (D.stance[f] === "r" ? "right" : "left") + "   of " + tEnd.toFixed(3) + " s";
  }
  // A timer, not requestAnimationFrame: headless browsers (the test, a screenshot tool) deliver
  // animation frames only now and then, timers always; the time shown is performance.now()'s.
  function tick() {
    timer = null;
    if (!playing) return;
    var now = performance.now();
    if (last !== null) time += (now - last) / 1000 * parseFloat(speedBox.value);
    last = now;
    if (time >= tEnd) { time = tEnd; setPlaying(false); }
    render();
    if (playing) timer = setTimeout(tick, 1000 / 60);
  }
  function setPlaying(p) {
    playing = p;
    button.textContent = p ? "Pause" : "Play";
    if (timer !== null) { clearTimeout(timer); timer = null; }
    if (p) {
      if (time >= tEnd) time = t0;
      last = null;
      tick();
    }
  }
  function fromLocation() {
    var params = new URLSearchParams((location.search || "").replace(/^\?/, "") + "&" + (location.hash || "").replace(/^#/, ""));
    var t = parseFloat(params.get("t"));
    if (!isNaN(t)) { setPlaying(false); time = Math.min(Math.max(t, t0), tEnd); }
    var s = params.get("speed");
    if (s !== null && Array.prototype.some.call(speedBox.options, function (o) { return o.value === s; })) speedBox.value = s;
    if (params.get("follow") === "0") follow.checked = false;
    render();
    if (params.get("play") === "1") setPlaying(true);
  }
  slider.min = t0; slider.max = tEnd;
  slider.addEventListener("input", function () { setPlaying(false); time = parseFloat(slider.value); render(); });
  button.addEventListener("click", function () { setPlaying(!playing); });
  follow.addEventListener("change", render);
  window.addEventListener("hashchange", fromLocation);
  document.addEventListener("keydown", function (e) {
    if (e.target === speedBox) return;
    if (e.key === " ") { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === "ArrowRight" || e.key === "ArrowLeft") {
      e.preventDefault(); setPlaying(false);
      var f = Math.min(Math.max(frameAt(time) + (e.key === "ArrowRight" ? 1 : -1), 0), F - 1);
      time = D.t[f]; render();
    }
  });
  // Whether the page fits the window without scrolling (read by the browser test at 800 x 500).
  function layout() {
    var doc = document.documentElement;
    document.body.dataset.fitsWindow = doc.scrollHeight <= window.innerHeight + 1 && doc.scrollWidth <= window.innerWidth + 1;
  }
  window.addEventListener("resize", layout);
  fromLocation();
  layout();
  if (document.body.dataset.status === "loading") document.body.dataset.status = "ready";
})();
</script>
</body>
</html>
)HTML";

void replaceAll(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

void writeText(const std::string& text, const std::string& path) { writeFileAtomically(path, text); }

}  // namespace

std::vector<std::size_t> animationSamples(const Timeseries& records, double max_fps) {
  std::vector<std::size_t> kept;
  if (records.empty()) return kept;
  const double interval = max_fps > 0 ? 1.0 / max_fps : 0.0;
  kept.push_back(0);
  for (std::size_t i = 1; i < records.size(); ++i) {
    const SampleRecord& previous = records[kept.back()];
    const bool new_step = records[i].step != records[i - 1].step;
    if (max_fps <= 0 || new_step || records[i].t >= previous.t + interval - 1e-9 || i + 1 == records.size())
      kept.push_back(i);
  }
  return kept;
}

WalkAnimation walkAnimation(const Timeseries& records, const RobotDescription& robot, const std::string& title,
                            double max_fps) {
  if (records.empty()) throw std::invalid_argument("walk animation: the run has no samples");
  const ChainModel right = buildChainModel(robot, Stance::Right);
  const ChainModel left = buildChainModel(robot, Stance::Left);
  WalkAnimation a;
  a.title = title;
  a.robot_name = robot.name;
  a.links = right.n;
  a.hip = hipLink(right);
  bool first = true;
  for (std::size_t i : animationSamples(records, max_fps)) {
    const SampleRecord& s = records[i];
    if (s.q.size() != right.n || s.q_d.size() != right.n)
      throw std::invalid_argument("walk animation: the sample at t = " + std::to_string(s.t) + " s has " +
                                  std::to_string(s.q.size()) + " coordinates, robot " + robot.name + " (" + robot.source +
                                  ") has " + std::to_string(right.n) + " joints");
    const ChainModel& chain = s.stance == Stance::Right ? right : left;
    WalkFrame f;
    f.t = s.t;
    f.step = s.step;
    f.stance = s.stance;
    f.pivot = s.pivot_world;
    f.actual = shifted(forwardKinematics(chain, s.q), s.pivot_world);
    f.planned = shifted(forwardKinematics(chain, s.q_d), s.pivot_world);
    for (const Posture* p : {&f.actual, &f.planned})
      for (int l = 0; l < p->n; ++l)
        for (const Point2& pt : {p->joint[l], p->end[l], p->swing_contact}) {
          if (first) a.x_min = a.x_max = pt.x(), a.y_min = a.y_max = pt.y();
          first = false;
          a.x_min = std::min(a.x_min, pt.x()), a.x_max = std::max(a.x_max, pt.x());
          a.y_min = std::min(a.y_min, pt.y()), a.y_max = std::max(a.y_max, pt.y());
        }
    a.frames.push_back(f);
  }
  return a;
}

std::string walkPositionsCsv(const WalkAnimation& a) {
  std::ostringstream csv;
  csv << "time_s,step,stance,pivot_x_m,pivot_y_m";
  for (const char* prefix : {"", "planned_"}) {
    for (int i = 0; i < a.links; ++i)
      csv << ',' << prefix << "joint" << i << "_x_m," << prefix << "joint" << i << "_y_m," << prefix << "end" << i << "_x_m,"
          << prefix << "end" << i << "_y_m";
    csv << ',' << prefix << "swing_contact_x_m," << prefix << "swing_contact_y_m";
  }
  csv << '\n';
  csv.precision(10);
  for (const WalkFrame& f : a.frames) {
    csv << f.t << ',' << f.step << ',' << toString(f.stance) << ',' << f.pivot.x() << ',' << f.pivot.y();
    for (const Posture* p : {&f.actual, &f.planned}) {
      for (int i = 0; i < p->n; ++i)
        csv << ',' << p->joint[i].x() << ',' << p->joint[i].y() << ',' << p->end[i].x() << ',' << p->end[i].y();
      csv << ',' << p->swing_contact.x() << ',' << p->swing_contact.y();
    }
    csv << '\n';
  }
  return csv.str();
}

void writeWalkPositionsCsv(const WalkAnimation& a, const std::string& path) { writeText(walkPositionsCsv(a), path); }

std::string walkParts(const WalkAnimation& a) {
  std::string parts;
  if (!a.frames.empty())
    for (int i = 0; i < a.links; ++i) parts += a.frames.front().actual.part[i];
  return parts;
}

std::string walkHtml(const WalkAnimation& a) {
  if (a.frames.empty()) throw std::invalid_argument("walk animation: no frames");
  std::string times, steps, stances, actual, planned;
  bool first_actual = true, first_planned = true;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const WalkFrame& f = a.frames[i];
    times += (i ? "," : "") + fixed(f.t, 5);
    steps += (i ? "," : "") + std::to_string(f.step);
    stances += f.stance == Stance::Right ? 'r' : 'l';
    appendPoints(actual, f.actual, first_actual);
    appendPoints(planned, f.planned, first_planned);
  }
  std::string data = "{\"title\":" + nlohmann::json(a.title).dump() + ",\"robot\":" + nlohmann::json(a.robot_name).dump() +
                     ",\"n\":" + std::to_string(a.links) + ",\"hip\":" + std::to_string(a.hip) + ",\"parts\":\"" + walkParts(a) +
                     "\",\"box\":[" + fixed(a.x_min, 4) + "," + fixed(a.x_max, 4) + "," + fixed(a.y_min, 4) + "," +
                     fixed(a.y_max, 4) + "],\"t\":[" + times + "],\"step\":[" + steps + "],\"stance\":\"" + stances +
                     "\",\"a\":[" + actual + "],\"d\":[" + planned + "]}";
  replaceAll(data, "<", "\\u003c");  // nothing in the data can close the script element
  replaceAll(data, "@", "\\u0040");  // nor look like a placeholder of the page
  std::string page = kPage;
  replaceAll(page, "@TITLE@", xmlEscaped(a.title));
  replaceAll(page, "@DATA@", data);
  return page;
}

void writeWalkHtml(const WalkAnimation& a, const std::string& path) { writeText(walkHtml(a), path); }

}  // namespace biped

// servoflow view page. Polls api/graph once a second for the tables and api/data for the plots;
// a data request is sent only after the previous answer was drawn, at most kDataHz times a
// second, so a slow or hidden tab throttles itself and nothing queues up on the server.
// URL: ?topics=/a,/b&fields=position.0,velocity.0 (fields a topic has; else its first field),
// or ?plot=/a:position.0,velocity.0&plot=/b:value.0 (what the page writes back when you click);
// &hz=N sets the plot update rate (default 20).
"use strict";

(function () {
  const query = new URLSearchParams(location.search);
  // Plot updates per second (?hz=N, 1..60): each one costs the browser a redraw, which on a
  // small machine competes with the control loop for the CPU.
  const kDataHz = Math.min(60, Math.max(1, Number(query.get("hz")) || 20));
  const kGraphPeriodMs = 1000;
  const kMaxPoints = 2000;  // per topic per window (the server decimates to this)
  const kPalette = ["#1565c0", "#c62828", "#2e7d32", "#ef6c00", "#6a1b9a", "#00838f", "#ad1457", "#4e342e"];

  const view = {
    plots: new Map(),  // topic -> plot state (see addPlot)
    paused: false,
    windowS: 10,
    samples: 0,        // points received from the server, all topics
    updates: 0,        // data answers drawn
    error: "",
  };

  const $ = (id) => document.getElementById(id);
  const el = (tag, attrs, text) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const stateClass = (s) => "state state-" + String(s).replace(/ /g, "-");

  // --- plots ----------------------------------------------------------------------------------

  // `fields`: wanted fields; `strict` false means "those of them this topic has, else its first".
  function addPlot(topic, fields, strict) {
    if (view.plots.has(topic)) return;
    const card = el("div", { class: "card", "data-topic": topic, "data-points": "0" });
    const head = el("div", { class: "card-head" });
    head.append(el("b", {}, topic));
    const info = el("span", { class: "muted" });
    const picker = el("span", { class: "fields" });
    const note = el("span", { class: "note" });
    head.append(info, picker, note);
    const plot = el("div");
    card.append(head, plot);
    $("plots").append(card);
    view.plots.set(topic, {
      topic, wanted: fields.slice(), strict, fields: null, allFields: null,
      columns: [], since: 0, t: [], y: [], chart: null,
      card, info, picker, note, plot,
    });
    $("empty").style.display = "none";
  }

  function removePlot(topic) {
    const p = view.plots.get(topic);
    if (!p) return;
    if (p.chart) p.chart.destroy();
    p.card.remove();
    view.plots.delete(topic);
    if (view.plots.size === 0) $("empty").style.display = "";
    writeUrl();
  }

  function writeUrl() {
    const q = new URLSearchParams();
    for (const p of view.plots.values()) q.append("plot", p.topic + ":" + (p.fields || p.wanted).join(","));
    if (query.has("hz")) q.set("hz", query.get("hz"));
    history.replaceState(null, "", q.toString() ? "?" + q.toString() : location.pathname);
  }

  // The first answer names the topic's fields: settle the selection and draw the checkboxes.
  function settleFields(p, all) {
    p.allFields = all;
    let f = p.strict ? p.wanted.slice() : p.wanted.filter((x) => all.includes(x));
    if (f.length === 0 && all.length) f = [all[0]];
    p.fields = f;
    p.picker.textContent = "";
    for (const name of all) {
      const box = el("input", { type: "checkbox" });
      box.checked = f.includes(name);
      box.addEventListener("change", () => {
        const chosen = all.filter((n) => (n === name ? box.checked : p.fields.includes(n)));
        p.fields = chosen;
        p.since = 0;  // refetch the window with the new columns
        writeUrl();
      });
      const label = el("label");
      label.append(box, " " + name);
      p.picker.append(label);
    }
    writeUrl();
  }

  function makeChart(p) {
    if (p.chart) p.chart.destroy();
    const width = Math.max(300, p.card.clientWidth - 16);
    const opts = {
      width, height: 240,
      scales: {
        x: {
          time: false,
          // A sliding window of fixed span; it starts at 0 while a run's first window fills.
          range: (u, min, max) => {
            if (max == null) return [0, view.windowS];
            const lo = max - view.windowS;
            return [min != null && min >= 0 && lo < 0 ? 0 : lo, max];
          },
        },
      },
      series: [{ label: "t (s)", value: (u, v) => (v == null ? "-" : v.toFixed(3)) }].concat(
        p.columns.map((f, i) => ({ label: f, stroke: kPalette[i % kPalette.length], width: 1.5 }))),
      axes: [{ label: "t (s)" }, {}],
      legend: { live: true },
    };
    p.chart = new uPlot(opts, [p.t].concat(p.y), p.plot);
  }

  const same = (a, b) => a.length === b.length && a.every((x, i) => x === b[i]);

  function applyData(answer) {
    if (answer.window_s) view.windowS = answer.window_s;
    for (const d of answer.topics) {
      const p = view.plots.get(d.topic);
      if (!p) continue;
      if (d.error) {
        p.note.textContent = d.error;
        continue;
      }
      if (!p.allFields && d.fields && d.fields.length) settleFields(p, d.fields);
      p.note.textContent = d.missing && d.missing.length ? "no field " + d.missing.join(", ") : "";
      const rate = d.rate_hz >= 0 ? d.rate_hz.toFixed(1) + " Hz" : "";
      p.info.textContent = [d.node && "from " + d.node, rate, d.state, d.lost ? d.lost + " lost" : ""]
        .filter(Boolean).join(" · ");
      const cols = d.columns || [];
      if (!same(cols, p.columns) || !p.chart) {
        p.columns = cols;
        p.t = [];
        p.y = cols.map(() => []);
        makeChart(p);
        if (!d.reset) {  // an answer for the old columns: ask again for the whole window
          p.since = 0;
          continue;
        }
      }
      if (d.reset) {
        p.t = [];
        p.y = cols.map(() => []);
      }
      p.t.push(...d.t);
      d.y.forEach((ys, i) => p.y[i].push(...ys));
      p.since = d.next;
      // Sliding window: drop what fell out of it.
      if (p.t.length) {
        const tmin = p.t[p.t.length - 1] - view.windowS;
        let k = 0;
        while (k < p.t.length && p.t[k] < tmin) ++k;
        if (k) {
          p.t.splice(0, k);
          p.y.forEach((ys) => ys.splice(0, k));
        }
      }
      view.samples += d.t.length;
      p.card.setAttribute("data-points", String(p.t.length));
      p.chart.setData([p.t].concat(p.y));
    }
    ++view.updates;
  }

  function showStatus() {
    const s = $("status");
    const st = view.error ? "error" : view.paused ? "paused" : "running";
    s.setAttribute("data-samples", String(view.samples));
    s.setAttribute("data-updates", String(view.updates));
    s.setAttribute("data-state", st);
    s.textContent = view.error ? "error: " + view.error
      : (view.paused ? "paused" : "live") + " · " + view.samples + " points received";
  }

  async function pollData() {
    const started = performance.now();
    if (!view.paused && view.plots.size) {
      const q = new URLSearchParams();
      q.set("max_points", String(kMaxPoints));
      for (const p of view.plots.values()) {
        q.append("topic", p.topic);
        const f = p.fields || p.wanted;
        q.append("fields", f.length ? f.join(",") : p.fields ? "-" : "*");
        q.append("since", String(p.since));
      }
      try {
        const r = await fetch("api/data?" + q.toString(), { cache: "no-store" });
        if (!r.ok) throw new Error("HTTP " + r.status);
        applyData(await r.json());
        view.error = "";
      } catch (e) {
        view.error = "data: " + e.message;
      }
      showStatus();
    }
    const wait = Math.max(0, 1000 / kDataHz - (performance.now() - started));
    setTimeout(pollData, wait);
  }

  // --- tables ---------------------------------------------------------------------------------

  function fillNodes(g) {
    const body = $("nodes").querySelector("tbody");
    body.textContent = "";
    const byName = new Map(g.participants.map((p) => [p.name, p]));
    const named = new Set();
    for (const n of g.nodes) {
      const p = byName.get(n.participant) || { graph: "", process: "", host: "" };
      named.add(n.participant);
      const tr = el("tr");
      tr.append(el("td", {}, n.name), el("td", {}, p.graph), el("td", {}, p.process || "(all)"),
                el("td", {}, p.host), el("td", { class: stateClass(n.state) }, n.state),
                el("td", {}, n.writes.join(", ")));
      body.append(tr);
    }
    // Participants whose node names are not known (no sample seen yet, or --lazy).
    for (const p of g.participants) {
      if (named.has(p.name) || !p.writes.length) continue;
      const tr = el("tr");
      tr.append(el("td", { class: "muted" }, "?"), el("td", {}, p.graph), el("td", {}, p.process || "(all)"),
                el("td", {}, p.host), el("td", { class: "state" }, ""), el("td", {}, p.writes.join(", ")));
      body.append(tr);
    }
    $("nodes-note").textContent = g.participants.length
      ? "Node names come from the samples' headers; a node is alive while every topic it writes is."
      : "No servoflow graph on domain " + g.domain + " yet.";
  }

  function fillTopics(g) {
    const body = $("topics").querySelector("tbody");
    body.textContent = "";
    for (const t of g.topics) {
      const tr = el("tr", { "data-topic": t.name });
      const box = el("input", { type: "checkbox" });
      box.checked = view.plots.has(t.name);
      box.addEventListener("change", () => {
        if (box.checked) {
          addPlot(t.name, [], false);
          writeUrl();
        } else {
          removePlot(t.name);
        }
      });
      const td = el("td");
      td.append(box);
      const readers = t.readers.filter((r) => !r.startsWith("servoflow/monitor/"));
      const monitors = t.readers.length - readers.length;
      tr.append(td, el("td", {}, t.name), el("td", {}, t.type), el("td", {}, t.node),
                el("td", { class: "num" + (t.watched === "continuously" ? "" : " muted"),
                           title: t.rate_age_s >= 0 ? "measured " + t.rate_age_s.toFixed(0) + " s ago" : "" },
                   t.rate_hz >= 0 ? t.rate_hz.toFixed(1) + " Hz" : "-"),
                el("td", { class: stateClass(t.state) }, t.state + (t.error ? ": " + t.error : "")),
                el("td", { class: "num" }, String(t.lost)),
                el("td", {}, t.reliable ? "reliable" : "best effort"),
                el("td", {}, readers.join(", ") + (monitors ? (readers.length ? " + " : "") + monitors + " monitor(s)" : "")));
      body.append(tr);
    }
  }

  async function pollGraph() {
    try {
      const r = await fetch("api/graph", { cache: "no-store" });
      if (!r.ok) throw new Error("HTTP " + r.status);
      const g = await r.json();
      view.windowS = g.window_s;
      $("domain").textContent = "domain " + g.domain;
      $("watch-note").textContent = {
        survey: "Topics not plotted are read 1 s out of every 10 s (servoflow view --watch all: always); "
          + "grey rates are from that sample.",
        all: "Every topic is read continuously (--watch all).",
        plotted: "Only plotted topics are read (--watch plotted): the others show no rate.",
      }[g.watch] || "";
      $("window").textContent = "(last " + g.window_s + " s)";
      fillNodes(g);
      fillTopics(g);
      if (view.error.startsWith("graph")) view.error = "";
    } catch (e) {
      view.error = "graph: " + e.message;
    }
    showStatus();
    setTimeout(pollGraph, kGraphPeriodMs);
  }

  // --- start ----------------------------------------------------------------------------------

  function readUrl() {
    const q = query;
    for (const spec of q.getAll("plot")) {
      const i = spec.indexOf(":");
      const topic = i < 0 ? spec : spec.slice(0, i);
      addPlot(topic, i < 0 ? [] : spec.slice(i + 1).split(",").filter(Boolean), i >= 0);
    }
    const fields = (q.get("fields") || "").split(",").filter(Boolean);
    for (const topic of (q.get("topics") || "").split(",").filter(Boolean)) addPlot(topic, fields, false);
  }

  $("pause").addEventListener("click", () => {
    view.paused = !view.paused;
    $("pause").textContent = view.paused ? "Resume" : "Pause";
    if (!view.paused) for (const p of view.plots.values()) p.since = 0;  // refill the window
    showStatus();
  });
  window.addEventListener("resize", () => {
    for (const p of view.plots.values())
      if (p.chart) p.chart.setSize({ width: Math.max(300, p.card.clientWidth - 16), height: 240 });
  });

  readUrl();
  showStatus();
  pollGraph();
  pollData();
})();

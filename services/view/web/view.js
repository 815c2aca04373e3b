// vigil view: draws map.json once and frame.json every 50 ms (services/view/mission_view.h says
// what each holds). Plain DOM and SVG; nothing is fetched from outside this server.
'use strict';
const NS = 'http://www.w3.org/2000/svg';
const $ = (id) => document.getElementById(id);
let map = null, unit = 1, pos = {};
const stats = { renders: [], steps: [], lags: [], lastWall: 0 };

function el(tag, attrs, parent) {
  const e = document.createElementNS(NS, tag);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}
const Y = (y) => -y;  // the scenario's y axis points up

function drawMap() {
  const pts = map.stationary.map((s) => [s.x, s.y]);
  if (map.has_base) pts.push([map.base.x, map.base.y]);
  const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
  const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  const extent = Math.max(x1 - x0, y1 - y0, 1);
  unit = extent / 100;
  const m = extent * 0.08;
  $('map').setAttribute('viewBox', `${x0 - m} ${-y1 - m} ${x1 - x0 + 2 * m} ${y1 - y0 + 2 * m}`);
  pos = { 0: [map.base.x, map.base.y] };
  for (const s of map.stationary) pos[s.id] = [s.x, s.y];
  for (const [a, b] of map.roads) {
    el('line', { class: 'road', x1: pos[a][0], y1: Y(pos[a][1]), x2: pos[b][0], y2: Y(pos[b][1]),
      'stroke-width': 0.6 * unit }, $('roads'));
  }
  if (map.has_base) {
    const g = el('g', { class: 'base', id: 'base' }, $('nodes'));
    el('rect', { x: map.base.x - 2 * unit, y: Y(map.base.y) - 2 * unit, width: 4 * unit,
      height: 4 * unit }, g);
    el('text', { x: map.base.x + 2.5 * unit, y: Y(map.base.y), 'font-size': 3 * unit }, g)
      .textContent = 'base';
  }
  for (const s of map.stationary) {
    const g = el('g', { class: 'node stationary ok', 'data-id': s.id }, $('nodes'));
    el('circle', { cx: s.x, cy: Y(s.y), r: 1.8 * unit, 'stroke-width': 0.3 * unit }, g);
    el('text', { x: s.x + 2.2 * unit, y: Y(s.y) - 1 * unit, 'font-size': 3 * unit }, g)
      .textContent = s.name || String(s.id);
    const row = document.createElement('div');
    row.className = 'slack-row';
    row.dataset.id = s.id;
    row.innerHTML = `<span class="name"></span><div class="bar"><div class="fill"></div></div>` +
      `<span class="val"></span>`;
    row.querySelector('.name').textContent = s.name || `#${s.id}`;
    $('slack').appendChild(row);
  }
  for (const a of map.agents) {
    const g = el('g', { class: 'agent', 'data-id': a.id }, $('agents'));
    const s = 2.6 * unit;
    el('path', { d: `M ${s} 0 L ${-s} ${0.7 * s} L ${-0.5 * s} 0 L ${-s} ${-0.7 * s} Z`,
      'stroke-width': 0.2 * unit, class: 'arrow' }, g);
    el('text', { x: 0, y: -3 * unit, 'font-size': 3 * unit }, g).textContent = a.name || a.id;
    el('line', { class: 'link', 'data-id': a.id, 'stroke-width': 0.4 * unit }, $('links'));
    const tr = document.createElement('tr');
    tr.dataset.id = a.id;
    tr.innerHTML = '<td></td><td class="to"></td><td class="fuel"></td><td class="refuels"></td>';
    tr.firstChild.textContent = a.name || a.id;
    document.querySelector('#agent-table tbody').appendChild(tr);
  }
  $('title').textContent = `${map.name} (${map.mission}, ${map.variant})`;
  $('steps').textContent = map.steps;
}

function render(f) {
  const now = performance.now();
  stats.renders.push(now);
  while (stats.renders.length && now - stats.renders[0] > 1000) stats.renders.shift();
  stats.steps.push([now, f.step]);
  while (stats.steps.length > 2 && now - stats.steps[0][0] > 2000) stats.steps.shift();
  if (f.live && f.wall_ns && f.wall_ns !== stats.lastWall) {
    stats.lastWall = f.wall_ns;
    // The newest sample's age when the server sent this frame (server clock: the browser's may
    // be virtual in a headless test); loopback adds about a millisecond.
    stats.lags.push((f.served_wall_ns - f.wall_ns) / 1e6);
    if (stats.lags.length > 50) stats.lags.shift();
  }
  $('step').textContent = f.step;
  $('time').textContent = f.time.toFixed(1);
  $('fps').textContent = stats.renders.length;
  const [t0, s0] = stats.steps[0];
  $('sps').textContent = now > t0 ? ((f.step - s0) * 1000 / (now - t0)).toFixed(1) : '0';
  if (stats.lags.length) {
    const sorted = [...stats.lags].sort((a, b) => a - b);
    $('lag').textContent = Math.round(sorted[Math.floor(sorted.length / 2)]);
  }
  const mode = f.live ? (f.ended ? 'ended' : 'live') : 'replay';
  $('mode').textContent = mode;
  $('mode').className = `badge ${mode}`;
  for (const a of f.agents) {
    const g = document.querySelector(`.agent[data-id="${a.id}"]`);
    if (!g) continue;
    g.setAttribute('transform', `translate(${a.x} ${Y(a.y)})`);
    g.querySelector('.arrow').setAttribute('transform', `rotate(${-a.heading * 180 / Math.PI})`);
    g.classList.toggle('dry', a.out_of_fuel);
    const link = document.querySelector(`.link[data-id="${a.id}"]`);
    const to = a.destination >= 0 ? pos[a.destination] : null;
    link.setAttribute('visibility', to ? 'visible' : 'hidden');
    if (to) {
      link.setAttribute('x1', a.x); link.setAttribute('y1', Y(a.y));
      link.setAttribute('x2', to[0]); link.setAttribute('y2', Y(to[1]));
    }
    const tr = document.querySelector(`#agent-table tr[data-id="${a.id}"]`);
    tr.querySelector('.to').textContent = a.destination >= 0 ? (a.destination || 'base') : '-';
    tr.querySelector('.fuel').textContent = a.fuel_capacity > 0
      ? `${(100 * a.fuel / a.fuel_capacity).toFixed(0)} %` : '-';
    tr.querySelector('.refuels').textContent = a.refuels;
  }
  for (const s of f.stationary) {
    const ratio = s.deadline > 0 ? s.slack / s.deadline : 0;
    const state = s.missed > 0 ? 'missed' : ratio < 0.25 ? 'low' : 'ok';
    const node = document.querySelector(`.node[data-id="${s.id}"]`);
    if (node) node.setAttribute('class', `node stationary ${state}`);
    const row = document.querySelector(`.slack-row[data-id="${s.id}"]`);
    if (!row) continue;
    row.className = `slack-row ${state}`;
    row.dataset.missed = s.missed;
    row.querySelector('.fill').style.width = `${Math.max(0, Math.min(1, ratio)) * 100}%`;
    row.querySelector('.val').textContent = `${s.slack.toFixed(1)} / ${s.deadline}`;
  }
  // The intruder where it last passed (WorldState.truth holds (node id, time) pairs).
  let d = $('intruder');
  const at = f.intruder ? pos[f.intruder.node] : null;
  if (at) {
    if (!d) d = el('path', { id: 'intruder' }, $('truth'));
    const s = 2.2 * unit, x = at[0], y = Y(at[1]);
    d.setAttribute('d', `M ${x} ${y - s} L ${x + s} ${y} L ${x} ${y + s} L ${x - s} ${y} Z`);
    d.dataset.node = f.intruder.node;
  } else if (d) {
    d.remove();
  }
  renderBelief(f.belief);
  const m = f.metrics;
  const rows = [['missed deadlines', m.missed_deadlines], ['worst slack', m.worst_slack.toFixed(2)],
    ['visits', m.visits], ['participants lost', f.lost.length]];
  if (map.mission === 'pursuit') {
    rows.push(['intruders', m.intruders], ['captured', m.captured], ['escaped', m.escaped]);
  }
  $('metrics').innerHTML = rows.map(([k, v]) => `<dt>${k}</dt><dd data-key="${k}">${v}</dd>`)
    .join('');
  const list = $('events');
  const newest = list.firstChild ? Number(list.firstChild.dataset.n) : -1;
  for (const e of f.events) {
    if (e.n <= newest) continue;
    const li = document.createElement('li');
    li.dataset.n = e.n;
    li.className = e.kind.replace(/ /g, '-');
    li.textContent = `t=${e.time.toFixed(1)} ${e.kind}` + (e.agent ? ` agent ${e.agent}` : '') +
      (e.node >= 0 ? ` node ${e.node}` : '') + (e.text ? ` ${e.text}` : '');
    list.insertBefore(li, list.firstChild);
  }
  while (list.children.length > 200) list.removeChild(list.lastChild);
  if (f.player) {
    $('controls').hidden = false;
    const seek = $('seek');
    seek.max = f.player.steps;
    if (document.activeElement !== seek) seek.value = f.player.step;
  }
}

// The pursuit authority's path belief: its most probable paths as polylines (width and opacity
// by probability relative to the most probable), the pass mass of each stationary agent as a
// disc, the latest detection as a dashed ring, and a legend.
let beliefKey = '';
function renderBelief(b) {
  const key = b ? JSON.stringify(b) : '';
  if (key === beliefKey) return;
  beliefKey = key;
  const g = $('belief');
  while (g.firstChild) g.removeChild(g.firstChild);
  $('belief-section').hidden = !b;
  const list = $('belief-paths');
  list.innerHTML = '';
  if (!b) return;
  const name = (n) => (n === 0 ? 'base' : String(n));
  stationaryMass(b, g);
  const top = b.paths.length ? b.paths[0].probability : 0;
  b.paths.forEach((p, i) => {
    const pts = p.nodes.filter((n) => pos[n]).map((n) => `${pos[n][0]},${Y(pos[n][1])}`);
    const rel = top > 0 ? p.probability / top : 0;
    el('polyline', { class: 'belief-path', points: pts.join(' '), 'data-rank': i,
      'data-probability': p.probability, 'stroke-width': (0.5 + 2.5 * rel) * unit,
      'stroke-opacity': (0.15 + 0.7 * rel).toFixed(3) }, g);
    const li = document.createElement('li');
    li.className = 'belief-path-row';
    li.textContent = `${p.probability.toFixed(3)}: ${p.nodes.map(name).join(' > ')}`;
    list.appendChild(li);
  });
  const det = b.detection_node >= 0 ? pos[b.detection_node] : null;
  if (det) {
    el('circle', { class: 'belief-detection', cx: det[0], cy: Y(det[1]), r: 3.6 * unit,
      'stroke-width': 0.5 * unit, 'data-node': b.detection_node }, g);
  }
  const shown = b.paths.reduce((s, p) => s + p.probability, 0);
  let text = `belief: ${b.path_count} paths${b.truncated ? ' (truncated)' : ''}, `;
  text += b.detection_node >= 0
    ? `detection at node ${name(b.detection_node)}, t=${b.detection_time.toFixed(1)}`
    : 'no detection';
  if (b.paths_time >= 0) {
    text += `; paths from the decision at t=${b.paths_time.toFixed(1)}`;
    if (b.origin_node >= 0) text += ` (from node ${name(b.origin_node)})`;
    text += `, top ${b.paths.length} hold ${(100 * shown).toFixed(0)} %`;
  }
  $('belief-legend').textContent = text;
}

function stationaryMass(b, g) {
  map.stationary.forEach((s, i) => {
    const mass = b.node_mass[i] || 0;
    if (mass <= 0) return;
    el('circle', { class: 'belief-mass', cx: s.x, cy: Y(s.y), r: (2 + 3 * mass) * unit,
      'fill-opacity': (0.1 + 0.4 * mass).toFixed(3), 'data-id': s.id, 'data-mass': mass }, g);
  });
}

async function control(action, value) {
  // A body (even empty) makes the request carry Content-Length, which the server requires.
  await fetch(`control?action=${action}&value=${value || 0}`, { method: 'POST', body: '' });
}
$('play').onclick = () => control('play');
$('pause').onclick = () => control('pause');
$('speed').onchange = (e) => control('speed', e.target.value);
$('seek').onchange = (e) => control('seek', e.target.value);

async function poll() {
  try {
    if (!map) {
      map = await (await fetch('map.json', { cache: 'no-store' })).json();
      drawMap();
    }
    render(await (await fetch('frame.json', { cache: 'no-store' })).json());
  } catch (err) {
    $('mode').textContent = 'disconnected';
    $('mode').className = 'badge';
  }
  setTimeout(poll, 50);
}
poll();

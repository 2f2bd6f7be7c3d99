// The operator page (docs/recording.md, "Operator page"): a Foxglove WebSocket client of the
// stack's own live-view server. It subscribes to the three JSON channels the server builds for
// it and publishes the operator's requests (with the token from the address's #token=) on
// the request channel.
'use strict';

(() => {
  const PROTOCOL = 'foxglove.websocket.v1';
  const TOPICS = {
    map: '/onestack/operator/map',
    scene: '/onestack/operator/scene',
    diagnostics: '/onestack/operator/diagnostics',
    request: '/onestack/operator/request',
  };
  const REQUEST_CHANNEL_ID = 1;
  const LEVEL_ORDER = { OK: 0, WARN: 1, STALE: 2, ERROR: 3 };
  const CLASS_COLOURS = {
    car: '#f59e0b', truck: '#f97316', bus: '#fb923c', bicycle: '#22d3ee', motorcycle: '#06b6d4',
    pedestrian: '#f472b6', animal: '#a3e635', unknown: '#9ca3af',
  };

  const token = new URLSearchParams(location.hash.slice(1)).get('token') || '';
  const $ = (id) => document.getElementById(id);
  const canvas = $('map');
  const ctx = canvas.getContext('2d');
  const decoder = new TextDecoder();
  const encoder = new TextEncoder();

  const state = {
    map: null, scene: null, diagnostics: null,
    view: { cx: 0, cy: 0, scale: 4, follow: true, centred: false },
    expanded: new Set(), selected: new Set(), pick: false,
    canPublish: false, connected: false, missionCount: 0,
  };
  let ws = null;
  let subscriptions = {};  // subscription id -> topic
  let dirty = true;

  // ---- connection -------------------------------------------------------------------------
  function setConnection(text) {
    const el = $('conn');
    el.dataset.state = text;
    el.textContent = text;
  }

  function connect() {
    ws = new WebSocket(`ws://${location.host}/`, PROTOCOL);
    ws.binaryType = 'arraybuffer';
    ws.onopen = () => { state.connected = true; setConnection('connected'); updateAccess(); };
    ws.onclose = () => {
      state.connected = false;
      state.canPublish = false;
      subscriptions = {};
      setConnection('disconnected');
      updateAccess();
      setTimeout(connect, 1000);
    };
    ws.onerror = () => {};  // onclose follows and reconnects
    ws.onmessage = (event) => {
      try {
        if (typeof event.data === 'string') onText(JSON.parse(event.data));
        else onBinary(event.data);
      } catch (e) {
        console.error('operator page: unreadable message from the server', e);
        showReply(1, `unreadable message from the server: ${e.message}`);
      }
    };
  }

  function onText(msg) {
    if (msg.op === 'serverInfo') {
      state.canPublish = (msg.capabilities || []).includes('clientPublish');
      if (state.canPublish && token) {
        ws.send(JSON.stringify({
          op: 'advertise',
          channels: [{ id: REQUEST_CHANNEL_ID, topic: TOPICS.request, encoding: 'json', schemaName: 'onestack.operator.Request' }],
        }));
      }
      updateAccess();
    } else if (msg.op === 'advertise') {
      const wanted = [TOPICS.map, TOPICS.scene, TOPICS.diagnostics];
      const subs = [];
      for (const ch of msg.channels || []) {
        if (!wanted.includes(ch.topic)) continue;
        const id = subs.length + 1;
        subscriptions[id] = ch.topic;
        subs.push({ id, channelId: ch.id });
      }
      if (subs.length) ws.send(JSON.stringify({ op: 'subscribe', subscriptions: subs }));
    } else if (msg.op === 'status') {
      showReply(msg.level, msg.message);
    }
  }

  function onBinary(buffer) {
    const view = new DataView(buffer);
    if (buffer.byteLength < 13 || view.getUint8(0) !== 1) return;  // Message Data only
    const topic = subscriptions[view.getUint32(1, true)];
    if (!topic) return;
    const data = JSON.parse(decoder.decode(new Uint8Array(buffer, 13)));
    if (topic === TOPICS.map) {
      // The same map again (a reconnect) keeps the operator's view.
      if (!state.map || state.map.source !== data.source) state.view.centred = false;
      state.map = data;
      document.body.dataset.lanelets = String(data.lanelets.length);
    } else if (topic === TOPICS.scene) {
      state.sceneAt = Date.now();
      state.scene = data;
      showScene(data);
      if (data.ego) document.body.dataset.ego = JSON.stringify([data.ego.x, data.ego.y]);
    }
    else if (topic === TOPICS.diagnostics) { state.diagnosticsAt = Date.now(); state.diagnostics = data; showDiagnostics(data); }
    dirty = true;
  }

  // ---- requests ---------------------------------------------------------------------------
  function publish(request) {
    if (!ws || ws.readyState !== WebSocket.OPEN || !state.canPublish || !token) return;
    const body = encoder.encode(JSON.stringify({ token, ...request }));
    const frame = new Uint8Array(5 + body.length);
    frame[0] = 1;  // Client Message Data
    new DataView(frame.buffer).setUint32(1, REQUEST_CHANNEL_ID, true);
    frame.set(body, 5);
    ws.send(frame);
  }

  function showReply(level, text) {
    const el = $('reply');
    el.dataset.level = String(level);
    el.textContent = text;
  }

  function updateAccess() {
    const enabled = state.connected && state.canPublish && token !== '';
    for (const b of document.querySelectorAll('button.cmd')) b.disabled = !enabled;
    $('access').textContent = !state.connected ? 'not connected'
      : !state.canPublish ? 'view only: this stack takes no commands from the page'
      : !token ? 'view only: open the address printed at start, with its #token='
      : 'commands enabled';
  }

  function goal() {
    const x = parseFloat($('goal-x').value), y = parseFloat($('goal-y').value);
    if (!Number.isFinite(x) || !Number.isFinite(y)) { showReply(2, 'enter a goal (x, y) or pick it on the map'); return null; }
    return [x, y];
  }

  function sendMission(kind) {
    const mission = state.scene && state.scene.mission;
    if (kind === 'cancel') {
      if (!mission || !mission.id) { showReply(2, 'no mission to cancel'); return; }
      publish({ mission: { id: mission.id, kind: 'cancel' } });
      return;
    }
    const g = goal();
    if (!g) return;
    if (kind === 'append') {
      if (!mission || !mission.id) { showReply(2, 'no mission to append to'); return; }
      publish({ mission: { id: mission.id, kind: 'append', goals: [g] } });
    } else {
      state.missionCount += 1;
      publish({ mission: { id: `page-${Date.now().toString(36)}-${state.missionCount}`, kind: 'new', goals: [g] } });
    }
  }

  $('pause').onclick = () => publish({ command: 'pause' });
  $('resume').onclick = () => publish({ command: 'resume' });
  $('stop').onclick = () => publish({ command: 'stop' });
  $('record-start').onclick = () => publish({ command: 'record_start' });
  $('record-stop').onclick = () => publish({ command: 'record_stop' });
  $('send').onclick = () => sendMission('new');
  $('append').onclick = () => sendMission('append');
  $('cancel').onclick = () => sendMission('cancel');
  $('pick').onclick = () => {
    state.pick = !state.pick;
    $('pick').setAttribute('aria-pressed', String(state.pick));
    canvas.classList.toggle('pick', state.pick);
  };
  $('follow').onclick = () => {
    state.view.follow = !state.view.follow;
    $('follow').setAttribute('aria-pressed', String(state.view.follow));
    dirty = true;
  };

  // ---- status panels ----------------------------------------------------------------------
  function showScene(scene) {
    const speed = $('speed');
    if (typeof scene.speed === 'number') {
      speed.dataset.value = String(scene.speed);
      speed.textContent = `${(scene.speed * 3.6).toFixed(1)} km/h`;
    }
    $('vehicle').textContent = (scene.ego && scene.ego.vehicle) || (scene.ego ? 'ego' : '–');
    const m = scene.mission;
    const st = $('mission-state');
    st.dataset.state = m ? m.state : '';
    st.textContent = m ? m.state : '–';
    $('mission').textContent = !m ? 'no mission status yet'
      : `${m.id || '(none)'}: ${m.state}, goals ${m.goals_reached}/${m.goals_total}, ${m.remaining_m.toFixed(0)} m to go`
        + (m.reason ? ` (${m.reason})` : '');
  }

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function showDiagnostics(d) {
    const overall = $('overall');
    overall.dataset.level = d.overall;
    overall.textContent = d.overall;
    const tree = $('diag');
    tree.replaceChildren();
    for (const s of d.stages) {
      // A stage with a fault opens by itself; the operator opens or closes the others.
      const open = state.expanded.has(s.stage) || LEVEL_ORDER[s.level] >= LEVEL_ORDER.STALE;
      const row = el('div', 'stage');
      row.dataset.stage = s.stage;
      row.dataset.level = s.level;
      const label = s.stage === 'generic' ? 'other components' : s.stage;
      row.append(el('span', '', `${open ? '▾' : '▸'} ${label} (${s.components.length})`), el('span', 'level', s.level));
      row.lastChild.dataset.level = s.level;
      // On mousedown: the tree is rebuilt with every summary, which can fall between a
      // click's press and release.
      row.onmousedown = () => {
        if (state.expanded.has(s.stage)) state.expanded.delete(s.stage); else state.expanded.add(s.stage);
        showDiagnostics(state.diagnostics);
      };
      tree.append(row);
      if (!open) continue;
      for (const c of s.components) {
        const comp = el('div', 'comp');
        comp.dataset.component = c.name;
        comp.dataset.level = c.level;
        comp.append(el('span', '', c.name), el('span', 'level', c.level));
        comp.lastChild.dataset.level = c.level;
        comp.onmousedown = () => {
          if (state.selected.has(c.name)) state.selected.delete(c.name); else state.selected.add(c.name);
          showDiagnostics(state.diagnostics);
        };
        tree.append(comp);
        if (c.message) tree.append(el('div', 'msg', c.message));
        if (state.selected.has(c.name)) {
          const table = el('table');
          for (const [k, v] of c.values) {
            const tr = el('tr');
            tr.append(el('td', '', k), el('td', '', v));
            table.append(tr);
          }
          tree.append(table);
        }
      }
    }
    const topics = $('topics');
    topics.replaceChildren();
    const bad = d.topics.filter((t) => t.level !== 'OK');
    topics.append(el('div', '', bad.length ? 'topics not OK:' : 'all topics OK'));
    for (const t of bad) {
      const row = el('div', '', `${t.topic} (${t.writer || 'no writer'}): ${t.level} ${t.message}`);
      row.dataset.level = t.level;
      topics.append(row);
    }
  }

  // ---- the map view -----------------------------------------------------------------------
  function resize() {
    const r = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(r.width * dpr));
    canvas.height = Math.max(1, Math.round(r.height * dpr));
    dirty = true;
  }
  window.addEventListener('resize', resize);

  const toScreen = (x, y) => {
    const v = state.view, dpr = window.devicePixelRatio || 1;
    return [canvas.width / 2 + (x - v.cx) * v.scale * dpr, canvas.height / 2 - (y - v.cy) * v.scale * dpr];
  };
  const toWorld = (px, py) => {
    const v = state.view, dpr = window.devicePixelRatio || 1;
    return [v.cx + (px * dpr - canvas.width / 2) / (v.scale * dpr), v.cy - (py * dpr - canvas.height / 2) / (v.scale * dpr)];
  };

  function path(points, close) {
    ctx.beginPath();
    points.forEach(([x, y], i) => {
      const [sx, sy] = toScreen(x, y);
      if (i === 0) ctx.moveTo(sx, sy); else ctx.lineTo(sx, sy);
    });
    if (close) ctx.closePath();
  }

  function centreOnMap() {
    if (!state.map || state.view.centred) return;
    let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    for (const l of state.map.lanelets)
      for (const [x, y] of l.left.concat(l.right)) {
        minX = Math.min(minX, x); maxX = Math.max(maxX, x); minY = Math.min(minY, y); maxY = Math.max(maxY, y);
      }
    if (!Number.isFinite(minX)) return;
    state.view.centred = true;
    state.view.cx = (minX + maxX) / 2;
    state.view.cy = (minY + maxY) / 2;
    const r = canvas.getBoundingClientRect();
    const fit = 0.9 * Math.min(r.width / (maxX - minX + 1), r.height / (maxY - minY + 1));
    // Following the ego, a closer view (about 150 m across); the wheel zooms out to the map.
    state.view.scale = Math.max(0.5, Math.min(20, state.view.follow ? Math.max(fit, r.width / 150) : fit));
  }

  function speedColour(v, vmax) {
    const f = Math.max(0, Math.min(1, v / Math.max(vmax, 1)));
    return `hsl(${Math.round(120 * f)}, 85%, 55%)`;  // red at standstill, green at the top speed
  }

  function draw() {
    requestAnimationFrame(draw);
    if (!dirty) return;
    dirty = false;
    centreOnMap();
    const scene = state.scene;
    if (state.view.follow && scene && scene.ego) {
      state.view.cx = scene.ego.x;
      state.view.cy = scene.ego.y;
    }
    const dpr = window.devicePixelRatio || 1;
    document.body.dataset.scale = String(state.view.scale);
    ctx.fillStyle = '#101215';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.lineJoin = 'round';
    if (state.map) {
      for (const a of state.map.areas) {
        path(a.outline, true);
        ctx.fillStyle = '#1c2026';
        ctx.fill();
      }
      for (const l of state.map.lanelets) {
        path(l.left.concat(l.right.slice().reverse()), true);
        ctx.fillStyle = l.subtype === 'crosswalk' ? '#3b4350' : '#2a2f36';
        ctx.fill();
      }
      ctx.strokeStyle = '#5b626c';
      ctx.lineWidth = 1 * dpr;
      for (const l of state.map.lanelets) {
        path(l.left, false); ctx.stroke();
        path(l.right, false); ctx.stroke();
      }
      ctx.strokeStyle = '#e5e7eb';
      ctx.lineWidth = 2 * dpr;
      for (const s of state.map.stop_lines) { path(s, false); ctx.stroke(); }
    }
    if (scene) {
      if (scene.area && scene.area.left.length && scene.area.right.length) {
        path(scene.area.left.concat(scene.area.right.slice().reverse()), true);
        ctx.fillStyle = 'rgba(55, 178, 108, 0.16)';
        ctx.fill();
        ctx.strokeStyle = 'rgba(55, 178, 108, 0.7)';
        ctx.lineWidth = 1.5 * dpr;
        path(scene.area.left, false); ctx.stroke();
        path(scene.area.right, false); ctx.stroke();
      }
      if (scene.trajectory && scene.trajectory.length > 1) {
        const vmax = Math.max(...scene.trajectory.map((p) => p[2]));
        ctx.lineWidth = 3 * dpr;
        for (let i = 1; i < scene.trajectory.length; i++) {
          const a = scene.trajectory[i - 1], b = scene.trajectory[i];
          path([a, b], false);
          ctx.strokeStyle = speedColour(b[2], vmax);
          ctx.stroke();
        }
      }
      for (const o of scene.objects || []) {
        const c = Math.cos(o.yaw), s = Math.sin(o.yaw), hl = o.length / 2, hw = o.width / 2;
        const corners = [[hl, hw], [hl, -hw], [-hl, -hw], [-hl, hw]].map(([dx, dy]) => [o.x + c * dx - s * dy, o.y + s * dx + c * dy]);
        path(corners, true);
        ctx.fillStyle = CLASS_COLOURS[o.class] || CLASS_COLOURS.unknown;
        ctx.globalAlpha = 0.8;
        ctx.fill();
        ctx.globalAlpha = 1;
        if (o.prediction && o.prediction.length > 1) {
          ctx.setLineDash([4 * dpr, 4 * dpr]);
          ctx.strokeStyle = CLASS_COLOURS[o.class] || CLASS_COLOURS.unknown;
          ctx.lineWidth = 1.5 * dpr;
          path([[o.x, o.y]].concat(o.prediction), false);
          ctx.stroke();
          ctx.setLineDash([]);
        }
        const [sx, sy] = toScreen(o.x, o.y);
        ctx.fillStyle = '#e4e6ea';
        ctx.font = `${11 * dpr}px sans-serif`;
        ctx.fillText(`${o.class} ${o.id}`, sx + 8 * dpr, sy - 8 * dpr);
      }
      if (scene.goal) {
        const [gx, gy] = toScreen(scene.goal[0], scene.goal[1]);
        ctx.strokeStyle = '#e5484d';
        ctx.lineWidth = 3 * dpr;
        ctx.beginPath();
        ctx.arc(gx, gy, 7 * dpr, 0, 2 * Math.PI);
        ctx.stroke();
      }
      if (scene.ego) {
        const e = scene.ego;
        if (e.footprint) {
          path(e.footprint, true);
          ctx.fillStyle = '#3b82f6';
          ctx.fill();
          ctx.strokeStyle = '#bfdbfe';
          ctx.lineWidth = 1.5 * dpr;
          ctx.stroke();
        }
        // The heading, from the reference point.
        const [sx, sy] = toScreen(e.x, e.y);
        const len = 14 * dpr;
        ctx.strokeStyle = '#ffffff';
        ctx.lineWidth = 2 * dpr;
        ctx.beginPath();
        ctx.moveTo(sx, sy);
        ctx.lineTo(sx + len * Math.cos(e.yaw), sy - len * Math.sin(e.yaw));
        ctx.stroke();
      }
    }
  }

  // Drag pans (and stops following), the wheel zooms, a click in pick mode sets the goal.
  let drag = null;
  canvas.addEventListener('mousedown', (e) => { drag = { x: e.clientX, y: e.clientY, moved: false }; });
  window.addEventListener('mouseup', (e) => {
    if (drag && !drag.moved && state.pick) {
      const r = canvas.getBoundingClientRect();
      const [x, y] = toWorld(e.clientX - r.left, e.clientY - r.top);
      $('goal-x').value = x.toFixed(1);
      $('goal-y').value = y.toFixed(1);
      $('pick').click();
    }
    drag = null;
  });
  canvas.addEventListener('mousemove', (e) => {
    const r = canvas.getBoundingClientRect();
    const [x, y] = toWorld(e.clientX - r.left, e.clientY - r.top);
    $('cursor').textContent = `x ${x.toFixed(1)}  y ${y.toFixed(1)}`;
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
    if (!drag.moved) return;
    state.view.follow = false;
    $('follow').setAttribute('aria-pressed', 'false');
    state.view.cx -= dx / state.view.scale;
    state.view.cy += dy / state.view.scale;
    drag.x = e.clientX;
    drag.y = e.clientY;
    dirty = true;
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    state.view.scale = Math.max(0.2, Math.min(60, state.view.scale * (e.deltaY < 0 ? 1.2 : 1 / 1.2)));
    dirty = true;
  }, { passive: false });

  // Data that stop coming are not shown as current: the badge says so and the page greys out
  // (the scene comes at least once a second while the stack runs, the summary at its rate).
  setInterval(() => {
    if (!state.connected) { document.body.classList.add('stale'); return; }
    const now = Date.now();
    const stale = !state.sceneAt || now - state.sceneAt > 1500 || (state.diagnosticsAt && now - state.diagnosticsAt > 5000);
    document.body.classList.toggle('stale', stale);
    setConnection(stale ? 'stale' : 'connected');
  }, 500);

  resize();
  updateAccess();
  connect();
  requestAnimationFrame(draw);
})();

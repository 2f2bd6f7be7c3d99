// The operator page in headless Chromium against a running stack (tests/test_operator_page.cpp):
//   node page_test.js CHROMIUM PORT TOKEN FAULT_FILE GOAL_X GOAL_Y [SCREENSHOT_DIR]
// It loads the page with the printed token, sends a mission from it, pauses and resumes the
// vehicle, checks that a wrong token and a missing one command nothing, then creates
// FAULT_FILE (the stack's example_thrower named "faulty" fails once it exists) and measures
// how long the component's row takes to turn red. Prints one JSON line; exit 0 when every
// check held.
'use strict';
const fs = require('fs');
const path = require('path');
const { chromium } = require('playwright-core');
const WebSocket = require('ws');

const [chromiumPath, port, token, faultFile, goalX, goalY, shots] = process.argv.slice(2);
const base = `http://127.0.0.1:${port}/`;
const result = { checks: [], console_errors: [] };
let failed = false;
function check(name, ok, detail) {
  result.checks.push({ name, ok: !!ok, detail });
  if (!ok) failed = true;
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function speed(page) {
  const v = await page.getAttribute('#speed', 'data-value');
  return v === null || v === '' ? NaN : parseFloat(v);
}
// Polls the page's shown speed until `pred` holds or `ms` pass; the last speed seen.
async function waitSpeed(page, pred, ms) {
  const end = Date.now() + ms;
  let v = NaN;
  while (Date.now() < end) {
    v = await speed(page);
    if (pred(v)) return { ok: true, v };
    await sleep(100);
  }
  return { ok: false, v };
}

// The guard's row on the page (its stage opened once; the page keeps it open): its level and
// its status line ('' when it reports none).
async function guardRow(page) {
  return page.evaluate(() => {
    const row = document.querySelector('.comp[data-component="guard"]');
    if (!row) return null;
    const next = row.nextElementSibling;
    return { level: row.dataset.level, message: next && next.classList.contains('msg') ? next.textContent : '' };
  });
}

async function open(browser, hash) {
  const page = await browser.newPage({ viewport: { width: 1440, height: 860 } });
  page.on('console', (m) => { if (m.type() === 'error') result.console_errors.push(`${hash}: ${m.text()}`); });
  page.on('pageerror', (e) => result.console_errors.push(`${hash}: ${e.message}`));
  await page.goto(base + hash, { waitUntil: 'load' });
  return page;
}

// The request channel at the protocol level (what the page does not send): each bad
// message gets its error status, the connection stays, and a burst beyond the 16 waiting
// requests is refused as busy.
async function protocolChecks() {
  const ws = new WebSocket(`ws://127.0.0.1:${port}/`, 'foxglove.websocket.v1');
  const statuses = [];
  let waiting = null;
  ws.on('message', (data, binary) => {
    if (binary) return;
    const m = JSON.parse(data.toString());
    if (m.op === 'status') { statuses.push(m); if (waiting) waiting(); }
  });
  await new Promise((ok, fail) => { ws.once('open', ok); ws.once('error', fail); });
  const next = (n) => new Promise((ok) => {
    const want = statuses.length + n;
    let timer = null;
    const finish = () => { clearTimeout(timer); waiting = null; ok(statuses.slice(want - n)); };
    const done = () => { if (statuses.length >= want) finish(); };
    waiting = done;
    timer = setTimeout(finish, 3000);
    done();
  });
  const frame = (channel, text, opcode = 1) => {
    const body = Buffer.from(text);
    const head = Buffer.alloc(5);
    head[0] = opcode;
    head.writeUInt32LE(channel, 1);
    return Buffer.concat([head, body]);
  };
  const text = async (obj) => { ws.send(JSON.stringify(obj)); return (await next(1))[0]; };
  const bin = async (buf) => { ws.send(buf); return (await next(1))[0]; };
  let r = await text({ op: 'advertise', channels: [{ id: 3, topic: '/control/command', encoding: 'json', schemaName: 'x' }] });
  check('a client may not publish on another topic', r && r.level === 2 && /clients publish only JSON on/.test(r.message), r);
  r = await text({ op: 'advertise', channels: [{ id: 3, topic: '/onestack/operator/request', encoding: 'cdr', schemaName: 'x' }] });
  check('nor in another encoding', r && r.level === 2 && /\(cdr\)/.test(r.message), r);
  const nine = Array.from({ length: 9 }, (_, i) => ({ id: 10 + i, topic: '/onestack/operator/request', encoding: 'json', schemaName: 'x' }));
  r = await text({ op: 'advertise', channels: nine });
  check('at most 8 channels per client', r && r.level === 2 && /at most 8 channels/.test(r.message), r);
  r = await bin(frame(99, '{}'));
  check('a message on a channel not advertised is refused', r && r.level === 2 && /no client channel 99/.test(r.message), r);
  r = await bin(frame(10, '{}', 2));
  check('a binary message of another opcode is refused', r && r.level === 2 && /opcode 1/.test(r.message), r);
  r = await bin(frame(10, JSON.stringify({ command: 'pause' })));
  check('a request without the token is refused', r && r.message === 'refused: no token (the one printed at start)', r);
  r = await bin(frame(10, 'pause please'));
  check('a request that is not JSON is refused', r && r.message === 'refused: a request is a JSON object', r);
  r = await bin(frame(10, JSON.stringify({ token, mission: { id: 'x', goals: [[1, 'north']] } })));
  check('a mission with a bad goal is refused, naming it', r && r.message === 'refused: mission.goals[0]: finite numbers', r);
  // A burst of recorder commands (nothing records here, the guards ignore them): 8 at once
  // (what the consumers' queues hold), then 4 a second.
  await sleep(2100);  // the budget refills from the page's earlier requests
  const burst = frame(10, JSON.stringify({ token, command: 'record_stop' }));
  for (let i = 0; i < 200; i++) ws.send(burst);
  const replies = await next(200);
  const busy = replies.filter((m) => /busy/.test(m.message)).length;
  const accepted = replies.filter((m) => m.level === 0).length;
  check('a burst is taken up to the consumers\' queue depth (8), the rest refused as busy',
    replies.length === 200 && accepted >= 8 && accepted <= 9 && busy + accepted === 200, { busy, accepted, n: replies.length });
  await sleep(600);
  r = await bin(frame(10, JSON.stringify({ token, command: 'record_stop' })));
  check('the connection stays and is served after all that', r && r.level === 0, r);
  ws.close();
}

(async () => {
  const browser = await chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
  });
  try {
    const page = await open(browser, `#token=${token}`);
    await page.waitForSelector('#conn[data-state="connected"]', { timeout: 10000 });
    await page.waitForSelector('.stage[data-stage="planner"]', { timeout: 10000 });
    await page.waitForFunction(() => document.body.dataset.lanelets > 0, null, { timeout: 10000 });
    check('the page connects, draws the map and shows the diagnostics tree', true);
    check('commands are enabled with the printed token', !(await page.isDisabled('#pause')));
    await page.click('.stage[data-stage="guard"]');  // details on click
    await page.waitForSelector('.comp[data-component="guard"]', { timeout: 3000 });

    // A goal picked on the map: pick mode, a click 120 px right of and 60 px above the view's
    // centre (the ego, followed): the point so many metres from the ego at the view's scale.
    await page.click('#pick');
    const box = await page.locator('#map').boundingBox();
    await page.mouse.click(box.x + box.width / 2 + 120, box.y + box.height / 2 - 60);
    const picked = [parseFloat(await page.inputValue('#goal-x')), parseFloat(await page.inputValue('#goal-y'))];
    const ego = await page.evaluate(() => JSON.parse(document.body.dataset.ego || 'null'));
    const scale = parseFloat(await page.evaluate(() => document.body.dataset.scale));
    const expected = ego && [ego[0] + 120 / scale, ego[1] + 60 / scale];
    check('a click in pick mode puts the map point under it into the goal',
      ego && Math.hypot(picked[0] - expected[0], picked[1] - expected[1]) < 0.5, { picked, expected, scale });

    // A mission from the page: the vehicle drives off.
    await page.fill('#goal-x', goalX);
    await page.fill('#goal-y', goalY);
    await page.click('#send');
    await page.waitForSelector('#reply[data-level="0"]', { timeout: 5000 });
    const driving = await waitSpeed(page, (v) => v > 3.0, 30000);
    check('a mission sent from the page makes the vehicle drive', driving.ok, { speed: driving.v,
      reply: await page.textContent('#reply'), mission: await page.textContent('#mission') });
    if (shots) await page.screenshot({ path: path.join(shots, 'operator_page.png') });

    // A wrong token and none: refused or not offered, and the vehicle keeps going.
    const wrong = await open(browser, '#token=0123456789abcdef0123456789abcdef');
    await wrong.waitForSelector('#conn[data-state="connected"]', { timeout: 10000 });
    await wrong.click('#pause');
    await wrong.waitForSelector('#reply[data-level="2"]', { timeout: 5000 });
    const wrongReply = await wrong.textContent('#reply');
    check('a wrong token is refused, naming the reason', /wrong token/.test(wrongReply), wrongReply);
    const none = await open(browser, '');
    await none.waitForSelector('#conn[data-state="connected"]', { timeout: 10000 });
    check('without a token the command buttons are disabled', await none.isDisabled('#pause'));
    await sleep(1500);
    const notHeld = await guardRow(page);
    check('the refused pause holds nothing', notHeld && notHeld.level === 'OK' && !/operator/.test(notHeld.message), notHeld);
    await wrong.close();
    await none.close();

    // Pause from the page: the vehicle comes to a standstill and stays there; resume drives on.
    const before = await waitSpeed(page, (v) => v > 2.0, 15000);
    check('the vehicle drives before the pause', before.ok, { speed: before.v });
    await page.click('#pause');
    const stopped = await waitSpeed(page, (v) => Math.abs(v) < 0.05, 15000);
    const holding = await guardRow(page);
    check('a pause from the page stops the vehicle: the guard holds it',
      stopped.ok && holding && /operator pause: holding the vehicle/.test(holding.message), { speed: stopped.v, guard: holding });
    await sleep(1500);
    const held = await speed(page);
    check('the paused vehicle stays stopped', Math.abs(held) < 0.05, { speed: held });
    await page.click('#resume');
    const resumed = await waitSpeed(page, (v) => v > 1.0, 15000);
    check('resume from the page drives on', resumed.ok, { speed: resumed.v });

    // A component fails in the running stack: its row turns red.
    const row = '.comp[data-component="faulty"]';
    await page.waitForSelector(`${row}, .stage[data-stage="generic"]`, { timeout: 5000 });
    const t0 = Date.now();
    fs.writeFileSync(faultFile, 'fail\n');
    let latency = NaN;
    try {
      await page.waitForSelector(`${row}[data-level="ERROR"]`, { timeout: 5000, state: 'attached' });
      latency = Date.now() - t0;
    } catch (e) { /* latency stays NaN */ }
    const colour = await page.evaluate((sel) => {
      const e = document.querySelector(sel);
      return e ? getComputedStyle(e).borderLeftColor : null;
    }, row);
    result.fault_to_red_ms = latency;
    check('a failing component turns its row red within a second', latency <= 1000 && colour === 'rgb(229, 72, 77)',
      { latency_ms: latency, border: colour });
    const stageLevel = await page.getAttribute('.stage[data-stage="generic"]', 'data-level');
    check('its stage row shows the worst level', stageLevel === 'ERROR', stageLevel);
    await page.click(row);  // details on click
    const details = await page.locator(`${row} + .msg`).textContent().catch(() => '');
    check('the row opens to its message and values', /deliberate failure/.test(details) &&
      (await page.locator('.tree table').count()) > 0, details);
    if (shots) await page.screenshot({ path: path.join(shots, 'operator_page_fault.png') });
    await protocolChecks();
    const reply = await page.textContent('#reply');
    check('the page read every message it got', !/unreadable/.test(reply), reply);
    check('no console error on any page', result.console_errors.length === 0, result.console_errors);
  } catch (e) {
    check('the browser session ran to its end', false, String(e && e.stack || e));
  } finally {
    await browser.close();
  }
  console.log(JSON.stringify(result));
  process.exit(failed ? 1 : 0);
})();

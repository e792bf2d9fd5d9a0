// hoplite studio in a real browser: Debian's chromium driven by playwright-core
// (tests/studio/test_browser.py installs it and starts the studio). One case per run:
//   node browser.mjs CASE   (environment: STUDIO_URL, STUDIO_ARTIFACTS, STUDIO_NODE_MODULES,
//                            CHROMIUM)
// Prints "RESULT {json}" lines for the Python side and exits non-zero on a failed check.
import { createRequire } from "module";
import path from "path";

const require = createRequire(path.join(process.env.STUDIO_NODE_MODULES, "package.json"));
const { chromium } = require("playwright-core");

const URL = process.env.STUDIO_URL;
const ART = process.env.STUDIO_ARTIFACTS;

function check(cond, what) {
  if (!cond) throw new Error("FAILED: " + what);
  console.log("ok:", what);
}
function result(obj) { console.log("RESULT " + JSON.stringify(obj)); }

async function launch() {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  return { browser, page, errors };
}

async function open(page, query = "") {
  await page.goto(URL + query);
  await page.waitForSelector("body[data-ready]", { timeout: 15000 });
}

async function openModel(page, file) {
  await page.evaluate(() => { delete document.body.dataset.opened; });
  await page.selectOption("#files", file);
  await page.waitForFunction((f) => document.body.dataset.opened === f, file, { timeout: 15000 });
}

async function idle(page) {
  await page.waitForFunction(() => document.body.dataset.pending === "0", null, { timeout: 30000 });
}

async function centre(page, sel) {
  await idle(page);
  const b = await page.locator(sel).first().boundingBox();
  if (!b) throw new Error("not on the page: " + sel);
  return { x: b.x + b.width / 2, y: b.y + b.height / 2 };
}

// Drag a type from the palette to (x, y) of the canvas (page px from its top-left).
async function placeFromPalette(page, type, x, y) {
  await page.fill("#search", type);
  const from = await centre(page, `#types li[data-type="${type}"]`);
  const c = await page.locator("#canvas").boundingBox();
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move((from.x + c.x + x) / 2, (from.y + c.y + y) / 2, { steps: 4 });
  await page.mouse.move(c.x + x, c.y + y, { steps: 4 });
  await page.mouse.up();
  await idle(page);
}

async function dragPort(page, from, to) {
  const a = await centre(page, `circle.pin[data-end="${from}"]`);
  const b = await centre(page, to.startsWith("blk:") ? `g.blk[data-name="${to.slice(4)}"] rect.hit`
    : `circle.pin[data-end="${to}"]`);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move((a.x + b.x) / 2, (a.y + b.y) / 2 + 7, { steps: 5 });
  await page.mouse.move(b.x, b.y, { steps: 5 });
  await page.mouse.up();
  await idle(page);
}

async function select(page, name) {
  const p = await centre(page, `g.blk[data-name="${name}"] text.cname`);
  await page.mouse.click(p.x, p.y);
  await page.waitForFunction((n) => document.getElementById("props-title").textContent === n, name);
}

async function setField(page, sel, value) {
  await page.fill(sel, value);
  await page.press(sel, "Enter");
  await idle(page);
}

async function rename(page, from, to) {
  await select(page, from);
  await setField(page, '#props-body input[data-field="name"]', to);
  await page.waitForSelector(`g.blk[data-name="${to}"]`);
}

async function setParam(page, comp, param, value) {
  await select(page, comp);
  await setField(page, `#props-body input[data-param="${param}"]`, value);
}

async function addSystemParam(page, name, value) {
  await page.click("#canvas", { position: { x: 5, y: 5 } });
  await page.waitForFunction(() => document.getElementById("props-title").textContent === "Model");
  const nn = page.locator('#props-body input[placeholder="new name"]');
  await nn.fill(name);
  await page.locator('#props-body input[placeholder="value"]').fill(value);
  await page.locator("#props-body button", { hasText: "+" }).click();
  await page.waitForSelector(`#props-body input[data-param="${name}"]`);
}

async function wires(page) { return page.locator("#wires path.wire").count(); }

async function run(page) {
  const before = await page.evaluate(() => document.body.dataset.lastRun || "");
  await page.click("#run");
  await page.waitForFunction((b) => (document.body.dataset.lastRun || "") !== b, before,
    { timeout: 120000 });
}

// The block rectangles (screen px) of the shown system: none may overlap another.
async function blockBoxes(page) {
  return page.evaluate(() => [...document.querySelectorAll("#blocks g.blk")].map((g) => {
    const r = g.querySelector("rect.hit").getBoundingClientRect();
    return { name: g.dataset.name, x: r.x + 3, y: r.y + 3, w: r.width - 6, h: r.height - 6 };
  }));
}
function overlaps(boxes) {
  const out = [];
  for (let i = 0; i < boxes.length; i++)
    for (let j = i + 1; j < boxes.length; j++) {
      const a = boxes[i], b = boxes[j];
      if (a.x < b.x + b.w - 0.5 && b.x < a.x + a.w - 0.5 && a.y < b.y + b.h - 0.5 &&
        b.y < a.y + a.h - 0.5) out.push(a.name + " / " + b.name);
    }
  return out;
}

// ------------------------------------------------------------------ cases ----

const cases = {};

// From an empty canvas, the step-response circuit by mouse; run; read the gauge; save.
cases.build_step = async ({ page }) => {
  await open(page);
  await page.click("#new");
  const parts = [["signal.step", 120, 260, "command"],
    ["hydraulic.pressure_source", 260, 260, "supply"],
    ["hydraulic.laminar_orifice", 400, 260, "orifice"],
    ["hydraulic.volume_multiport", 560, 260, "chamber"],
    ["hydraulic.pressure_sensor", 560, 110, "gauge"]];
  for (const [type, x, y] of parts) await placeFromPalette(page, type, x, y);
  check(await page.locator("#blocks g.blk").count() === 5, "five components placed by dragging");
  const names = await page.evaluate(() => [...document.querySelectorAll("#blocks g.blk")]
    .map((g) => g.dataset.name));
  for (let i = 0; i < parts.length; i++) await rename(page, names[i], parts[i][3]);
  // the step's output to the source's pressure: let go on the block, choose "p"
  await dragPort(page, "command.out", "blk:supply");
  await page.click('#chooser button[data-port="p"]');
  await page.waitForFunction(() => document.querySelectorAll("#wires path.wire").length === 1);
  await dragPort(page, "supply.P1", "orifice.P1");
  await page.waitForFunction(() => document.querySelectorAll("#wires path.wire").length === 2);
  await dragPort(page, "orifice.P2", "chamber.P1");
  await page.waitForFunction(() => document.querySelectorAll("#wires path.wire").length === 3);
  await dragPort(page, "gauge.P1", "orifice.P2");
  await page.waitForFunction(() => document.querySelectorAll("#wires path.wire").length === 4);
  check(true, "four connections made by dragging between ports");
  for (const [n, v] of [["p_supply", "100 bar"], ["volume", "1 L"], ["bulk", "1e9 Pa"],
    ["kc", "1e-11"]]) await addSystemParam(page, n, v);
  await setParam(page, "command", "y_0", "1e5");
  await setParam(page, "command", "y_A", "p_supply - 1 bar");
  await setParam(page, "command", "t_step", "0.05");
  await setParam(page, "orifice", "Kc", "kc");
  await setParam(page, "chamber", "V", "volume");
  await setParam(page, "chamber", "beta_e", "bulk");
  await page.click("#canvas", { position: { x: 5, y: 5 } });
  await page.waitForFunction(() => document.getElementById("props-title").textContent === "Model");
  await setField(page, '#props-body input[data-field]', "step-response");
  await page.click("#canvas", { position: { x: 5, y: 5 } });
  for (const [k, v] of [["stop", "0.6"], ["step", "1e-4"], ["samples", "601"]])
    await setField(page, `#props-body input[data-sim="${k}"]`, v);
  await page.fill("#logs", "gauge.out\norifice.P2.q\ncommand.out");
  await page.locator("#logs").blur();
  await page.click("#check");
  await page.waitForFunction(() => /check: no problems/.test(document.getElementById("messages").textContent));
  check(true, "the built circuit checks without problems");
  await run(page);
  const gauge = await page.locator('#readout .value[data-var="gauge.out"]').first().textContent();
  console.log("readout:", gauge);
  check(/= 99\.6 bar$/.test(gauge.trim()), "the final gauge pressure on the page reads 99.6 bar");
  await page.screenshot({ path: path.join(ART, "build_step.png") });
  await page.fill("#savepath", "built.xml");
  await page.click("#save");
  await page.waitForFunction(() => document.body.dataset.saved === "built.xml");
  result({ saved: "built.xml", readout: gauge.trim() });
};

async function openAndCheck(page, file, shot) {
  const t0 = Date.now();
  await openModel(page, file);
  const ms = Date.now() - t0;
  const model = await page.evaluate(() => {
    const s = window.__studio_doc ? window.__studio_doc() : null;
    return s;
  });
  const boxes = await blockBoxes(page);
  const expected = await page.evaluate(() => document.body.dataset.nblocks);
  const bad = overlaps(boxes);
  console.log(`${file}: ${boxes.length} blocks, opened in ${ms} ms, overlaps: ${bad.join(", ") || "none"}`);
  check(boxes.length > 0 && String(boxes.length) === expected, `${file}: every component drawn (${boxes.length})`);
  check(bad.length === 0, `${file}: no two blocks overlap`);
  const inside = await page.evaluate(() => {
    const r = document.getElementById("canvas").getBoundingClientRect();
    return [...document.querySelectorAll("#blocks g.blk rect.hit")].every((e) => {
      const b = e.getBoundingClientRect();
      return b.left >= r.left - 1 && b.right <= r.right + 1 && b.top >= r.top - 1 && b.bottom <= r.bottom + 1;
    });
  });
  check(inside, `${file}: the whole diagram is in view`);
  await page.screenshot({ path: path.join(ART, shot) });
  void model;
  return ms;
}

// Forklift, telehandler and Hopsan's Position Servo: every component drawn, no overlaps.
cases.open_models = async ({ page }) => {
  await open(page);
  await openAndCheck(page, "forklift-steering/model.xml", "forklift.png");
  await openAndCheck(page, "telehandler/model.xml", "telehandler.png");
  await openAndCheck(page, "position-servo/model.hmf", "position-servo.png");
  // subsystems: enter and leave
  await openModel(page, "sub-system-example/model.hmf");
  const sub = await page.evaluate(() => document.body.dataset.subsystems || "");
  check(sub.length > 0, "the Hopsan subsystem example has subsystems: " + sub);
  const first = sub.split(",")[0];
  const p = await centre(page, `g.blk[data-name="${first}"] rect.hit`);
  await page.mouse.dblclick(p.x, p.y);
  await page.waitForFunction((n) => document.getElementById("crumbs").textContent.includes(n), first);
  const inner = await blockBoxes(page);
  check(inner.length > 0 && overlaps(inner).length === 0, `inside subsystem ${first}: ${inner.length} blocks drawn, no overlaps`);
  await page.screenshot({ path: path.join(ART, "subsystem.png") });
  await page.locator("#crumbs button").first().click();
  await page.waitForSelector(`g.blk[data-name="${first}"]`);
  check(true, "left the subsystem back to the model");
};

// A Q-Q connection is refused with the library's message.
cases.qq_refused = async ({ page, errors }) => {
  await open(page);
  await page.click("#new");
  await placeFromPalette(page, "hydraulic.laminar_orifice", 200, 200);
  await placeFromPalette(page, "hydraulic.laminar_orifice", 420, 200);
  await dragPort(page, "laminar_orifice.P2", "laminar_orifice_1.P1");
  await page.waitForSelector("#toast:not([hidden])");
  const msg = await page.locator("#toast").textContent();
  console.log("toast:", msg);
  check(/Q-Q connection: .*both Q \(resistive\) ports/.test(msg), "the Q-Q connection is refused with its message");
  check(await wires(page) === 0, "no wire was added");
  const line = await page.locator("#messages .error").first().textContent();
  check(line.includes("Q-Q connection"), "the message is in the messages panel too: " + line);
  // a connection that is right is taken
  await placeFromPalette(page, "hydraulic.volume", 310, 330);
  await dragPort(page, "laminar_orifice.P2", "volume.P1");
  await page.waitForFunction(() => document.querySelectorAll("#wires path.wire").length === 1);
  check(true, "a Q-C connection is taken");
  void errors;
};

// A wrong unit in a parameter is shown on its field.
cases.wrong_unit = async ({ page }) => {
  await open(page);
  await page.click("#new");
  await placeFromPalette(page, "hydraulic.volume", 300, 200);
  await setParam(page, "volume", "V", "1 bar");
  const field = page.locator('#props-body input[data-param="V"]');
  await page.waitForFunction(() => document.querySelector('#props-body input[data-param="V"]').classList.contains("bad"));
  const err = await page.locator('#props-body .err[data-err-for="V"]').textContent();
  console.log("field message:", err);
  check(/unit/i.test(err) && err.includes("bar"), "the wrong unit is shown on the V field");
  check(await page.locator('g.blk[data-name="volume"].bad').count() === 1, "the component is marked");
  await setParam(page, "volume", "V", "1 L");
  await page.waitForFunction(() => !document.querySelector('#props-body input[data-param="V"]').classList.contains("bad"));
  check(true, "a right unit clears the field");
  void field;
};

// Hopsan's Load Sensing System opens in under a second: from choosing it in the list to
// its diagram painted, by the page's own clock (the driver's round trips to the browser
// are not what a user waits for; they are printed too).
cases.lss_open = async ({ page }) => {
  await open(page);
  const inPage = [], driver = [], server = [];
  for (let i = 0; i < 3; i++) {
    await openModel(page, "position-servo/model.hmf");
    const t0 = Date.now();
    await openModel(page, "load-sensing-system/model.hmf");
    driver.push(Date.now() - t0);
    inPage.push(Math.round(await page.evaluate(() => +document.body.dataset.openMs)));
    server.push(Math.round(await page.evaluate(() => +document.body.dataset.serverMs)));
  }
  const med = (a) => [...a].sort((x, y) => x - y)[1];
  console.log("open LSS, ms: in the page", inPage.join(", "), "| of it in the server", server.join(", "),
    "| driver round trip", driver.join(", "));
  result({ lss_open_ms: inPage, server_ms: server, driver_ms: driver, median: med(inPage) });
  check(med(inPage) < 1000, `the Load Sensing System opens in under 1 s (median ${med(inPage)} ms)`);
  const boxes = await blockBoxes(page);
  check(overlaps(boxes).length === 0, `LSS: ${boxes.length} blocks, no overlaps`);
  await page.screenshot({ path: path.join(ART, "load-sensing-system.png") });
};

// During a 300,000-step run the page keeps responding: selections answered while it runs.
cases.responsive = async ({ page }) => {
  await open(page);
  await openModel(page, "telehandler/model.xml");
  await page.click("#canvas", { position: { x: 5, y: 5 } });
  await setField(page, '#props-body input[data-sim="stop"]', "30");
  const names = await page.evaluate(() => [...document.querySelectorAll("#blocks g.blk")].slice(0, 6).map((g) => g.dataset.name));
  await page.click("#run");
  await page.waitForFunction(() => document.body.dataset.running && document.getElementById("progress").value > 0,
    null, { timeout: 30000 });
  // the page's own clock: from the press on a block to its properties shown, and the
  // longest gap of a 10 ms timer (the page's event loop kept turning)
  await page.evaluate(() => {
    window.__gaps = [];
    let last = performance.now();
    window.__tick = setInterval(() => { const t = performance.now(); window.__gaps.push(t - last); last = t; }, 10);
  });
  const lat = [], inPage = [];
  let during = 0;
  for (let i = 0; i < 12; i++) {
    const n = names[i % names.length];
    const p = await centre(page, `g.blk[data-name="${n}"] text.cname`);
    const t0 = Date.now();
    await page.evaluate(() => { window.__t0 = performance.now(); });
    await page.mouse.click(p.x, p.y);
    const ms = await page.evaluate((nm) => new Promise((res) => {
      const f = () => document.getElementById("props-title").textContent === nm
        ? res(performance.now() - window.__t0) : requestAnimationFrame(f);
      f();
    }), n);
    lat.push(Date.now() - t0);
    inPage.push(Math.round(ms));
    if (await page.evaluate(() => !!document.body.dataset.running)) during++;
    await page.waitForTimeout(40);
  }
  const gaps = await page.evaluate(() => { clearInterval(window.__tick); return window.__gaps; });
  const maxGap = Math.round(Math.max(...gaps));
  const steps = await page.evaluate(() => document.getElementById("progress").value);
  await page.waitForFunction(() => !document.body.dataset.running, null, { timeout: 120000 });
  const status = await page.locator("#status").textContent();
  lat.sort((a, b) => a - b);
  inPage.sort((a, b) => a - b);
  console.log("select latency during the run, ms (driver):", lat.join(", "), "| in the page:",
    inPage.join(", "), "| longest event-loop gap:", maxGap, "| answered while running:", during,
    "| status:", status);
  result({ latency_ms: lat, in_page_ms: inPage, max_gap_ms: maxGap, during, status });
  check(during >= 6, `at least 6 of 12 selections were answered while the run went on (${during})`);
  check(inPage[6] < 150, `a selection is shown in under 150 ms (median ${inPage[6]} ms in the page)`);
  check(inPage[inPage.length - 1] < 1000 && maxGap < 1000,
    `no answer took a second (slowest ${inPage[inPage.length - 1]} ms, event-loop gap ${maxGap} ms)`);
  check(/done/.test(status), "the run finished: " + status);
  const steps_total = await page.evaluate(() => document.body.dataset.lastSteps);
  check(steps_total === "300000", "the run had 300,000 steps: " + steps_total);
  void steps;
};

// Place, move, multi-select, copy and paste, delete, undo and redo.
cases.editing = async ({ page }) => {
  await open(page);
  await page.click("#new");
  await placeFromPalette(page, "hydraulic.volume", 200, 200);
  await placeFromPalette(page, "hydraulic.laminar_orifice", 360, 200);
  const count = () => page.locator("#blocks g.blk").count();
  check(await count() === 2, "two placed");
  const before = await centre(page, 'g.blk[data-name="volume"] text.cname');
  const c = await page.locator("#canvas").boundingBox();
  await page.mouse.move(before.x, before.y);
  await page.mouse.down();
  await page.mouse.move(before.x + 60, before.y + 80, { steps: 5 });
  await page.mouse.up();
  const after = await centre(page, 'g.blk[data-name="volume"] text.cname');
  check(Math.abs(after.x - before.x - 60) < 3 && Math.abs(after.y - before.y - 80) < 3, "a block moved by dragging");
  // rubber band around both
  await page.mouse.move(c.x + 20, c.y + 20);
  await page.mouse.down();
  await page.mouse.move(c.x + 600, c.y + 450, { steps: 6 });
  await page.mouse.up();
  check(await page.locator("#blocks g.blk.sel").count() === 2, "both selected with a rubber band");
  await page.keyboard.press("Control+c");
  await page.keyboard.press("Control+v");
  check(await count() === 4, "copy and paste: four blocks");
  check(await page.locator('g.blk[data-name="volume_1"]').count() === 1, "the pasted copy has a new name");
  await page.keyboard.press("Delete");
  check(await count() === 2, "the pasted pair deleted");
  await page.keyboard.press("Control+z");
  check(await count() === 4, "undo brings them back");
  await page.keyboard.press("Control+y");
  check(await count() === 2, "redo deletes them again");
  await page.click("#undo");
  await page.click("#undo");
  check(await count() === 2, "undo of the paste");
  const boxes = await blockBoxes(page);
  check(overlaps(boxes).length === 0, "no overlaps after editing");
};

// One parameter changed on the page and saved over the opened file: the Python side checks
// that the file's diff against the original is that one attribute.
cases.save_edit = async ({ page }) => {
  await open(page, "&open=step-response/model.xml");
  await page.waitForFunction(() => document.body.dataset.opened === "step-response/model.xml");
  await setParam(page, "orifice", "Kc", "2e-11");
  await page.fill("#savepath", "step-response/model.xml");
  await page.click("#save");
  await page.waitForFunction(() => document.body.dataset.saved === "step-response/model.xml");
  result({ saved: "step-response/model.xml" });
};

// R and F on a selected block: its ports move as render turns them (drawn by the server),
// undo and redo bring them back and again, and the saved file carries rotate= and flip=.
cases.rotate_flip = async ({ page }) => {
  await open(page, "&open=step-response/model.xml");
  await page.waitForFunction(() => document.body.dataset.opened === "step-response/model.xml");
  // pin offsets from the block's centre (view units, from the page's own drawing)
  const pins = () => page.evaluate(() => {
    const g = document.querySelector('g.blk[data-name="orifice"]');
    return [...g.querySelectorAll("circle.pin")].map((c) => [c.dataset.end,
      +c.getAttribute("cx"), +c.getAttribute("cy")]);
  });
  const settled = async (want) => {
    await idle(page);
    await page.waitForFunction((w) => {
      const g = document.querySelector('g.blk[data-name="orifice"]');
      const c = g && g.querySelector('circle.pin[data-end="orifice.P1"]');
      return c && Math.abs(+c.getAttribute("cx") - w[0]) < 0.01 && Math.abs(+c.getAttribute("cy") - w[1]) < 0.01;
    }, want, { timeout: 10000 });
  };
  const up = await pins();
  const p1 = up.find((p) => p[0] === "orifice.P1");
  check(Math.abs(p1[1]) > 1 && Math.abs(p1[2]) < 0.01, "P1 of the upright orifice is on a side, level with the centre");
  await select(page, "orifice");
  await page.keyboard.press("r");
  await settled([-p1[2], p1[1]]);
  const turned = await pins();
  for (const [n, x, y] of up) {
    const t = turned.find((p) => p[0] === n);
    check(Math.abs(t[1] + y) < 0.01 && Math.abs(t[2] - x) < 0.01, `R: ${n} turned a quarter clockwise`);
  }
  await page.keyboard.press("f");
  await settled([-p1[2], -p1[1]]); // mirrored in the symbol's frame (x -> -x), then turned
  check(true, "F mirrors the turned block");
  await page.keyboard.press("Control+z");
  await settled([-p1[2], p1[1]]);
  await page.keyboard.press("Control+z");
  await settled([p1[1], p1[2]]);
  check(true, "undo twice: upright again");
  await page.keyboard.press("Control+y");
  await settled([-p1[2], p1[1]]);
  check(true, "redo: turned again");
  await page.screenshot({ path: path.join(ART, "rotate_flip.png") });
  await page.fill("#savepath", "turned.xml");
  await page.click("#save");
  await page.waitForFunction(() => document.body.dataset.saved === "turned.xml");
  result({ saved: "turned.xml" });
};

// Select the orifice and the chamber, Ctrl+G: one subsystem block in their place, its
// inside the two with their wire and boundary ports for the wires that left them; the
// circuit checks and runs to the same gauge pressure; undo brings the two back, redo the
// group; entered, it shows the two blocks; saved for the Python side to run.
cases.group = async ({ page }) => {
  await open(page, "&open=step-response/model.xml");
  await page.waitForFunction(() => document.body.dataset.opened === "step-response/model.xml");
  const names = () => page.evaluate(() => [...document.querySelectorAll("#blocks g.blk")].map((g) => g.dataset.name).sort().join(","));
  const before = await names();
  await select(page, "orifice");
  const p = await centre(page, 'g.blk[data-name="chamber"] text.cname');
  await page.keyboard.down("Shift");
  await page.mouse.click(p.x, p.y);
  await page.keyboard.up("Shift");
  check(await page.locator("#blocks g.blk.sel").count() === 2, "orifice and chamber selected");
  await page.keyboard.press("Control+g");
  await idle(page);
  check(await names() === "command,gauge,group,supply", "one block 'group' in their place: " + await names());
  check(await wires(page) === 3, "three wires outside: command-supply, supply-group, gauge-group");
  await page.click("#check");
  await page.waitForFunction(() => /check: no problems/.test(document.getElementById("messages").textContent));
  check(true, "the grouped circuit checks without problems");
  await run(page);
  const gauge = await page.locator('#readout .value[data-var="gauge.out"]').first().textContent();
  check(/= 99\.6 bar$/.test(gauge.trim()), "it runs to the same final gauge pressure: " + gauge.trim());
  await page.keyboard.press("Control+z");
  await idle(page);
  check(await names() === before, "undo: the two blocks back");
  await page.keyboard.press("Control+y");
  await idle(page);
  check(await names() === "command,gauge,group,supply", "redo: grouped again");
  const gp = await centre(page, 'g.blk[data-name="group"] rect.hit');
  await page.mouse.dblclick(gp.x, gp.y);
  await page.waitForFunction(() => document.getElementById("crumbs").textContent.includes("group"));
  await idle(page);
  check((await names()) === "chamber,orifice,orifice_P1,orifice_P2", "inside: the two blocks and two boundary ports: " + await names());
  check(await wires(page) === 3, "inside: orifice-chamber and the two boundary wires");
  await page.screenshot({ path: path.join(ART, "group.png") });
  await page.fill("#savepath", "grouped.xml");
  await page.click("#save");
  await page.waitForFunction(() => document.body.dataset.saved === "grouped.xml");
  result({ saved: "grouped.xml" });
};

// Plots: variables, display units, zoom, cursor readout, runs overlaid.
cases.plot = async ({ page }) => {
  await open(page, "&open=step-response/model.xml");
  await page.waitForFunction(() => document.body.dataset.opened === "step-response/model.xml");
  await run(page);
  check(await page.locator('#chart path[data-var="gauge.out"]').count() === 1, "the gauge pressure is plotted");
  let v = await page.locator('#readout .value[data-var="gauge.out"]').textContent();
  check(/bar$/.test(v.trim()), "pressure shown in bar: " + v);
  await page.selectOption('#units select[data-si="Pa"]', "MPa");
  v = await page.locator('#readout .value[data-var="gauge.out"]').textContent();
  check(/= 9\.96 MPa$/.test(v.trim()), "display unit switched to MPa: " + v);
  await page.check('#vars input[data-var="orifice.P2.q"]');
  const q = await page.locator('#readout .value[data-var="orifice.P2.q"]').textContent();
  check(/L\/min$/.test(q.trim()), "flow shown in L/min: " + q);
  const box = await page.locator("#chart").boundingBox();
  await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2);
  const cur = await page.locator("#readout div").first().textContent();
  check(/^t = /.test(cur), "the cursor readout follows the pointer: " + cur);
  const range = () => page.evaluate(() => JSON.parse(document.getElementById("chart").dataset.range));
  const r0 = await range();
  await page.mouse.wheel(0, -300);
  await page.waitForFunction((a) => JSON.parse(document.getElementById("chart").dataset.range)[1] < a, r0[1]);
  const r1 = await range();
  check(Math.abs((r1[1] - r1[0]) - 0.8 * (r0[1] - r0[0])) < 1e-9,
    `the wheel zooms time: [${r0}] -> [${r1}]`);
  // Shift+wheel zooms the values about the pointer's value
  await page.keyboard.down("Shift");
  await page.mouse.wheel(0, -300);
  await page.keyboard.up("Shift");
  await page.waitForFunction((a) => JSON.parse(document.getElementById("chart").dataset.range)[3] !== a, r1[3]);
  const r2 = await range();
  check(Math.abs((r2[3] - r2[2]) - 0.8 * (r1[3] - r1[2])) < 1e-9 * Math.abs(r1[3]) + 1e-12 &&
    r2[0] === r1[0] && r2[1] === r1[1], `Shift+wheel zooms the values only: [${r1}] -> [${r2}]`);
  await page.dblclick("#chart");
  await page.waitForFunction((a) => { const r = JSON.parse(document.getElementById("chart").dataset.range);
    return r[1] === a[1] && r[3] === a[3]; }, r0);
  check(true, "a double click resets both axes");
  // a second run with another orifice, overlaid
  await page.click("#canvas", { position: { x: 5, y: 5 } });
  await page.waitForFunction(() => document.getElementById("props-title").textContent === "Model");
  await setField(page, '#props-body input[data-param="kc"]', "2e-11");
  await run(page);
  await page.check('#runs input[data-run="1"]');
  check(await page.locator('#chart path[data-var="gauge.out"]').count() === 2, "two runs overlaid");
  await page.screenshot({ path: path.join(ART, "plot.png") });
};

// A parameter sweep from the page: a batch plan, its summary table.
cases.sweep = async ({ page }) => {
  await open(page, "&open=step-response/model.xml");
  await page.waitForFunction(() => document.body.dataset.opened === "step-response/model.xml");
  await page.click('#tabs button[data-tab="sweep"]');
  await page.fill("#sw-name", "kc");
  await page.fill("#sw-values", "5e-12, 1e-11, 2e-11");
  await page.fill("#sw-var", "gauge.out");
  await page.click("#sw-run");
  await page.waitForFunction(() => document.querySelectorAll("#sw-table tr").length === 4, null, { timeout: 60000 });
  const rows = await page.evaluate(() => [...document.querySelectorAll("#sw-table tr")].map((r) => [...r.children].map((c) => c.textContent)));
  console.log(JSON.stringify(rows));
  check(rows.slice(1).every((r) => r[2] === "ok"), "three runs of the sweep, all ok");
  // the final pressure rises with the orifice (the step is charged faster)
  const fin = rows.slice(1).map((r) => +r[3]);
  check(fin[0] < fin[1] && fin[1] < fin[2] && fin[2] < 1e7, "final gauge pressure grows with kc: " + fin.join(" < "));
  await page.screenshot({ path: path.join(ART, "sweep.png") });
};

const name = process.argv[2];
const ctx = await launch();
let code = 0;
try {
  if (!cases[name]) throw new Error("no case " + name);
  await cases[name](ctx);
  check(ctx.errors.length === 0, "no errors on the page's console" + (ctx.errors.length ? ": " + ctx.errors.join(" | ") : ""));
} catch (e) {
  console.log(e.stack || String(e));
  try { await ctx.page.screenshot({ path: path.join(ART, name + "-failed.png") }); } catch (e2) { /* gone */ }
  code = 1;
}
await ctx.browser.close();
process.exit(code);

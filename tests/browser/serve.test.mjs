// `eom serve` in a real browser: Debian's headless Chromium, driven by playwright-core.
// Starts the server on a free port, loads the page, changes a parameter and sees the plot
// change, breaks the model and sees the diagnostic at its line, switches the derivation
// tab, and keeps a screenshot in artifacts/.
//
//   cd tests/browser && npm ci && npm test
//   (EOM_BIN, default ../../target/debug/eom, and CHROMIUM, default /usr/bin/chromium)

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import { mkdirSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, "../..");
// EOM_BIN relative to the working directory, as a shell would read it.
const eom = process.env.EOM_BIN ? path.resolve(process.env.EOM_BIN) : path.join(root, "target/debug/eom");
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const artifacts = path.join(here, "artifacts");

let server;
let url;
let browser;
let page;
const problems = [];
const foreign = [];

function startServer() {
  server = spawn(eom, ["serve", "--port", "0"], { cwd: root, stdio: ["ignore", "pipe", "pipe"] });
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error("eom serve did not print its address in 20 s")), 20000);
    let out = "";
    server.stdout.on("data", (chunk) => {
      out += chunk;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) {
        clearTimeout(timer);
        resolve(m[0]);
      }
    });
    server.stderr.on("data", (chunk) => process.stderr.write(chunk));
    server.on("error", (e) => reject(new Error(`cannot start ${eom}: ${e.message}`)));
    server.on("exit", (code) => reject(new Error(`eom serve exited with ${code}`)));
  });
}

before(async () => {
  mkdirSync(artifacts, { recursive: true });
  url = await startServer();
  browser = await chromium.launch({
    executablePath,
    headless: true,
    args: [
      "--no-sandbox",
      "--disable-gpu",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      "--no-first-run",
      "--disable-quic",
    ],
  });
  page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.setDefaultTimeout(30000);
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("console", (m) => m.type() === "error" && problems.push(`console: ${m.text()}`));
  page.on("response", (r) => r.status() >= 400 && problems.push(`${r.status()} for ${r.url()}`));
  page.on("request", (r) => {
    const u = r.url();
    if (!u.startsWith(url) && !u.startsWith("blob:") && !u.startsWith("data:")) foreign.push(u);
  });
});

after(async () => {
  await browser?.close();
  server?.kill();
});

const count = (what) => page.evaluate((w) => Number(document.body.dataset[w] || 0), what);

test("the page loads: the derivation typeset, the methods' verdict, a plot and an animation", async () => {
  await page.goto(url);
  await page.waitForSelector("#panel-lagrange .katex");
  const tabs = await page.$$eval("#tabs button", (bs) => bs.map((b) => b.textContent));
  assert.deepEqual(tabs, ["Lagrange", "Newton–Euler", "Kane"]);
  assert.match(await page.textContent("#verdict"), /Lagrange and Newton–Euler agree: M and F are equal/);
  assert.match(await page.textContent("#verdict"), /Lagrange and Kane's method agree: M and F are equal/);
  await page.waitForSelector("#plot svg polyline", { state: "attached" });
  await page.waitForFunction(() => {
    const img = document.getElementById("animation");
    return img.src.startsWith("blob:") && img.complete && img.naturalWidth > 0;
  });
  // The equations are typeset: KaTeX's own fonts were served and used.
  const katexFonts = await page.evaluate(() =>
    [...document.fonts].filter((f) => f.family.startsWith("KaTeX") && f.status === "loaded").length,
  );
  assert.ok(katexFonts > 0, "no KaTeX font was loaded");
});

test("changing a parameter changes the plot", async () => {
  const before = await page.$eval("#plot svg", (el) => el.innerHTML);
  const n = await count("simulations");
  await page.fill("#slider-parameters-m_r", "5");
  await page.waitForFunction((k) => Number(document.body.dataset.simulations || 0) > k, n);
  assert.equal(await page.textContent("#slider-parameters-m_r-value"), "5");
  const after = await page.$eval("#plot svg", (el) => el.innerHTML);
  assert.notEqual(after, before, "the plot did not change");
  // An input too: with T the motion changes again.
  const m = await count("simulations");
  await page.fill("#slider-inputs-T", "1");
  await page.waitForFunction((k) => Number(document.body.dataset.simulations || 0) > k, m);
  assert.notEqual(await page.$eval("#plot svg", (el) => el.innerHTML), after);
});

// A screenshot kept as an artifact. Chromium has sometimes (one CI run in three here) never
// settled its font loading for one, and Playwright waits for fonts before it shoots: that
// is reported, not taken for a failure of the page, whose assertions stand on their own.
async function keep(name, options = {}) {
  try {
    await page.screenshot({ path: path.join(artifacts, name), timeout: 10000, ...options });
  } catch (e) {
    console.error(`screenshot ${name} not kept: ${e.message.split("\n")[0]}`);
  }
}

test("the benchmark model beside it: both in the plot and in the animation", async () => {
  const n = await count("simulations");
  await page.selectOption("#compare", { label: "wheel_rod_motor.toml" });
  await page.waitForFunction((k) => Number(document.body.dataset.simulations || 0) > k, n);
  assert.match(await page.textContent("#plot svg"), /wheel_rod_motor/);
  assert.equal(
    await page.getAttribute("#animation", "alt"),
    "Animation of the simulated motion: wheel_rod and wheel_rod_motor",
  );
  await keep("serve-compare.png");
  const m = await count("simulations");
  await page.selectOption("#compare", { label: "nothing" });
  await page.waitForFunction((k) => Number(document.body.dataset.simulations || 0) > k, m);
  assert.doesNotMatch(await page.textContent("#plot svg"), /wheel_rod_motor/);
});

test("an error in the model file shows its diagnostic at its line", async () => {
  const good = await page.inputValue("#text");
  const line = good.split("\n").findIndex((l) => l === 'mass = "m_r"') + 1;
  assert.ok(line > 0);
  const n = await count("derivations");
  await page.fill("#text", good.replace('mass = "m_r"', 'mas = "m_r"'));
  await page.waitForFunction((k) => Number(document.body.dataset.derivations || 0) > k, n);
  await page.waitForSelector(`#gutter div.error[data-line="${line}"]`);
  const rendered = await page.$$eval("#diagnostics pre", (ps) => ps.map((p) => p.textContent));
  const here = rendered.find((d) => d.includes(`wheel_rod.toml:${line}:1: error: unknown key \`mas\``));
  assert.ok(here, `no diagnostic at line ${line}: ${JSON.stringify(rendered)}`);
  assert.match(here, /help: did you mean `mass`\?/);
  // At its line in the editor too, beside the text.
  const lens = await page.textContent(`#lens div[data-line="${line}"] span`);
  assert.match(lens, /unknown key `mas`/);
  // Clicking the diagnostic goes to its line.
  await page.click(`#diagnostics pre[data-line="${line}"]`);
  const at = await page.$eval("#text", (t) => t.value.slice(0, t.selectionStart).split("\n").length);
  assert.equal(at, line);
  await keep("serve-diagnostic.png");
  // Fixed again: the diagnostics go, the derivation comes back.
  const m = await count("derivations");
  await page.fill("#text", good);
  await page.waitForFunction((k) => Number(document.body.dataset.derivations || 0) > k, m);
  assert.equal(await page.$$eval("#diagnostics pre", (ps) => ps.length), 0);
  assert.equal(await page.$$eval("#gutter div.error", (ds) => ds.length), 0);
});

test("changing a load changes the equations: the motor's reaction on the rod", async () => {
  const good = await page.inputValue("#text");
  const before = await page.textContent("#panel-lagrange");
  const n = await count("derivations");
  // The torque on the wheel alone becomes a motor whose stator sits on the rod (b = 1).
  await page.fill("#text", good.replace('torque = "T"\n', 'torque = "T"\nreaction = "rod"\n'));
  await page.waitForFunction((k) => Number(document.body.dataset.derivations || 0) > k, n);
  const after = await page.textContent("#panel-lagrange");
  assert.notEqual(after, before);
  assert.match(after, /acts on the rod, which holds the stator/);
  const m = await count("derivations");
  await page.fill("#text", good);
  await page.waitForFunction((k) => Number(document.body.dataset.derivations || 0) > k, m);
  assert.equal(await page.textContent("#panel-lagrange"), before);
});

test("switching the derivation tab shows Newton–Euler", async () => {
  assert.equal(await page.isVisible("#panel-lagrange"), true);
  await page.click("#tab-newton");
  assert.equal(await page.getAttribute("#tab-newton", "aria-selected"), "true");
  assert.equal(await page.isVisible("#panel-newton"), true);
  assert.equal(await page.isVisible("#panel-lagrange"), false);
  const headings = await page.$$eval("#panel-newton h2", (hs) => hs.map((h) => h.textContent));
  assert.ok(headings.includes("Free-body equations"), JSON.stringify(headings));
  assert.ok(headings.includes("Eliminating the reactions"));
  assert.ok((await page.$$("#panel-newton .katex")).length > 10);
  await keep("serve.png", { fullPage: true });
  // Kane's tab: its own steps, typeset.
  await page.click("#tab-kane");
  assert.equal(await page.isVisible("#panel-kane"), true);
  assert.equal(await page.isVisible("#panel-newton"), false);
  const kane = await page.$$eval("#panel-kane h2", (hs) => hs.map((h) => h.textContent));
  assert.ok(kane.includes("Partial velocities"), JSON.stringify(kane));
  assert.ok(kane.includes("Generalized inertia forces"));
  assert.ok((await page.$$("#panel-kane .katex")).length > 10);
});

test("nothing came from elsewhere and no script failed", () => {
  assert.deepEqual(foreign, []);
  assert.deepEqual(problems, []);
});

// The live view page in Debian's headless Chromium, driven by puppeteer-core:
// waits for grids and tracks, takes a screenshot, and checks its pixels:
// an occupied (dark) cell inside each obstacle's disc, free (light) floor at
// the free points; and the track list shows the ids of the tracks drawn.
//
// usage: node browser.mjs URL SCREENSHOT.png '{"obstacles":[[x,y,r],...],"free":[[x,y],...]}'
// Prints one line per check, then OK (exit 0) or FAIL <what> (exit 1).
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { inflateSync } from "node:zlib";

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(join(here, "..", "record", "package.json"));
const puppeteer = require("puppeteer-core");

const [url, shotPath, expectText] = process.argv.slice(2);
const expect = JSON.parse(expectText);
const OCCUPIED = [0x1a, 0x1a, 0x1a], FREE = [0xf2, 0xf2, 0xf2];
const failures = [];
function check(ok, what) {
  console.log(`${ok ? "PASS" : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
  return ok;
}

// The pixels of a PNG as Chromium writes it (8-bit RGB or RGBA, not interlaced).
function decodePng(png) {
  let at = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (at < png.length) {
    const length = png.readUInt32BE(at), type = png.toString("latin1", at + 4, at + 8);
    const body = png.subarray(at + 8, at + 8 + length);
    if (type === "IHDR") {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0 || (body[9] !== 2 && body[9] !== 6))
        throw new Error("unexpected PNG format");
      channels = body[9] === 6 ? 4 : 3;
    } else if (type === "IDAT") {
      idat.push(body);
    }
    at += 12 + length;
  }
  const raw = inflateSync(Buffer.concat(idat)), stride = width * channels;
  const out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)], line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? out[y * stride + x - channels] : 0;
      const b = y > 0 ? out[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? out[(y - 1) * stride + x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      out[y * stride + x] = v & 255;
    }
  }
  return { width, height, pixel: (x, y) => [0, 1, 2].map((k) => out[y * stride + x * channels + k]) };
}

const near = (p, q) => p.every((v, k) => Math.abs(v - q[k]) <= 6);

const browser = await puppeteer.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
         "--disable-background-networking", "--disable-extensions", "--disable-dev-shm-usage"],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 760, deviceScaleFactor: 1 });
  const external = [];
  page.on("request", (r) => { if (!r.url().startsWith(url.replace(/\/$/, ""))) external.push(r.url()); });
  page.on("console", (m) => { if (m.type() === "error") console.log(`console: ${m.text()}`); });
  await page.goto(url, { waitUntil: "load" });
  // Grids, and tracks drawn (all four once the tracker has them, within 20 s).
  await page.waitForFunction(() => window.xhmapView.grids >= 3 && window.xhmapView.tracks.length >= 1,
    { timeout: 30000 });
  await page.waitForFunction((n) => window.xhmapView.tracks.length >= n,
    { timeout: 20000 }, expect.obstacles.length).catch(() => {});
  await page.waitForFunction(() => document.querySelectorAll("#diagnostics tbody tr").length >= 3,
    { timeout: 10000 }).catch(() => {});
  // The screenshot and, at the same moment, where the page draws things.
  const where = await page.evaluate((obstacles, free) => {
    const v = window.xhmapView;
    return {
      obstacles: obstacles.map(([x, y, r]) => ({ ...v.toPage(x, y), r: (r / v.grid.resolution) * v.cell })),
      free: free.map(([x, y]) => v.toPage(x, y)),
      tracks: v.tracks.map((t) => t.id),
      listed: [...document.querySelectorAll("#tracks tbody tr td:first-child")].map((td) => td.textContent),
      diagnostics: document.querySelectorAll("#diagnostics tbody tr").length,
      grids: v.grids,
      info: document.getElementById("gridinfo").textContent,
    };
  }, expect.obstacles, expect.free);
  const png = Buffer.from(await page.screenshot({ type: "png" }));
  writeFileSync(shotPath, png);
  console.log(`SCREENSHOT ${shotPath} grids=${where.grids} ${where.info}`);
  const image = decodePng(png);

  where.obstacles.forEach((o, i) => {
    let dark = 0;
    for (let y = Math.floor(o.y - o.r); y <= Math.ceil(o.y + o.r); y++) {
      for (let x = Math.floor(o.x - o.r); x <= Math.ceil(o.x + o.r); x++) {
        if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
        if ((x - o.x) ** 2 + (y - o.y) ** 2 <= o.r * o.r && near(image.pixel(x, y), OCCUPIED)) dark++;
      }
    }
    check(dark > 0, `obstacle ${i + 1} at (${expect.obstacles[i].slice(0, 2)}) m: ${dark} occupied ` +
      `pixels within ${o.r.toFixed(0)} px of (${o.x.toFixed(0)}, ${o.y.toFixed(0)})`);
  });
  where.free.forEach((p, i) => {
    const px = image.pixel(Math.round(p.x), Math.round(p.y));
    check(near(px, FREE), `free floor at (${expect.free[i]}) m: pixel (${Math.round(p.x)}, ` +
      `${Math.round(p.y)}) is ${px}`);
  });
  check(where.tracks.length >= 1 && where.listed.join(",") === where.tracks.join(","),
    `the track list shows the ids of the tracks drawn: ${where.listed.join(", ")}`);
  check(where.diagnostics >= 1, `the diagnostics table has ${where.diagnostics} rows`);
  check(external.length === 0, `the page asks nothing of anyone else: ${external.slice(0, 3)}`);
} finally {
  await browser.close();
}
console.log(failures.length ? `FAIL ${failures.length} checks` : "OK");
process.exit(failures.length ? 1 : 0);

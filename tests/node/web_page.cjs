// Opens pilesafe's web page in headless Chromium (the system's, driven by puppeteer-core) and
// checks what it shows once a scan was decided; saves a screenshot. Prints one JSON object.
//   node tests/node/web_page.cjs URL SCREENSHOT.png
"use strict";
const puppeteer = require("puppeteer-core");

(async () => {
  const [url, screenshot] = process.argv.slice(2);
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
    headless: true,
  });
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1200, height: 700 });
    await page.goto(url, { waitUntil: "load" });
    await page.waitForFunction(() => document.getElementById("status").textContent.includes("remove"), { timeout: 20000 });
    await page.waitForFunction(() => document.querySelectorAll("#health tbody tr").length >= 3, { timeout: 20000 });
    const shown = await page.evaluate(() => {
      const canvas = document.getElementById("pile");
      const pixels = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
      let drawn = 0;
      for (let k = 3; k < pixels.length; k += 4) if (pixels[k] > 0) ++drawn;
      return {
        status: document.getElementById("status").textContent,
        ranking: [...document.querySelectorAll("#ranking tbody tr")].map(r => [...r.cells].map(c => c.textContent)),
        unexplained: document.getElementById("unexplained").textContent,
        health: [...document.querySelectorAll("#health tbody tr")].map(r => [...r.cells].map(c => c.textContent)),
        drawn_pixels: drawn,
      };
    });
    await page.screenshot({ path: screenshot });
    process.stdout.write(JSON.stringify(shown) + "\n");
  } finally {
    await browser.close();
  }
})().catch(e => {
  console.error(e);
  process.exit(1);
});

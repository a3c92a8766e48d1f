// The browser tests' set-up: www/ served as `make demo` serves it (a static server on `port`)
// and headless Chromium ($CHROMIUM, or Debian's /usr/bin/chromium; a fresh profile, no sandbox:
// CI runs as root). `open()` waits until `path` answers.
import { spawn } from "node:child_process";
import { chromium } from "playwright-core";

export async function open(port, path = "") {
  const www = new URL("../../www/", import.meta.url).pathname;
  const server = spawn("python3", ["-m", "http.server", String(port), "--bind", "127.0.0.1", "--directory", www], { stdio: "ignore" });
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium", args: ["--no-sandbox"] });
  const url = `http://127.0.0.1:${port}/${path}`;
  const close = async () => {
    await browser.close();
    server.kill();
  };
  for (let i = 0; i < 50; i++) {
    try {
      if ((await fetch(url)).ok) return { browser, url, close };
    } catch {}
    await new Promise((r) => setTimeout(r, 100));
  }
  await close();
  throw new Error(`no server on ${url}`);
}

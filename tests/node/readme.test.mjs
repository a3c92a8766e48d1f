// The package README's Node example, run as written (against a fixture model in its folder).
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { copyFileSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";

test("README Node example runs as written", () => {
  const readme = readFileSync(new URL("../../pkg/README.md", import.meta.url), "utf8");
  const node = readme.split("## Node 20")[1];
  const code = node.match(/```js\n([\s\S]*?)```/)[1];
  const dir = new URL("./.readme/", import.meta.url);
  mkdirSync(dir, { recursive: true });
  writeFileSync(new URL("example.mjs", dir), code);
  copyFileSync(new URL("../golden/state-dpwm.safetensors", import.meta.url), new URL("cheetah.safetensors", dir));
  const out = execFileSync(process.execPath, ["example.mjs"], { cwd: dir, encoding: "utf8" });
  assert.equal(out.trim(), "dpwm 100 18 100");
});

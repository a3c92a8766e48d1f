// The READMEs' Node examples, run as written: the package's (against a fixture model in its
// folder) and the repository's (from the repository root, on the demo's Pong model).
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { copyFileSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";

const dir = new URL("./.readme/", import.meta.url);

/** The first ```js block after `heading` in `readme`, written to .readme/`name`. */
function example(readme, heading, name) {
  const text = readFileSync(new URL(readme, import.meta.url), "utf8");
  const code = text.split(heading)[1].match(/```js\n([\s\S]*?)```/)[1];
  mkdirSync(dir, { recursive: true });
  writeFileSync(new URL(name, dir), code);
  return new URL(name, dir).pathname;
}

test("the package README's Node example runs as written", () => {
  example("../../pkg/README.md", "## Node 20", "example.mjs");
  copyFileSync(new URL("../golden/state-dpwm.safetensors", import.meta.url), new URL("cheetah.safetensors", dir));
  const out = execFileSync(process.execPath, ["example.mjs"], { cwd: dir, encoding: "utf8" });
  assert.equal(out.trim(), "dpwm 100 18 100");
});

test("the repository README's JS example runs as written", () => {
  const script = example("../../README.md", "## Use from JavaScript", "root.mjs");
  const root = new URL("../../", import.meta.url);
  const out = execFileSync(process.execPath, [script], { cwd: root, encoding: "utf8" });
  assert.equal(out.trim(), "dpwm 102400");
});

test("the package README names the Node version package.json requires, and how to run the example", () => {
  const readme = readFileSync(new URL("../../pkg/README.md", import.meta.url), "utf8");
  const engines = JSON.parse(readFileSync(new URL("../../pkg/package.json", import.meta.url), "utf8")).engines.node;
  assert.equal(engines, ">=20.6");
  assert.match(readme, /Node ≥ 20\.6\)/);
  assert.doesNotMatch(readme, /Node ≥ 1\d/);
  assert.match(readme, /save it as `predict\.mjs`/);
});

// The package as a new user gets it: `npm pack` of pkg/, the tarball installed in a fresh
// directory, the README's Node example run there, and its TypeScript example compiled with
// `tsc --strict` against the tarball's dpwm.d.ts, then run.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { copyFileSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const here = new URL(".", import.meta.url).pathname;
const npm = (args, cwd) => execFileSync("npm", args, { cwd, encoding: "utf8" });
const dir = mkdtempSync(join(tmpdir(), "dpwm-fresh-"));
test.after(() => rmSync(dir, { recursive: true, force: true }));

/** The first ```lang block after `heading` in the package README. */
function example(heading, lang) {
  const text = readFileSync(join(here, "../../pkg/README.md"), "utf8");
  return text.split(heading)[1].match(new RegExp("```" + lang + "\\n([\\s\\S]*?)```"))[1];
}

test("npm pack ships the module, its types, the README and both licences", () => {
  const [packed] = JSON.parse(npm(["pack", join(here, "../../pkg"), "--json", "--pack-destination", dir], dir));
  const files = packed.files.map((f) => f.path).sort();
  assert.deepEqual(files, ["LICENSE-APACHE", "LICENSE-MIT", "README.md", "dpwm.d.ts", "dpwm.js", "dpwm_bg.wasm", "dpwm_relaxed_bg.wasm", "package.json"]);
  writeFileSync(join(dir, "package.json"), JSON.stringify({ name: "fresh", private: true, type: "module" }));
  npm(["install", "--no-audit", "--no-fund", "--offline", join(dir, packed.filename)], dir);
  copyFileSync(join(here, "../golden/state-dpwm.safetensors"), join(dir, "cheetah.safetensors"));
});

test("the README's Node example runs from the installed tarball", () => {
  writeFileSync(join(dir, "predict.mjs"), example("## Node 20", "js"));
  const out = execFileSync(process.execPath, ["predict.mjs"], { cwd: dir, encoding: "utf8" });
  assert.equal(out.trim(), "dpwm 100 18 100");
});

test("the README's TypeScript example compiles with tsc --strict and runs", () => {
  writeFileSync(join(dir, "plan.ts"), example("## TypeScript", "ts"));
  const tsconfig = {
    compilerOptions: {
      strict: true, target: "es2022", module: "nodenext", moduleResolution: "nodenext",
      outDir: "out", types: ["node"], typeRoots: [join(here, "node_modules/@types")], skipLibCheck: false,
    },
    files: ["plan.ts"],
  };
  writeFileSync(join(dir, "tsconfig.json"), JSON.stringify(tsconfig));
  execFileSync(process.execPath, [join(here, "node_modules/typescript/bin/tsc"), "-p", dir], { encoding: "utf8" });
  const out = execFileSync(process.execPath, ["out/plan.js"], { cwd: dir, encoding: "utf8" });
  assert.equal(out.trim(), "φ window 20\n18 6 32");
});

test("tsc refuses what the types forbid", () => {
  writeFileSync(join(dir, "wrong.ts"), `import { WorldModel } from "dpwm";
declare const model: WorldModel;
model.setNumerics("fastest");
const n: number = model.predict(new Float32Array(18), [0.1]).length;
const k: string = model.info.kMax;
`);
  writeFileSync(join(dir, "tsconfig.wrong.json"), JSON.stringify({
    compilerOptions: { strict: true, noEmit: true, module: "nodenext", moduleResolution: "nodenext", types: [] },
    files: ["wrong.ts"],
  }));
  let out = "";
  try {
    execFileSync(process.execPath, [join(here, "node_modules/typescript/bin/tsc"), "-p", join(dir, "tsconfig.wrong.json")], { encoding: "utf8" });
  } catch (e) {
    out = e.stdout;
  }
  assert.match(out, /wrong\.ts\(3,.*"fastest".*not assignable to parameter of type 'Numerics'/);
  assert.match(out, /wrong\.ts\(4,.*number\[\].*not assignable to parameter of type 'Actions'/);
  assert.match(out, /wrong\.ts\(5,.*Type 'number' is not assignable to type 'string'/);
});

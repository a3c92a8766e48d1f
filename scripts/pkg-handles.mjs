// Rewrites wasm-bindgen's glue (pkg/dpwm.js) so that an object's pointer into wasm memory lives
// in a module-private WeakMap instead of its `__wbg_ptr` property: user code (hostile, or a bug)
// cannot read, copy or forge it. A method called on an object dpwm did not make, or on one of
// another class, throws an Error naming it; a second free() does nothing. Fails, naming the
// pattern, when wasm-bindgen's output no longer has the shape rewritten here
// (tests/node/handles.test.mjs checks the result).
//   node scripts/pkg-handles.mjs pkg/dpwm.js
import { readFileSync, renameSync, writeFileSync } from "node:fs";

const path = process.argv[2];
let js = readFileSync(path, "utf8");
const fail = (what) => {
  throw new Error(`pkg-handles.mjs: ${what} in ${path} (has wasm-bindgen's glue changed?)`);
};

js = js.replace(/^(export )?class (\w+) \{\n[\s\S]*?^\}\n/gm, (body, _, klass) => {
  const before = body;
  body = body.replace(/const ptr = this\.__wbg_ptr;\n\s+this\.__wbg_ptr = 0;/g, `const ptr = release(this, ${klass});`);
  body = body.replace(/(\w+)\.__wbg_ptr = ([^;]+);/g, `HANDLES.set($1, { klass: ${klass}, ptr: $2 });`);
  body = body.replace(/wasm\.(__wbg_\w+_free)\(ptr, 0\);/g, "if (ptr !== 0) wasm.$1(ptr, 0);");
  // free() gives up its own class's pointer itself, not through a (replaceable) prototype method.
  body = body.replace(/const ptr = this\.__destroy_into_raw\(\);/g,
    `const ptr = release(this, ${klass});\n        ${klass}Finalization.unregister(this);`);
  const args = {};
  body = body.replace(/\n\s+_assertClass\((\w+), (\w+)\);/g, (_, arg, cls) => ((args[arg] = cls), ""));
  body = body.replace(/(\w+)\.__wbg_ptr/g, (m, obj) => {
    const cls = obj === "this" || obj === "obj" ? klass : args[obj];
    return cls ? `handle(${obj}, ${cls})` : fail(`'${m}' of an argument of unknown class`);
  });
  return body === before ? fail(`class ${klass} without a pointer`) : body;
});
if (js.includes("__wbg_ptr")) fail("a __wbg_ptr outside the rewritten classes");
if (js.includes("this.__destroy_into_raw()")) fail("a free() through __destroy_into_raw");

js += `
/** Each object's pointer into wasm memory (scripts/pkg-handles.mjs): out of user code's reach. */
const HANDLES = new WeakMap();

/** \`name\` with its article: "a WorldModel", "an EncodedObservation". */
const an = (name) => \`\${/^[AEIOU]/.test(name) ? "an" : "a"} \${name}\`;

function what(obj) {
    const h = (typeof obj === "object" && obj !== null) ? HANDLES.get(obj) : undefined;
    if (h !== undefined) return an(h.klass.name);
    if (obj === null || obj === undefined) return String(obj);
    return typeof obj === "object" ? "an object dpwm did not make" : \`the \${typeof obj} \${String(obj)}\`;
}

/** \`obj\`'s pointer, if dpwm made it as a \`klass\` and it is not freed. */
function handle(obj, klass) {
    const h = (typeof obj === "object" && obj !== null) ? HANDLES.get(obj) : undefined;
    if (h === undefined || h.klass !== klass) throw new Error(\`expected \${an(klass.name)} made by dpwm, got \${what(obj)}\`);
    if (h.ptr === 0) throw new Error("this object was freed (free() was called on it): it cannot be used any more");
    return h.ptr;
}

/** \`obj\`'s pointer, which it gives up (0 when it was freed already: free() again is a no-op). */
function release(obj, klass) {
    const h = (typeof obj === "object" && obj !== null) ? HANDLES.get(obj) : undefined;
    if (h === undefined || h.klass !== klass) throw new Error(\`free: expected \${an(klass.name)} made by dpwm, got \${what(obj)}\`);
    const ptr = h.ptr;
    h.ptr = 0;
    return ptr;
}
`;
writeFileSync(path + ".tmp", js);
renameSync(path + ".tmp", path);

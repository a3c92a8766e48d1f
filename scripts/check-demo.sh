#!/usr/bin/env bash
# The main job, tested as a newcomer runs it: `make demo` in the background, then the pages, their
# scripts, the package's wasm, MuJoCo's and the models' weights fetched over HTTP and compared with
# the files, then the server stopped by its process id.
set -euo pipefail
cd "$(dirname "$0")/.."
log=$(mktemp)
setsid make demo > "$log" 2>&1 &
pid=$!
trap 'kill -- -$pid 2>/dev/null || true; wait $pid 2>/dev/null || true; rm -f "$log"' EXIT
base=http://127.0.0.1:8080
for _ in $(seq 300); do
  curl -fsS -o /dev/null "$base/" 2>/dev/null && break
  kill -0 $pid 2>/dev/null || { cat "$log"; echo "check-demo: make demo exited" >&2; exit 1; }
  sleep 0.2
done
for path in index.html app.js pkg/dpwm.js pkg/dpwm_bg.wasm pkg/dpwm_relaxed_bg.wasm assets/pong.safetensors assets/episode.json \
  planning/index.html planning/page.js planning/loop.js planning/physics.js assets/cheetah/cheetah.xml \
  assets/planning/dpwm.safetensors planning/node_modules/@mujoco/mujoco/mujoco.wasm; do
  url="$base/$path"
  [ "$path" = index.html ] && url="$base/"
  curl -fsS "$url" | cmp -s - "www/$path" || { echo "check-demo: $url differs from www/$path" >&2; exit 1; }
  echo "check-demo: $url ok ($(stat -c %s "www/$path") bytes)"
done
kill -- -$pid
wait $pid 2>/dev/null || true
if curl -fsS -o /dev/null "$base/" 2>/dev/null; then
  echo "check-demo: the server still answers after kill" >&2
  exit 1
fi
echo "check-demo: make demo served the page and stopped (pid $pid)"

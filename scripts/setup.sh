#!/usr/bin/env bash
# The one set-up step of the README's two commands and of CI: installs what is missing (and only
# that), and checks up front what a script cannot install. Safe to run again.
#
#   bash scripts/setup.sh demo     what `make demo` needs (Python 3, the committed pkg/, and for
#                                  the planning page MuJoCo's wasm build from npm)
#   bash scripts/setup.sh pkg      what building pkg/ needs: the wasm32 target, wasm-bindgen-cli
#                                  at Cargo.lock's version, wasm-pack, binaryen's wasm-opt
#   bash scripts/setup.sh venv     .venv/ with the simulators (trainer/collect/requirements.txt)
#   bash scripts/setup.sh test     pkg + venv + a browser, the fonts and a Vulkan driver (lavapipe)
#                                  (what `make test` needs)
#   bash scripts/setup.sh ci       test + rustfmt and clippy (what .ci/run needs)
#   bash scripts/setup.sh aarch64  the aarch64 target, a cross linker and QEMU (make test-exact-aarch64)
#   bash scripts/setup.sh browser  prints the browser `make test` drives
#
# Runs as root (Debian, this project's machines) or as a user with passwordless sudo (GitHub's
# Ubuntu runner). The browser is $CHROMIUM, else the first of chromium, google-chrome,
# google-chrome-stable on PATH that runs; Debian's chromium is installed when there is none.
set -euo pipefail
cd "$(dirname "$0")/.."

die() {
  echo "setup: $*" >&2
  exit 1
}

# --- checks: what this script cannot install -------------------------------------------------
need_python() {
  command -v python3 >/dev/null || die "Python 3.11+ is missing: install it (e.g. apt-get install python3 python3-venv)"
  python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))' ||
    die "Python 3.11+ is required (found $(python3 --version 2>&1))"
}
need_rust() {
  command -v cargo >/dev/null && command -v rustup >/dev/null ||
    die "a Rust toolchain with rustup is missing: install it from https://rustup.rs (Rust 1.95+)"
  local v
  v=$(rustc --version | cut -d' ' -f2)
  [ "$(printf '%s\n1.95.0\n' "$v" | sort -V | head -1)" = 1.95.0 ] ||
    die "Rust 1.95+ is required (found rustc $v): run 'rustup update stable'"
}
need_node() {
  node -e 'process.exit(Number(process.versions.node.split(".")[0]) >= 20 ? 0 : 1)' 2>/dev/null ||
    die "Node.js 20+ is required (found: $(node --version 2>/dev/null || echo none)): install it from https://nodejs.org"
}

# --- system packages: root, or passwordless sudo ---------------------------------------------
as_root() {
  if [ "$(id -u)" = 0 ]; then
    "$@"
  elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
    sudo "$@"
  else
    die "installing system packages needs root or passwordless sudo: run as root: $*"
  fi
}
apt_missing=()
apt_install() { # installs the packages collected in apt_missing, with one `apt-get update`
  [ ${#apt_missing[@]} -gt 0 ] || return 0
  command -v apt-get >/dev/null || die "missing system packages (${apt_missing[*]}) and no apt-get to install them"
  echo "setup: installing ${apt_missing[*]}"
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${apt_missing[@]}"
  apt_missing=()
}

find_browser() {
  local c p
  for c in "${CHROMIUM:-}" chromium google-chrome google-chrome-stable; do
    [ -n "$c" ] || continue
    p=$(command -v "$c") || continue
    "$p" --version >/dev/null 2>&1 && { echo "$p"; return 0; }
  done
  return 1
}

# --- the steps ---------------------------------------------------------------------------------
demo() {
  need_python
  [ -f pkg/dpwm_bg.wasm ] || die "pkg/dpwm_bg.wasm is missing: build the package with 'make pkg'"
  # The planning page's physics: MuJoCo's wasm build from npm, at www/planning/package.json's
  # version. Without Node the Pong page is served alone.
  if ! command -v npm >/dev/null; then
    echo "setup: no npm (Node.js): the planning page (www/planning/) needs it to fetch MuJoCo; serving Pong only" >&2
    return 0
  fi
  local want have
  want=$(node -p 'require("./www/planning/package.json").dependencies["@mujoco/mujoco"]')
  have=$(node -p 'try { require("./www/planning/node_modules/@mujoco/mujoco/package.json").version } catch { "" }')
  [ "$have" = "$want" ] || (cd www/planning && npm install --no-audit --no-fund --no-package-lock --silent)
}

pkg() {
  need_rust
  need_node
  rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
  # wasm-pack cannot download its helpers here: wasm-bindgen-cli at exactly Cargo.lock's version
  # (unlocked: its lock file pins webpki-roots 1.0.11, which the registry does not have; checked
  # 2026-12-20); wasm-pack's own wasm-opt is off (crates/dpwm-wasm/Cargo.toml):
  # scripts/build-pkg.sh runs npm's.
  local bindgen
  bindgen=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/"/, "", $3); print $3 }' Cargo.lock)
  if [ "$(wasm-bindgen --version 2>/dev/null | cut -d' ' -f2)" != "$bindgen" ]; then
    cargo install wasm-bindgen-cli --version "$bindgen" --force
  fi
  # wasm-pack writes pkg/package.json: a pinned version keeps the committed pkg/ reproducible.
  local pack=0.15.1
  if [ "$(wasm-pack --version 2>/dev/null | cut -d' ' -f2)" != "$pack" ]; then
    cargo install wasm-pack --version "$pack" --locked --force
  fi
  # binaryen's wasm-opt, at scripts/wasm-opt/package.json's version (scripts/build-pkg.sh).
  local opt
  opt=$(node -p 'require("./scripts/wasm-opt/package.json").dependencies.binaryen.split(".")[0]')
  if [ "$(scripts/wasm-opt/node_modules/.bin/wasm-opt --version 2>/dev/null | cut -d' ' -f3)" != "$opt" ]; then
    (cd scripts/wasm-opt && npm install --no-audit --no-fund --no-package-lock --silent)
  fi
}

venv() {
  need_python
  local stamp=.venv/.installed req=trainer/collect/requirements.txt
  if [ ! -f "$stamp" ] || [ "$req" -nt "$stamp" ]; then
    python3 -c 'import venv, ensurepip' 2>/dev/null ||
      die "Python's venv module is missing: install it (e.g. apt-get install python3-venv)"
    python3 -m venv .venv
    .venv/bin/python -m pip install --quiet -r "$req"
    touch "$stamp"
  fi
}

test_() {
  pkg
  venv
  demo
  # Plot labels (dpwm report) and the page in the browser test are drawn with DejaVu Sans.
  [ -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || apt_missing+=(fonts-dejavu-core)
  find_browser >/dev/null || apt_missing+=(chromium)
  # The wgpu test (make test-wgpu) needs a Vulkan driver: Mesa's lavapipe runs on the CPU.
  compgen -G '/usr/share/vulkan/icd.d/lvp_icd.*.json' >/dev/null || apt_missing+=(mesa-vulkan-drivers)
  # The exact-mode test on emulated x86-64 CPUs (make test-exact) runs under QEMU's user mode.
  [ "$(uname -m)" != x86_64 ] || command -v qemu-x86_64 >/dev/null || apt_missing+=(qemu-user)
  apt_install
  find_browser >/dev/null || die "no browser runs (tried \$CHROMIUM, chromium, google-chrome, google-chrome-stable)"
}

aarch64() {
  need_rust
  rustup target list --installed | grep -qx aarch64-unknown-linux-gnu || rustup target add aarch64-unknown-linux-gnu
  command -v aarch64-linux-gnu-gcc >/dev/null || apt_missing+=(gcc-aarch64-linux-gnu libc6-dev-arm64-cross)
  command -v qemu-aarch64 >/dev/null || apt_missing+=(qemu-user)
  apt_install
}

ci() {
  test_
  rustup component list --installed | grep -q '^rustfmt' || rustup component add rustfmt
  rustup component list --installed | grep -q '^clippy' || rustup component add clippy
}

case "${1:-}" in
  demo) demo ;;
  pkg) pkg ;;
  venv) venv ;;
  test) test_ ;;
  ci) ci ;;
  aarch64) aarch64 ;;
  browser) find_browser || die "no browser found: run 'bash scripts/setup.sh test'" ;;
  *) die "usage: bash scripts/setup.sh demo|pkg|venv|test|ci|aarch64|browser" ;;
esac

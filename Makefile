# The README's two commands: `make repro` (the main job) and `make test` (every test).
PY := .venv/bin/python
.PHONY: test repro venv params pkg

venv: $(PY)
$(PY): trainer/collect/requirements.txt
	python3 -m venv .venv
	$(PY) -m pip install --quiet -r trainer/collect/requirements.txt
	touch $(PY)

# Native tests (incl. the golden fixtures), the same fixtures in wasm, then the npm package in
# Node, imported as a user would.
test: venv pkg
	cargo test --workspace
	wasm-pack test --node --release crates/dpwm-wasm
	cd tests/node && npm install --no-audit --no-fund --no-package-lock --silent && node --test

# The npm package `dpwm` in pkg/ (wasm-pack, release, simd128).
pkg:
	bash scripts/build-pkg.sh

repro: venv
	cargo run --release -p dpwm-trainer --bin dpwm -- repro --quick

params:
	cargo run --release -p dpwm --example params

# The README's two commands: `make demo` (the main job) and `make test` (every test). Both start
# with scripts/setup.sh, which installs what is missing on a fresh machine.
PY := .venv/bin/python
.PHONY: www/assets/planning test test-exact test-exact-aarch64 test-wgpu bench-numerics repro venv params pkg demo www/pkg lint reference bench-torch bench bench-smoke bench-models

# wasm builds: .cargo/config.toml's flags plus the cargo home remapped in the dependencies'
# source paths (panic messages), so that the package's bytes do not depend on where the cargo
# home is (pkg/ is committed; CI rebuilds it and fails when the bytes differ). The workspace's
# own paths are relative already.
CARGO_HOME ?= $(HOME)/.cargo
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS := -C target-feature=+simd128 \
  --remap-path-prefix=$(CARGO_HOME)=/cargo

venv:
	bash scripts/setup.sh venv

# Native tests (incl. the golden fixtures), the same fixtures in wasm, the npm package in Node
# (imported as a user would), and the Pong demo in headless Chromium, against a fresh build of
# pkg/. Release: the benches and the trainer share that build, and a debug build with full debug
# info is 12 GB of test binaries.
test:
	bash scripts/setup.sh test
	$(MAKE) --no-print-directory pkg www/pkg www/assets/planning
	cargo test --workspace --release
	$(MAKE) --no-print-directory test-exact
	wasm-pack test --node --release crates/dpwm-wasm
	cd tests/node && npm install --no-audit --no-fund --no-package-lock --silent && node --test && \
	  node --experimental-wasm-relaxed-simd --test golden.test.mjs planner.test.mjs
	cd tests/browser && npm install --no-audit --no-fund --no-package-lock --silent && \
	  CHROMIUM="$$(bash ../../scripts/setup.sh browser)" node --test
	$(MAKE) --no-print-directory test-wgpu

# Exact mode on other x86-64 CPUs: the exact golden test again under QEMU's user-mode emulation
# of a CPU without AVX (Nehalem) and of one with AVX2 and FMA but no AVX-512 (Haswell), where gemm
# and burn-flex pick other kernels: every output must keep its bits (docs/numerics.md).
test-exact:
ifeq ($(shell uname -m),x86_64)
	for cpu in Nehalem Haswell-v1; do \
	  CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER="qemu-x86_64 -cpu $$cpu" \
	    cargo test --release --workspace --test golden exact || exit 1; \
	done
else
	@echo "test-exact: emulates x86-64 CPUs, skipped on $(shell uname -m)"
endif

# Exact mode on aarch64 (NEON): the same test cross-compiled and run under QEMU's aarch64 user
# mode. Not in `make test`: it needs a cross linker and a build of burn for aarch64 (~7 min here).
AARCH64_LINUX := CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU
test-exact-aarch64:
	bash scripts/setup.sh aarch64
	$(AARCH64_LINUX)_LINKER=aarch64-linux-gnu-gcc \
	  $(AARCH64_LINUX)_RUNNER="qemu-aarch64 -L /usr/aarch64-linux-gnu" \
	  cargo test --release -p dpwm --test golden --target aarch64-unknown-linux-gnu \
	    --target-dir $(or $(CARGO_TARGET_DIR),target)/aarch64 exact

# The trainer on burn's wgpu backend (lavapipe, Mesa's CPU Vulkan driver, where there is no GPU):
# tiny models trained, evaluated and saved through wgpu agree with flex, and the npm package
# reproduces their native outputs (docs/gpu.md). Its own target dir: another feature set
# rebuilds burn. Built with ndarray too, so that both extra backends keep compiling.
WGPU_TARGET := $(or $(CARGO_TARGET_DIR),target)/wgpu
test-wgpu:
	cargo test --release -p dpwm-trainer --features wgpu,ndarray --target-dir $(WGPU_TARGET) --test wgpu
	cd tests/node && npm install --no-audit --no-fund --no-package-lock --silent && \
	  node wgpu-golden.mjs ../../target/wgpu-golden

# Format and lint, natively and for the browser (the model crate is shared by every target).
lint:
	cargo fmt --all --check
	cargo clippy --workspace --all-targets -- -D warnings
	cargo clippy -p dpwm-wasm --release --target wasm32-unknown-unknown --all-targets -- -D warnings
	cargo clippy -p dpwm-wasm --release --target wasm32-unknown-unknown --all-targets --features relaxed-simd -- -D warnings
	python3 scripts/module-graph.py crates/dpwm/src
	python3 scripts/module-graph.py crates/dpwm-wasm/src
	python3 scripts/module-graph.py trainer/src
	python3 scripts/results-tables.py --check

# The npm package `dpwm` in pkg/ (wasm-pack, release, simd128), committed so that the demo needs
# no Rust build.
pkg:
	bash scripts/setup.sh pkg
	bash scripts/build-pkg.sh

# The Pong demo: the committed package beside the page, then a static server on
# http://127.0.0.1:8080 (`make pkg` first to serve a package built from the sources).
www/pkg:
	rm -rf www/pkg.tmp && cp -r pkg www/pkg.tmp && rm -rf www/pkg && mv www/pkg.tmp www/pkg

# The planning page's models: the planning weights of docs/planning.md beside the page, each
# kind's version that planned best on the validation seeds (DPWM and ADM trained on for 4× a
# round's time, the one-step model as its last round left it).
PLANNING := docs/results/weights/cheetah-run/planning
www/assets/planning:
	rm -rf $@.tmp && mkdir -p $@.tmp && cp $(PLANNING)/dpwm-long.safetensors $@.tmp/dpwm.safetensors && \
	  cp $(PLANNING)/adm-k3-long.safetensors $@.tmp/adm-k3.safetensors && \
	  cp $(PLANNING)/one-step.safetensors $@.tmp && rm -rf $@ && mv $@.tmp $@

demo:
	bash scripts/setup.sh demo
	$(MAKE) --no-print-directory www/pkg www/assets/planning
	@echo "Pong demo on http://127.0.0.1:8080, planning in MuJoCo on http://127.0.0.1:8080/planning/ (Ctrl-C stops)"
	python3 -m http.server 8080 --bind 127.0.0.1 --directory www

repro: venv
	cargo run --release -p dpwm-trainer --bin dpwm -- repro

params:
	cargo run --release -p dpwm --example params

# The PyTorch reference (tests/reference/) against the native golden outputs. Not in `make test`:
# PyPI's torch is the ~4 GB CUDA build.
# (The stamp, not the interpreter: .venv-ref/bin/python is a link to the system's Python.)
REF := .venv-ref/bin/python
REF_STAMP := .venv-ref/.installed
$(REF_STAMP): tests/reference/requirements.txt
	python3 -m venv .venv-ref
	$(REF) -m pip install --quiet -r tests/reference/requirements.txt
	touch $(REF_STAMP)

reference: $(REF_STAMP)
	$(REF) tests/reference/parity.py

# PyTorch's training throughput on the step `cargo bench -p dpwm-trainer --bench train_step` times.
bench-torch: $(REF_STAMP)
	$(REF) tests/reference/train_speed.py --threads 1,2

# Builds that `make test` shares: `--workspace` selects targets with the workspace's feature set
# (burn with autodiff, as the trainer needs it), so test-exact, the benchmarks' models and the
# smoke benchmarks reuse `cargo test --workspace --release`'s build of burn instead of building
# it again for the model crate alone (`-p dpwm`: burn without autodiff).
INIT = $(or $(CARGO_TARGET_DIR),target)/release/examples/init

# The benchmarks' models, freshly initialized: the paper-size state DPWM and the cpu-small Pong one;
# for bench-numerics also the cpu-small state DPWM and baselines.
bench-models:
	mkdir -p $(BENCH)
	cargo build --release --workspace --example init
	$(INIT) cheetah-run dpwm paper $(BENCH)/state-paper.safetensors
	$(INIT) pong dpwm cpu-small $(BENCH)/pong-cpu-small.safetensors
	$(INIT) cheetah-run dpwm cpu-small $(BENCH)/state-cpu-small.safetensors
	$(INIT) cheetah-run one_step cpu-small $(BENCH)/one-step.safetensors
	$(INIT) cheetah-run adm cpu-small $(BENCH)/adm.safetensors
	$(INIT) humanoid-walk mosim cpu-small $(BENCH)/mosim.safetensors

# What exact numerics cost, natively and in wasm (docs/numerics.md), on every model kind and the demo's model.
NUMERICS_MODELS = $(addprefix $(CURDIR)/$(BENCH)/,state-paper.safetensors state-cpu-small.safetensors \
  pong-cpu-small.safetensors one-step.safetensors adm.safetensors mosim.safetensors) $(CURDIR)/www/assets/pong.safetensors
bench-numerics: pkg bench-models
	cargo bench --workspace --bench numerics -- $(NUMERICS_ARGS) $(NUMERICS_MODELS)
	node benches/node/numerics.mjs $(NUMERICS_ARGS) $(NUMERICS_MODELS)

# Every benchmark of docs/benchmarks.md, side by side on this machine (tens of minutes).
BENCH := target/bench
bench: pkg $(REF_STAMP) bench-models
	cargo bench -p dpwm --bench predict                              # one thread: every kernel on the caller
	RAYON_NUM_THREADS=1 cargo bench -p dpwm --bench predict --features rayon  # burn's rayon kernels, one worker
	cargo bench -p dpwm --bench plan                                 # one planner decision (docs/planning.md)
	cargo bench -p dpwm-trainer --bench train_step
	$(REF) tests/reference/train_speed.py --threads 1,2
	$(REF) tests/reference/export_onnx.py $(BENCH)/state-paper.safetensors $(BENCH)/state-paper.onnx
	cd benches/node && ONNXRUNTIME_NODE_INSTALL=skip npm install --no-audit --no-fund --no-package-lock --silent
	node benches/node/predict.mjs $(BENCH)/state-paper.safetensors $(BENCH)/pong-cpu-small.safetensors
	node benches/node/size.mjs pkg
	node benches/node/replay.mjs pkg
	node benches/node/onnx.mjs $(BENCH)/state-paper.safetensors $(BENCH)/state-paper.onnx
	cargo bench -p dpwm --bench onnx -- $(BENCH)/state-paper.safetensors $(BENCH)/state-paper.onnx
	$(MAKE) --no-print-directory bench-numerics

# One iteration of every benchmark that needs no PyTorch (run by .ci/run, so they cannot rot).
bench-smoke: pkg bench-models
	cargo bench --workspace --bench predict -- --test
	cargo bench --workspace --bench plan -- --test
	cargo bench --workspace --bench train_step -- --test
	node benches/node/predict.mjs --reps 1 --warmup-ms 0 $(BENCH)/state-paper.safetensors $(BENCH)/pong-cpu-small.safetensors
	node benches/node/ab.mjs --reps 1 --warmup-ms 0 pkg pkg $(BENCH)/pong-cpu-small.safetensors
	node benches/node/ab.mjs --reps 1 --warmup-ms 0 pkg pkg docs/results/weights/cheetah-run/planning/dpwm.safetensors
	node benches/node/size.mjs --reps 1 pkg
	node benches/node/replay.mjs --rounds 1 --stride 100 pkg
	$(MAKE) --no-print-directory bench-numerics NUMERICS_ARGS="--rounds 1"

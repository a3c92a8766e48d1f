# The README's two commands: `make repro` (the main job) and `make test` (every test).
PY := .venv/bin/python
.PHONY: test repro venv params

venv: $(PY)
$(PY): trainer/collect/requirements.txt
	python3 -m venv .venv
	$(PY) -m pip install --quiet -r trainer/collect/requirements.txt
	touch $(PY)

test: venv
	cargo test --workspace

repro: venv
	cargo run --release -p dpwm-trainer --bin dpwm -- repro --quick

params:
	cargo run --release -p dpwm --example params

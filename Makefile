# The two commands of the README: `make demo` (the main job) and `make test` (every test).
.PHONY: test params

test:
	cargo test --workspace

params:
	cargo run --release -p dpwm --example params

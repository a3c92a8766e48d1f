name: ci
on:
  push:
    branches: [main]
  pull_request:
jobs:
  ci:
    # A non-root user with passwordless sudo: scripts/setup.sh installs system packages through
    # sudo, and finds the preinstalled Google Chrome (Ubuntu's chromium package is a snap stub).
    runs-on: ubuntu-latest
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      # The toolchain pkg/ was built with: CI fails when its rebuild differs from the committed one.
      - uses: dtolnay/rust-toolchain@master
        with:
          toolchain: "1.95.0"
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - uses: actions/setup-node@v4
        with:
          node-version: "20"
      - uses: Swatinem/rust-cache@v2
      - run: bash .ci/run

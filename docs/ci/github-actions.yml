# gearscope recordings as regression baselines in GitHub Actions (copy to
# .github/workflows/baselines.yml). It builds gearscope, records the paper's three 237-rpm
# runs (short), verifies each with `rerun rrd verify`, compares them with the baselines
# committed under tests/baselines/ (`gearscope compare`, which fails the job and names what
# moved, by how much and where), and keeps the recordings as artifacts.
# The project's own CI runs the same script (scripts/baselines.sh, called by
# scripts/test.sh), so this example is exercised on every commit.
name: recording baselines
on: [push, pull_request]
jobs:
  baselines:
    runs-on: ubuntu-24.04
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@master
        with:
          toolchain: "1.95"
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Rerun's CLI (the same version as the SDK gearscope records with)
        run: pip install rerun-sdk==0.36.3
      - name: Build gearscope (headless)
        run: cargo build --release --locked --no-default-features
      - name: Record, verify and compare with tests/baselines/
        env:
          GEARSCOPE: target/release/gearscope
          RERUN: rerun
          OUT_DIR: recordings
        run: bash scripts/baselines.sh
      - name: Keep the recordings
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: recordings
          path: recordings/*.rrd

# Both grids across machines (src/maddpgx/grids.py): one job per train stage (train@, train_maddpg@) trains it
# and uploads its bundle (its git-kept outputs and dvc.lock entry, scripts/bundles.py) as an artefact; one job
# downloads them all, assembles them (each only if DVC then sees its stage as up to date), runs the rest of
# the pipeline, training nothing, and uploads the grid and the report. No secrets, no DVC remote.
# The commands are those of scripts/worker.sh and `make assemble`, which tests/test_scale_out.py runs.
name: grid

on:
  workflow_dispatch:

env:
  DVC_NO_ANALYTICS: "1"

jobs:
  train:
    runs-on: ubuntu-latest
    timeout-minutes: 360
    strategy:
      fail-fast: false
      matrix:
        grid: [port, maddpg]
        config:
          - normal
          - pred
          - prey
          - pred_dropout_actor
          - prey_dropout_actor
          - pred_dropout_critic
          - prey_dropout_critic
          - pred_online
          - pred_online_all
          - prey_online
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install
        run: |
          python -m venv .venv
          .venv/bin/pip install torch==2.13.0 --index-url https://download.pytorch.org/whl/cpu
          .venv/bin/pip install -e '.[dev]'
          touch .venv/.installed
      - name: Train ${{ matrix.config }} of the ${{ matrix.grid }} grid and bundle it
        run: make worker GRID=${{ matrix.grid }} CONFIGS=${{ matrix.config }}
      - uses: actions/upload-artifact@v4
        with:
          name: bundle-${{ matrix.grid }}-${{ matrix.config }}
          path: bundles/

  assemble:
    needs: train
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install
        run: |
          python -m venv .venv
          .venv/bin/pip install torch==2.13.0 --index-url https://download.pytorch.org/whl/cpu
          .venv/bin/pip install -e '.[dev]'
          touch .venv/.installed
      - uses: actions/download-artifact@v4
        with:
          pattern: bundle-*
          path: bundles/
          merge-multiple: true
      - name: Assemble (takes every train stage's bundle, runs the downstream stages)
        run: |
          make assemble 2>&1 | tee assemble.log
          if grep -q "Running stage 'train" assemble.log; then echo "a train stage ran" >&2; exit 1; fi
      - uses: actions/upload-artifact@v4
        with:
          name: grid-and-report
          path: |
            dvc.lock
            data/
            reports/

# Both grids across machines (src/maddpgx/grids.py): one job per train stage (train@, train_maddpg@) pushes its outputs and run-cache entry
# to the DVC remote; one job assembles the report with `dvc repro --pull`, training nothing.
# The commands are those of scripts/worker.sh and `make assemble`, which tests/test_scale_out.py runs.
#
# Remote credentials come from repository secrets only (nothing secret is written to the repo):
#   DVC_REMOTE_URL         e.g. s3://my-bucket/maddpgx
#   AWS_ACCESS_KEY_ID      for an S3 remote
#   AWS_SECRET_ACCESS_KEY
name: grid

on:
  workflow_dispatch:

env:
  DVC_NO_ANALYTICS: "1"
  AWS_ACCESS_KEY_ID: ${{ secrets.AWS_ACCESS_KEY_ID }}
  AWS_SECRET_ACCESS_KEY: ${{ secrets.AWS_SECRET_ACCESS_KEY }}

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
          .venv/bin/pip install -e '.[dev]' 'dvc[s3]'
          touch .venv/.installed
      - name: Point DVC at the remote (local config, not committed)
        run: .venv/bin/dvc remote add --local -d -f shared "${{ secrets.DVC_REMOTE_URL }}"
      - name: Train ${{ matrix.config }} of the ${{ matrix.grid }} grid and push it with the run cache
        run: make worker GRID=${{ matrix.grid }} CONFIGS=${{ matrix.config }}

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
          .venv/bin/pip install -e '.[dev]' 'dvc[s3]'
          touch .venv/.installed
      - name: Point DVC at the remote
        run: .venv/bin/dvc remote add --local -d -f shared "${{ secrets.DVC_REMOTE_URL }}"
      - name: Assemble (restores every train stage from the run cache, runs the downstream stages)
        run: |
          make assemble 2>&1 | tee assemble.log
          if grep -q "Running stage 'train" assemble.log; then echo "a train stage ran" >&2; exit 1; fi
      - uses: actions/upload-artifact@v4
        with:
          name: report
          path: reports/

# Runs the tests and the small profile of the pipeline, uploads its report as an artefact, and writes
# the params and metrics diffs against the base branch into the job summary. The commands are the
# ones tests/test_pipeline.py runs.
name: pipeline

on:
  pull_request:
  push:
    branches: [main]

jobs:
  smoke:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    env:
      DVC_NO_ANALYTICS: "1"
    steps:
      - uses: actions/checkout@v4
        with:
          fetch-depth: 0  # dvc metrics diff needs the base branch's commits
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install
        # torch 2.13.0 from PyTorch's CPU index: PyPI's default wheel is a multi-GB CUDA build.
        run: |
          python -m venv .venv
          .venv/bin/pip install torch==2.13.0 --index-url https://download.pytorch.org/whl/cpu
          make install
      - name: Tests
        run: make test
      - name: Small profile of the pipeline (make smoke)
        run: make smoke JOBS=2
      - name: Upload the report
        uses: actions/upload-artifact@v4
        with:
          name: smoke-report
          path: .smoke/reports/
      - name: Diffs against the base branch (committed results)
        if: github.event_name == 'pull_request'
        run: |
          base="origin/${{ github.base_ref }}"
          {
            echo "## Params changed against ${base}"
            .venv/bin/dvc params diff --md "$base"
            echo
            echo "## Metrics changed against ${base} (reports/metrics/, as committed)"
            .venv/bin/dvc metrics diff --md "$base"
            echo
            echo "## Small profile: metrics"
            (cd .smoke && ../.venv/bin/dvc metrics show --md)
          } >> "$GITHUB_STEP_SUMMARY"

"""DVC stage history_probe: would an approximator that reads a history predict better? (issue #43)

Plays params.extra.yaml's ``history_probe.config`` (the grid's final policies, both sides reading one
observation), and fits and scores fresh approximators of each side's enemies for every window of
``history_probe.histories`` (src/maddpgx/analysis/history_probe.py); writes reports/history_probe.csv, one row
per mode, side, window, seed and enemy. With no ``history_probe`` it writes the header alone.
"""

from __future__ import annotations

import sys

import pandas as pd
import torch

from maddpgx.analysis.history_probe import COLUMNS, history_probe
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.extra_runs import load_extra
from maddpgx.summary import load_models


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, extra="params.extra.yaml", out="reports/history_probe.csv")
    extra, _ = load_extra(args.extra)
    settings = extra.history_probe
    table = pd.DataFrame(columns=COLUMNS)
    if settings is not None:
        spec = extra.grid_spec()
        params = load_params(spec.params_file)
        crossplay = params.require_crossplay()
        models = load_models(f"{spec.data_dir}/summary/policies/{settings.config}.pt")
        torch.set_num_threads(1)  # small networks: see stages/train.py
        table = history_probe(params, settings.config, models, settings.episodes, crossplay.seed,
                              settings.histories, settings.fit_steps)[COLUMNS]  # fmt: skip
    write_text(args.out, table.to_csv(index=False))


if __name__ == "__main__":
    sys.exit(main())

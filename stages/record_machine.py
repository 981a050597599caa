"""The second command of a train_extra@<block> stage: which machine trained the block.

    python stages/record_machine.py --out data/extra/<block>/machine.json

Written after the block's logs, so a failed run records nothing; git keeps it beside the summaries.
"""

from __future__ import annotations

import argparse
import json
import sys

from maddpgx.atomic import write_text
from maddpgx.cli import guarded
from maddpgx.machine import describe


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    write_text(args.out, json.dumps(describe(), indent=2) + "\n")


if __name__ == "__main__":
    sys.exit(main())

"""The errors a stage turns into one line and a non-zero exit (see maddpgx.cli)."""

from __future__ import annotations


class ParamsError(ValueError):
    """A params file that cannot be used; the message is one line for the user."""


class LogError(ValueError):
    """An input file (reward log, counts, model, paper tables) that cannot be used; names the file."""


class NumericsError(RuntimeError):
    """A NaN or inf in training; the message names config, seed, agent, episode and quantity."""


class OutputError(ValueError):
    """An output location that cannot be written; names the folder."""

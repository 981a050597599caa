"""maddpgx: MADDPG and MADDPGX (opponent approximation, dropout) on MPE simple_tag."""

__version__ = "0.1.0"

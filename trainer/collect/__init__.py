"""Dataset collectors for dpwm: DeepMind Control states and ALE Pong frames.

Run as ``python -m collect dmc|pong ...`` from ``trainer/`` (see ``docs/data-format.md``).
"""

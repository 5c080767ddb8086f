"""The project's version: part of every result's fingerprint (setup.py reads it from here).

Bump it when a change alters what a trial computes without changing any parameter (a bug
fix in the loop, the physics, the senses): every stored trial and cached result made by
the older code then stops matching and is recomputed instead of being reused.
"""

__version__ = "0.4.0"

"""Behaviours: one module per behaviour kind, each a function of the Percept to a wheel command."""

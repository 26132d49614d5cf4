"""Pipelines: a part file carried through the models (the roof may import every package).

- :mod:`thinwall.pipelines.sle`: SLE inputs, predictions and the benchmark of a part.
"""

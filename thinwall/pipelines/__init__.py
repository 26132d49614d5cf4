"""Roof pipelines: the whole chain of the lower packages run on one :class:`thinwall.parts.Part`.

Each module is one chain (``control``: the support controllers on a part) and is imported
on its own; this package imports nothing eagerly.
"""

"""Figures (matplotlib, the ``plot`` extra): one module per topic, reached from compute code only
inside the function that draws.
"""

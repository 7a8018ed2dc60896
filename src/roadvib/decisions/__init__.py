"""What to do about it: road condition (``condition``), where to repair (``locate``), repairs and
their plan (``repair``, ``plan``, ``grinding``) and suspension tuning (``tuning``,
``tuning_problem``).
"""

"""The HTML report (jinja2, the ``report`` extra): ``html`` writes it, ``content`` holds its text.
"""

"""Chord-type (moving reference) profilometers: what a device measures (``measurement``), the true
profile rebuilt through its transfer function (``reconstruct``) and run-to-run comparison
(``compare``, AASHTO R 56).
"""

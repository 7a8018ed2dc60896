"""How the vehicle responds: spectral response ``|H|²S`` (``spectral``), the time domain
(``timedomain``), ISO 2631-1 comfort (``comfort``), along the road (``along``) and critical speeds
and harmful wavelengths (``critical``).
"""

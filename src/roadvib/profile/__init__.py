"""Road profiles: the frozen :class:`Profile` (``base``), data quality checks (``quality``:
gaps, spikes, spacing) and synthetic roads (``generate``: ISO 8608, the paper's undulating road).
"""

from roadvib.profile.base import Event, Profile

__all__ = ["Event", "Profile"]

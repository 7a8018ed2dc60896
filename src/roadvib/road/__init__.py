"""What the road is like: roughness (IRI, ride number, profilograph, localized roughness,
straightedge), whether a profile looks like a road at all (``plausibility``), its spectrum (PSD, ISO 8608 class, spectral signature) and the road input of the
spectral method (one track ``input_spectrum``, two tracks ``coherence``).
"""

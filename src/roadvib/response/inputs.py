"""The road input of a vehicle: its wheel tracks' cross-spectral model on a road.

The road-only parts (PSD sources, the coherence models, measured two-track spectra) are in
:mod:`roadvib.road.input_spectrum` and :mod:`roadvib.road.coherence`; this module joins
them with a vehicle (which tracks its inputs run on, how far apart), as the response
layer may (docs/architecture.md).
"""

from __future__ import annotations

import numpy as np

from roadvib.errors import ParameterError
from roadvib.profile import Profile
from roadvib.road.input_spectrum import DEFAULT_BAND, RoadSpectrum, TrackInputs, two_track_input
from roadvib.vehicle.base import VehicleModel
from roadvib.vocab import CoherenceModel

__all__ = ["track_inputs", "track_width_m"]


def track_width_m(model: VehicleModel) -> float | None:
    """Distance between the left and right wheel paths of a vehicle, m: the mean of the
    front and rear track widths of a full car (of the host of a seated vehicle); None for
    planar models (one wheel path)."""
    host = getattr(model, "host", None)
    if isinstance(host, VehicleModel):
        return track_width_m(host)
    p = model.params
    widths = [float(w) for a in ("front_track_m", "rear_track_m") if (w := getattr(p, a, None)) is not None]
    return float(np.mean(widths)) if widths else None


_width_of = track_width_m  # shadowed by the parameter of track_inputs


def track_inputs(
    road: RoadSpectrum | Profile,
    model: VehicleModel,
    *,
    coherence: CoherenceModel | None = None,
    track_width_m: float | None = None,
    track: int = 0,
    band: tuple[float, float] = DEFAULT_BAND,
) -> TrackInputs:
    """The left/right input model of a two-track vehicle on a road
    (:func:`roadvib.road.input_spectrum.two_track_input`).

    Parameters
    ----------
    road
        A :class:`~roadvib.road.input_spectrum.RoadSpectrum` (both tracks have it) or a
        :class:`~roadvib.profile.base.Profile` (with >= 2 tracks: the measured spectra of
        tracks 0 and 1; else its track ``track``'s spectrum).
    model
        The vehicle (inputs on tracks 0 and 1).
    coherence
        ``None`` (automatic: ``"measured"`` for a profile with >= 2 tracks, ``"identical"``
        for a one-track profile, ``"isotropic"`` otherwise) or one of
        :data:`roadvib.vocab.COHERENCE_MODELS`.
    track_width_m
        Wheel-path distance for the isotropic model, m (default the vehicle's, see
        :func:`track_width_m`).
    track
        Profile track whose PSD feeds a model coherence.
    band
        Spatial band, cycles/m (PSD estimation and the waviness fit).
    """
    tracks = set(np.asarray(model.input_tracks(), dtype=int).tolist())
    if not tracks <= {0, 1}:
        raise ParameterError("vehicle", f"{model.name} has inputs on tracks other than 0 and 1")
    width = _width_of(model) if track_width_m is None else track_width_m
    return two_track_input(road, coherence=coherence, track_width_m=width, track=track, band=band,
                           vehicle=model.name)

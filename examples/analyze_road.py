"""Example: the main job from Python, then a closer look at one result.

Run: ``python examples/analyze_road.py [PROFILE] [OUTDIR]`` (default: the built-in measured
profile, ``example-out/``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import roadvib
from roadvib.data import example_profile_path
from roadvib.response.spectral import response
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.vehicle import load_vehicle


def main() -> None:
    src = Path(sys.argv[1]) if len(sys.argv) > 1 else example_profile_path()
    out = Path(sys.argv[2]) if len(sys.argv) > 2 else Path("example-out")

    res = roadvib.analyze(src, vehicle="barbosa2012", speed_m_s=120 / 3.6)
    s = res.summary()
    print(f"{s['name']}: {s['length_m']:.0f} m, mean IRI {s['mean_iri_m_per_km']:.2f} m/km, "
          f"ISO 8608 class {s['iso8608_class']}, a_w {s['a_w_m_s2']:.3f} m/s² ({s['comfort_class']})")
    print(res.to_frame().to_string(index=False))          # IRI per 100 m segment
    print("report:", res.report(out))

    # the same car on ISO 8608 class C at three speeds (spectral method)
    car = load_vehicle("barbosa2012")
    r = response(car, RoadSpectrum.iso_class("C"), [25.6 / 3.6, 86 / 3.6, 120 / 3.6],
                 outputs=["heave_acceleration", "pitch_acceleration"])
    for k, v in enumerate(r.speeds_m_s):
        print(f"class C at {v * 3.6:5.1f} km/h: heave {r.rms[0, k]:.3f} m/s², pitch {r.rms[1, k]:.3f} rad/s²")


if __name__ == "__main__":
    main()

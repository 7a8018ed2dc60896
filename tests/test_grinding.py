"""Grinding simulation with machine limits (roadvib.decisions.grinding, the "grind" repair)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from roadvib.decisions.grinding import grind, parse_grind_target
from roadvib.decisions.repair import Repair, apply_repairs
from roadvib.errors import ParameterError
from roadvib.profile import Profile
from roadvib.profile.generate import iso8608_profile
from roadvib.road.roughness import iri, iri_segments

DX = 0.025


def _bump_road(height: float, n_bump: int = 4, n: int = 2001) -> Profile:
    z = np.zeros(n)
    z[1000:1000 + n_bump] = height
    return Profile.from_arrays(z, DX)


@settings(max_examples=40, deadline=None)
@given(
    z=arrays(np.float64, st.integers(40, 400), elements=st.floats(-0.05, 0.05)),
    depth=st.floats(1e-4, 0.02),
    head=st.one_of(st.none(), st.floats(0.02, 2.0)),
    tol=st.floats(0.0, 0.01),
    ref=st.floats(0.1, 10.0),
)
def test_grinding_only_lowers_and_never_deeper_than_the_limit(z, depth, head, tol, ref):
    p = Profile.from_arrays(z, DX)
    r = Repair(p.start, p.end, method="grind", reference_m=ref, tolerance_m=tol,
               max_depth_m=depth, head_length_m=head)
    g = r.apply(p).elevation
    cut = p.elevation - g
    assert np.all(cut >= 0.0)                 # material is only removed
    assert np.all(cut <= depth * (1 + 1e-12))  # never deeper than the machine allows


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    depth=st.floats(2e-4, 0.01),
    head=st.one_of(st.none(), st.floats(0.05, 3.0)),
    limit=st.floats(0.5, 6.0),
)
def test_targeted_grinding_keeps_the_invariants(seed, depth, head, limit):
    p = iso8608_profile(120.0, 0.05, iso_class="C", seed=seed)
    r = grind(p, max_depth_m=depth, head_length_m=head, target=f"iri<={limit}",
              segment_length_m=40.0)
    cut = r.depth_m
    assert np.all(cut >= 0.0) and np.all(cut <= depth * (1 + 1e-12))
    after = r.indexes_after["iri_m_per_km"][0]
    np.testing.assert_array_equal(r.met, after <= limit + 1e-12)


def test_bump_within_depth_is_ground_to_its_reference():
    # a 4-sample plateau of height H under a 305-sample moving average (7.62 m at 25 mm):
    # the reference over the bump is H * 4/305, so the cut is H (1 - 4/305), flat on top
    h = 0.004
    r = grind(_bump_road(h), max_depth_m=0.01, head_length_m=None)
    g = r.ground.elevation[0]
    np.testing.assert_allclose(g[1000:1004], h * 4 / 305, rtol=1e-12)
    np.testing.assert_array_equal(np.delete(g, range(1000, 1004)), 0.0)
    assert r.overall_iri_after_m_per_km[0] < 0.05 * r.overall_iri_before_m_per_km[0]


def test_bump_deeper_than_the_limit_is_cut_by_the_limit_only():
    h, d = 0.012, 0.003
    r = grind(_bump_road(h), max_depth_m=d, head_length_m=None)
    g = r.ground.elevation[0]
    np.testing.assert_allclose(g[1000:1004], h - d, rtol=1e-12)
    assert r.deepest_cut_m == pytest.approx(d, rel=1e-12)
    assert r.ground_length_m[0] == pytest.approx(4 * DX)


def test_head_bridges_a_dip_shorter_than_itself():
    # two bumps 0.2 m apart: a 1 m head cannot drop into the gap, so it leaves the gap
    # alone (the surface is never raised) and cuts the bumps to the same flat level
    z = np.zeros(2001)
    z[1000:1004] = 0.004
    z[1012:1016] = 0.004
    p = Profile.from_arrays(z, DX)
    point = grind(p, max_depth_m=0.01, head_length_m=None).ground.elevation[0]
    head = grind(p, max_depth_m=0.01, head_length_m=1.0).ground.elevation[0]
    assert np.all(head <= z) and np.all(head >= point - 1e-15)
    np.testing.assert_allclose(head[1000:1016][z[1000:1016] > 0], np.max(point[1000:1016]))


def test_target_grinds_only_failing_segments_and_meets_it():
    p = iso8608_profile(600.0, DX, iso_class="A", seed=4)
    z = p.elevation[0].copy()
    z[int(250 / DX):int(250 / DX) + 8] += 0.006   # a bump in segment 200-300 m
    p = p.with_elevation(z)
    before = grind(p, target="iri<=100").indexes_before["iri_m_per_km"][0]
    limit = float(np.sort(before)[-2]) + 0.01     # only the bumped segment fails
    r = grind(p, target=f"iri<={limit}", max_depth_m=0.01)
    assert len(r.repairs) == 1 and r.repairs[0].start_m == pytest.approx(200.0)
    # the result is the listed repairs applied to the road (one implementation)
    np.testing.assert_allclose(apply_repairs(p, r.repairs).elevation, r.ground.elevation, rtol=0, atol=1e-15)
    assert bool(np.all(r.met))
    after = r.indexes_after["iri_m_per_km"][0]
    assert np.max(after) <= limit
    cut = r.depth_m[0]
    assert np.all(cut[(p.distance < 200) | (p.distance > 300)] == 0)
    # the least grinding: a slightly larger tolerance no longer meets the target
    tol = r.repairs[0].tolerance_m
    assert tol > 0
    looser = replace(r.repairs[0], tolerance_m=tol + 2e-5).apply(p)  # 0.02 mm less cut
    seg = iri_segments(looser, segment_length=100.0).iri_m_per_km[0, 2]
    assert seg > limit


def test_depth_limited_target_is_reported_not_met():
    p = _bump_road(0.05)
    r = grind(p, target="iri<=0.01", max_depth_m=0.001)
    assert not bool(np.all(r.met))
    assert r.deepest_cut_m == pytest.approx(0.001)


def test_result_api_and_errors():
    r = grind(_bump_road(0.004))
    assert "GrindResult(1 grind(s)" in repr(r)
    d = r.to_dict()
    assert d["tracks"][0]["segments"][0]["iri_m_per_km_before"] > d["tracks"][0]["segments"][0]["iri_m_per_km_after"]
    assert set(r.to_frame().columns) >= {"track", "start_m", "iri_m_per_km_after", "met"}
    assert r.overall_iri_before_m_per_km[0] == pytest.approx(iri(r.before.elevation[0], DX))
    assert parse_grind_target("iri<=126.72in/mi").value == pytest.approx(2.0)
    with pytest.raises(ParameterError, match="max_depth_m"):
        grind(_bump_road(0.004), max_depth_m=0.0)
    with pytest.raises(ParameterError, match="--target"):
        parse_grind_target("pi<=3")

"""The keyframe suite's learner math (Cui et al. 2024): preprocessing, GMM/GMR, action features,
feature matching, keyframe detection and the eq. 11–12 errors, on synthetic data with known
answers (no simulator).
"""

from __future__ import annotations

import json
import zlib

import gmr as gmr_pkg
import numpy as np
import pytest

from lfd_bench.suites.keyframe.learner.errors import pose_error, position_error, wrap_deg
from lfd_bench.suites.keyframe.learner.features import (
    action_features,
    circumradius,
    classify,
    sme_points,
)
from lfd_bench.suites.keyframe.learner.gmm import (
    GMMModel,
    choose_k_bic,
    fit_gmm,
    fit_primitive,
    time_normalise,
)
from lfd_bench.suites.keyframe.learner.gmr import condition, generalised_trajectory, gmr
from lfd_bench.suites.keyframe.learner.keyframes import (
    detect_jaw_events,
    detect_keyframes,
    segment_stream,
)
from lfd_bench.suites.keyframe.learner.matching import Template, match
from lfd_bench.suites.keyframe.learner.preprocess import fill_gaps, preprocess, remove_outliers
from lfd_bench.suites.keyframe.paper_tables import TABLE_2

# Cui et al. (2024) Table 2: left-arm circle demonstration.
A, B, C = (np.array(p.position_mm) for p in TABLE_2.points)
A_POSE, C_POSE = TABLE_2.points[0].euler_zyx_deg, TABLE_2.points[2].euler_zyx_deg


def arc(n: int, radius: float = 200.0) -> np.ndarray:
    s = np.linspace(0.0, np.pi, n)
    return np.column_stack([radius * np.cos(s), radius * np.sin(s), 0.3 * radius * s / np.pi])


@pytest.fixture(scope="module")
def arc_model() -> GMMModel:
    rng = np.random.default_rng(7)
    demos = [arc(100 + 7 * i) + rng.normal(0.0, 2.0, (100 + 7 * i, 3)) for i in range(10)]
    return fit_primitive(demos, 10)


# --- preprocessing -------------------------------------------------------------------------------


def test_preprocess_removes_spikes_fills_short_gaps_and_reports_long_ones():
    fs = 100.0
    t = np.arange(600) / fs
    truth = np.column_stack([100 * np.sin(t), 50 * np.cos(2 * t), 10 * t])
    x = truth + np.random.default_rng(0).normal(0.0, 0.5, truth.shape)
    x[100] += 40.0
    x[250, 1] -= 30.0
    x[300:305] = np.nan
    x[400:430] = np.nan
    out = preprocess(x, fs)
    assert out.outliers[100].all() and out.outliers[250, 1]
    assert any(a <= 300 and 305 <= b for a, b in out.gaps.filled)
    assert any(a <= 100 < b for a, b in out.gaps.filled)
    assert out.gaps.unfilled == [(400, 430)]
    assert np.isnan(out.data[400:430]).all()
    ok = ~np.isnan(out.data).any(axis=1)
    assert np.abs(out.data[ok] - truth[ok]).max() < 1.5  # spikes of 30-40 mm gone, noise damped
    again = preprocess(x, fs)
    np.testing.assert_array_equal(np.nan_to_num(again.data), np.nan_to_num(out.data))


def test_fill_gaps_leaves_edge_gaps_and_interpolates_smoothly():
    x = np.linspace(0.0, 10.0, 50) ** 2
    x[[0, 1]] = np.nan
    x[20:24] = np.nan
    filled, report = fill_gaps(x, max_gap=4)
    assert report.unfilled == [(0, 2)] and report.filled == [(20, 24)]
    np.testing.assert_allclose(filled[20:24], np.linspace(0.0, 10.0, 50)[20:24] ** 2, rtol=0.01)
    clean, mask = remove_outliers(np.linspace(0.0, 1.0, 40))
    assert not mask.any() and np.isfinite(clean).all()


# --- GMM / GMR -----------------------------------------------------------------------------------


def test_gmr_reproduces_the_demonstrated_arc(arc_model):
    traj = generalised_trajectory(arc_model, 200)
    err = np.linalg.norm(traj - arc(200), axis=1)
    assert err.max() < 4.0 and err.mean() < 1.5  # mm, from 2 mm noise per coordinate


def test_bic_picks_the_generating_number_of_components():
    rng = np.random.default_rng(3)
    centres = np.array([[0.1, 0.0, 0.0], [0.5, 100.0, 50.0], [0.9, 0.0, 100.0]])
    data = np.vstack([c + rng.normal(0.0, [0.03, 5.0, 5.0], (150, 3)) for c in centres])
    k, bics = choose_k_bic(data, range(1, 7))
    assert k == 3
    assert bics[3] < bics[2] and bics[3] < bics[6]


def test_gmr_agrees_with_the_gmr_package(arc_model):
    t = np.linspace(-0.05, 1.05, 37)
    ref = gmr_pkg.GMM(
        arc_model.n_components, arc_model.priors, arc_model.means, arc_model.covariances
    )
    mean, cov = gmr(arc_model, t, covariance="total")
    np.testing.assert_allclose(mean, ref.predict([0], t[:, None]), rtol=0, atol=1e-9)
    h, means, covs = condition(arc_model, t)
    paper_mean, paper_cov = gmr(arc_model, t, covariance="paper")
    np.testing.assert_allclose(paper_mean, mean, rtol=0, atol=1e-9)
    for n in (0, 12, 36):
        cond = ref.condition([0], [t[n]])
        np.testing.assert_allclose(h[n], cond.priors, rtol=0, atol=1e-9)
        np.testing.assert_allclose(means[n], cond.means, rtol=0, atol=1e-9)
        np.testing.assert_allclose(covs, cond.covariances, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(cov[n], cond.to_mvn().covariance, rtol=1e-7, atol=1e-9)
        eq9 = np.einsum("k,kab->ab", cond.priors**2, cond.covariances)
        np.testing.assert_allclose(paper_cov[n], eq9, rtol=1e-9, atol=1e-9)


def test_model_json_round_trip_and_deterministic_fit(arc_model):
    back = GMMModel.from_dict(json.loads(json.dumps(arc_model.to_dict())))
    for name in ("priors", "means", "covariances"):
        np.testing.assert_array_equal(getattr(back, name), getattr(arc_model, name))
    data = time_normalise([arc(80), arc(90)], 50)
    np.testing.assert_array_equal(fit_gmm(data, 4).means, fit_gmm(data, 4).means)
    with pytest.raises(ValueError):
        GMMModel(np.array([0.5, 0.6]), np.zeros((2, 2)), np.stack([np.eye(2)] * 2))


# --- features ------------------------------------------------------------------------------------


def test_features_of_the_paper_circle():
    f = action_features(A, B, C, A_POSE, C_POSE)
    assert f.se_distance == pytest.approx(2.565, abs=5e-4)  # paper: 2.565 mm
    # Circumradius of the printed points; the paper prints 205.922 mm (see features.py).
    assert f.radius == pytest.approx(236.476, abs=1e-3)
    assert f.pose_change < 3.0  # paper: no change in pose
    cls = classify(f)
    assert (cls.range, cls.path, cls.orientation_changes) == ("large", "arc", False)
    assert cls.label == "large operation/arc" and cls.planning == "cartesian"


def test_circumradius_known_and_degenerate_cases():
    s, m, e = np.array([100.0, 0, 0]), np.array([0, 100.0, 0]), np.array([-100.0, 0, 0])
    assert circumradius(s, m, e) == pytest.approx(100.0)
    assert circumradius(s, np.zeros(3), e) == np.inf  # collinear
    assert circumradius(s, m, s) == pytest.approx(np.linalg.norm(m - s) / 2)  # closed loop
    assert circumradius(s, s, e) == np.inf
    line = np.column_stack([np.linspace(0, 300, 50), np.zeros(50), np.zeros(50)])
    cls = classify(action_features(*sme_points(line)))
    assert cls.label == "large operation/straight line"
    small_turn = action_features(
        np.zeros(3), np.array([20.0, 5, 0]), np.array([40.0, 0, 0]), (0, 0, 0), (0, 0, 45)
    )
    assert classify(small_turn).label == "operation/Euler angle"


# --- matching ------------------------------------------------------------------------------------


def _arc_template(s, e, bulge, euler_s=(0, 0, 0), euler_e=(0, 0, 0), event=None) -> Template:
    s, e = np.asarray(s, float), np.asarray(e, float)
    mid = (s + e) / 2 + np.asarray(bulge, float)
    return Template(s, mid, e, np.asarray(euler_s, float), np.asarray(euler_e, float), event)


# Table 1's 14 primitives, synthetic but with the table's ranges, paths and poses (mm, deg).
ORIGIN, READY = [0, -200, -600], [250, -400, -300]
ORIGIN_POSE, READY_POSE = (0, 0, 90), (0, -45, 135)
LIBRARY = {
    "get_ready": _arc_template(ORIGIN, READY, [0, 60, 0], ORIGIN_POSE, READY_POSE),
    "back_to_origin": _arc_template(READY, ORIGIN, [0, 60, 0], READY_POSE, ORIGIN_POSE),
    "reach_out_line": _arc_template([250, -400, -300], [450, -400, -250], [0, 0, 0]),
    "reach_out_arc": _arc_template([250, -400, -300], [450, -400, -250], [0, 0, 60]),
    "pull_back_line": _arc_template([450, -250, -250], [250, -250, -350], [0, 0, 0]),
    "pull_back_arc": _arc_template([450, -250, -250], [250, -250, -350], [0, 0, -60]),
    "small_op_line": _arc_template([450, -400, -250], [450, -320, -250], [0, 0, 0]),
    "small_op_arc": _arc_template([450, -400, -250], [450, -320, -250], [0, 0, 25]),
    "large_op_line": _arc_template([450, -400, -250], [450, -100, -250], [0, 0, 0]),
    "large_op_arc": _arc_template([450, -400, -250], [450, -100, -250], [0, 0, 90]),
    "op_euler": _arc_template([450, -400, -250], [460, -400, -250], [0, 0, 0], euler_e=(0, 0, 40)),
    "open_jaw": _arc_template([450, -320, -250], [450, -320, -250], [0, 0, 0], event="open_jaw"),
    "close_jaw": _arc_template([450, -320, -250], [450, -320, -250], [0, 0, 0], event="close_jaw"),
    "keyframe": _arc_template([450, -320, -250], [450, -320, -250], [0, 0, 0], event="keyframe"),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(LIBRARY))
def test_each_primitive_matches_itself_when_perturbed(name):
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    t = LIBRARY[name]
    for _ in range(5):
        x = Template(
            t.start + rng.normal(0, 3.0, 3),
            t.middle + rng.normal(0, 3.0, 3),
            t.end + rng.normal(0, 3.0, 3),
            t.euler_start + rng.normal(0, 1.0, 3),
            t.euler_end + rng.normal(0, 1.0, 3),
            t.event,
        )
        result = match(x, LIBRARY)
        assert result.primitive_id == name, result.deviations
        assert result.deviation == min(result.deviations.values())


def test_matching_a_gmr_trajectory_built_template(arc_model):
    lib = dict(LIBRARY)
    lib["demo_arc"] = Template.from_trajectory(generalised_trajectory(arc_model))
    assert match(Template.from_trajectory(arc(150)), lib).primitive_id == "demo_arc"


# --- keyframes -----------------------------------------------------------------------------------


def _angle_stream(fs, duration, gestures, rng):
    t = np.arange(int(duration * fs)) / fs
    angle = 80.0 + 6.0 * np.sin(2 * np.pi * 0.3 * t) + rng.normal(0, 2.0, t.size)
    for centre, width in gestures:  # close to ~15 deg and open again, smooth edges
        angle -= 65.0 * np.exp(-0.5 * ((t - centre) / (width / 2.5)) ** 8)
    return angle


def test_keyframes_detected_at_their_times_and_glitches_ignored():
    fs, rng = 100.0, np.random.default_rng(11)
    centres = [2.0, 5.5, 9.0]
    angle = _angle_stream(fs, 12.0, [(c, 0.4) for c in centres], rng)
    angle[650:652] = 20.0  # a two-sample dropout below the close threshold: not a keyframe
    angle[300] = np.nan
    kfs = detect_keyframes(angle, fs)
    assert len(kfs) == 3
    for kf, c in zip(kfs, centres, strict=True):
        assert abs(kf.time - c) <= 1.0 / fs + 1e-9
    segments = segment_stream(len(angle), kfs)
    assert len(segments) == 4
    assert segments[0][0] == 0 and segments[-1][1] == len(angle)
    assert all(
        s[1] <= k.start and k.stop <= n[0]
        for s, k, n in zip(segments, kfs, segments[1:], strict=False)
    )


def test_jaw_events_share_the_hysteresis():
    fs = 50.0
    t = np.arange(500) / fs
    distance = np.where((t > 3.0) & (t < 6.0), 10.0, 80.0)  # thumb-index distance, mm
    distance[100] = 5.0  # a one-sample glitch
    events = detect_jaw_events(distance, fs, close_below=25.0, open_above=50.0)
    assert [(e.kind, e.index) for e in events] == [("close", 151), ("open", 300)]


# --- errors --------------------------------------------------------------------------------------


def test_position_and_pose_errors_eq_11_12():
    planned = np.array([[0.0, 0, 0], [10, 10, 10]])
    actual = np.array([[1.0, -2, 3], [10, 10, 16]])
    assert position_error(planned, actual) == pytest.approx(((1 + 2 + 3) / 3 + 6 / 3) / 2)
    pe = np.array([[179.0, 0, 10], [0, 0, 0]])
    ae = np.array([[-179.0, 3, 10], [0, 0, -6]])
    assert pose_error(pe, ae) == pytest.approx(((2 + 3) / 3 + 6 / 3) / 2)
    np.testing.assert_allclose(wrap_deg([190.0, -190.0, 180.0]), [-170.0, 170.0, -180.0])

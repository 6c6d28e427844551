"""Table 1's primitive library from the action layer (Cui et al. 2024, §4.2-§4.3, §4.5).

The 14 x 10 takes are recorded once per test process by the motion-capture person (about 40 s
on one core). The library must tell held-out takes apart at the accuracy measured when it was
built (README, keyframe section), its GMR must be the ``gmr`` package's, its file must refuse
another primitive set with one line, the takes must be ordinary demonstration files whose truth
the learner does not read, and the task layer's circle must match "large operation/arc".
"""

from __future__ import annotations

import json
from dataclasses import replace
from functools import cache

import gmr as gmr_pkg
import numpy as np
import pytest

from lfd_bench.demo.record import Demonstration, load_demonstration
from lfd_bench.exceptions import InvalidLibraryFileError
from lfd_bench.suites.keyframe.action_layer import (
    load_action_script,
    record_take,
    shipped_action_layer,
)
from lfd_bench.suites.keyframe.learner import library as lib_mod
from lfd_bench.suites.keyframe.learner.library import (
    TABLE_1,
    PrimitiveLibrary,
    Take,
    fit_library,
    held_out_confusion,
    take_of,
)
from lfd_bench.suites.keyframe.learner.segmentation import arm_recording

HELD_OUT_ACCURACY = 0.85
"""Measured 0.886 (124/140) with the learner's weights when the library was built; a drop
below 0.85 means the library or the matching got worse."""
PAPER_FEATURES_ACCURACY = (0.55, 0.80)
"""Measured 0.679 with |SE|, R and pose alone: the classes told apart only by where they
happen (outcome, large operation, pull back; get ready vs back to origin) are confused."""


@cache
def takes() -> tuple[list[Take], list[str]]:
    demos = shipped_action_layer()
    return [take_of(d) for d in demos], [str(d.meta["truth/primitive"]) for d in demos]


@cache
def library() -> PrimitiveLibrary:
    return fit_library(*takes())


def test_the_action_layer_is_ten_takes_of_each_primitive_of_table_1() -> None:
    spec = load_action_script()
    assert spec.primitive_names == TABLE_1
    _, names = takes()
    assert [names.count(n) for n in TABLE_1] == [10] * 14
    # the takes of one primitive differ by more than noise: amplitudes step small to large
    large_arc = [t for t, n in zip(*takes(), strict=True) if n == "large operation/arc"]
    extents = [t.template().features.extent for t in large_arc]
    assert max(extents) - min(extents) > 100.0


def test_a_take_is_a_demonstration_file_and_its_truth_is_not_read(tmp_path) -> None:
    spec = load_action_script()
    demo = record_take(spec, TABLE_1.index("opening jaw"), 4)
    again = load_demonstration(demo.save(tmp_path / "take.npz"))
    assert again.meta["truth/primitive"] == "opening jaw"
    blind = Demonstration(
        again.task, again.demonstrator, again.demonstrator_version, again.seed,
        {k: s for k, s in again.streams.items() if not k.startswith("truth/")}, again.events,
        {k: v for k, v in again.meta.items() if not k.startswith("truth/")},
    )  # fmt: skip
    a, b = take_of(again), take_of(blind)
    assert a.event == b.event == "open_jaw"
    jaw = arm_recording(again, "right").jaw  # the take starts with the block already held
    assert [k for _, k in jaw] == ["close", "open"] and jaw[0][0] == 0
    np.testing.assert_array_equal(a.positions, b.positions)


def test_held_out_takes_are_matched_at_the_measured_accuracy() -> None:
    c = held_out_confusion(*takes(), test_per_primitive=3)
    assert c.counts.sum() == 140
    assert c.accuracy >= HELD_OUT_ACCURACY, "\n" + c.format()
    for event in ("opening jaw", "closing jaw", "keyframe flag"):  # events, not geometry
        i = TABLE_1.index(event)
        assert c.counts[i, i] == 10, "\n" + c.format()
    paper = held_out_confusion(*takes(), 3, replace(lib_mod.DEFAULT_WEIGHTS, position_weight=0.0))
    lo, hi = PAPER_FEATURES_ACCURACY
    assert lo <= paper.accuracy <= hi, "\n" + paper.format()
    i, j = TABLE_1.index("outcome/straight line"), TABLE_1.index("large operation/straight line")
    assert paper.counts[i, j] + paper.counts[j, i] > 0  # same geometry, different context


def test_library_gmr_is_the_gmr_package() -> None:
    for name in ("large operation/arc", "get ready", "closing jaw"):
        m = library().members[name].model
        ref = gmr_pkg.GMM(m.n_components, m.priors, m.means, m.covariances)
        t = np.linspace(0.0, 1.0, lib_mod.GMM_POINTS)[:, None]
        np.testing.assert_allclose(
            library().members[name].trajectory, ref.predict([0], t) * 1000.0, rtol=0, atol=1e-6
        )
        assert m.n_components == lib_mod.K_BY_HAND[name]


def test_bic_option_chooses_k_and_still_matches_every_take_of_its_own() -> None:
    bic = fit_library(*takes(), bic=True)
    ks = {n: m.model.n_components for n, m in bic.members.items()}
    assert all(k in lib_mod.BIC_RANGE for k in ks.values())
    assert ks != lib_mod.K_BY_HAND
    pairs = zip(*takes(), strict=True)
    hits = sum(bic.match(t.template(), bic.arm).primitive_id == n for t, n in pairs)
    assert hits / 140 >= 0.9


def test_library_file_round_trips_and_refuses_another_primitive_set(tmp_path) -> None:
    path = lib_mod.save(library(), tmp_path / "library.json")
    again = lib_mod.load(path)
    t, names = takes()
    for take in t[::7]:
        x = take.template()
        assert again.match(x, "right").primitive_id == library().match(x, "right").primitive_id
    doc = json.loads(path.read_text())
    doc["primitive_set"] = doc["primitive_set"][:-1]
    (tmp_path / "other.json").write_text(json.dumps(doc))
    with pytest.raises(InvalidLibraryFileError, match="primitive set") as exc:
        lib_mod.load(tmp_path / "other.json")
    assert "\n" not in str(exc.value)
    doc = json.loads(path.read_text())
    del doc["members"]["outcome/arc"]["spread"]
    (tmp_path / "corrupt.json").write_text(json.dumps(doc))
    with pytest.raises(InvalidLibraryFileError, match="malformed primitive library") as exc:
        lib_mod.load(tmp_path / "corrupt.json")
    assert "\n" not in str(exc.value)
    (tmp_path / "cut.json").write_text(path.read_text()[:1000])
    with pytest.raises(InvalidLibraryFileError, match="cannot read") as exc:
        lib_mod.load(tmp_path / "cut.json")
    assert "\n" not in str(exc.value)


def test_left_arm_segments_are_matched_through_the_mirror() -> None:
    t, names = takes()
    take = t[names.index("outcome/arc") + 5].template()
    mirrored = replace(take, start=take.start * lib_mod.MIRROR, middle=take.middle * lib_mod.MIRROR,
                       end=take.end * lib_mod.MIRROR)  # fmt: skip
    assert library().match(mirrored, "left").primitive_id == "outcome/arc"
    assert library().match(mirrored, "left").deviation == pytest.approx(
        library().match(take, "right").deviation
    )


def test_the_task_layer_circle_matches_a_large_operation_arc() -> None:
    """§5.1, Table 2: the drawn circle is "big operation/arc"; both halves (A to B, B to C,
    cut at the keyframes) match that member of the action layer's library."""
    from lfd_bench.harness.pipeline import demo_count, demo_seed, record_demo
    from lfd_bench.learners.base import get_learner
    from lfd_bench.suites import load
    from lfd_bench.tasks import get_task

    load("keyframe")
    task = get_task("keyframe/draw-circle-v1")
    demos = [record_demo(task, demo_seed(777, k)) for k in range(demo_count(task))]
    learner = get_learner("gmm-primitives")
    skill = learner.fit(demos, task, library=library().to_dict())
    moves = [p for p in skill.primitives["left"] if p.path != "hold"]
    assert [p.matched for p in moves] == ["large operation/arc"] * 2, skill.describe()
    with pytest.raises(InvalidLibraryFileError, match="primitive set"):
        learner.fit(demos, task, library=dict(library().to_dict(), primitive_set=["get ready"]))


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda t: t.replace('event = "open"', 'event = "wave"'), "event must be one of"),
        (lambda t: t.replace("sweep_deg = [30.0, 70.0]", "sweep = [30.0, 70.0]", 1),
         "unknown fields"),
        (lambda t: t.replace("duration_s = [1.2, 1.6]", "duration_s = [1.6]", 1), "duration_s"),
        (lambda t: t.replace('arm = "right"', 'arm = "middle"'), "arm must be one of"),
    ],
)  # fmt: skip
def test_a_bad_action_layer_script_is_a_one_line_error(tmp_path, edit, message) -> None:
    from lfd_bench.exceptions import InvalidTaskFileError
    from lfd_bench.suites.keyframe.action_layer import default_script_path

    path = tmp_path / "action-primitives.toml"
    path.write_text(edit(default_script_path().read_text()))
    with pytest.raises(InvalidTaskFileError, match=message) as exc:
        load_action_script(path)
    assert "\n" not in str(exc.value)


def test_reading_a_skill_back_checks_the_runs_library() -> None:
    from lfd_bench.learners.base import get_learner
    from lfd_bench.suites import load
    from lfd_bench.tasks import get_task

    load("keyframe")
    other = dict(library().to_dict(), primitive_set=list(TABLE_1[:-1]))
    with pytest.raises(InvalidLibraryFileError, match=r"missing \['keyframe flag'\]"):
        get_learner("gmm-primitives").skill_from_dict({}, get_task("keyframe/draw-circle-v1"),
                                                      library=other)  # fmt: skip


PAPER_POINTS_MATCHED = {
    "ABC": "operation/Euler angle",
    "A": "small operation/arc",
    "B": "outcome/arc",
    "C": "large operation/arc",
    "D": "outcome/arc",
    "E": "outcome/arc",
    "F": "large operation/arc",
    "G": "large operation/straight line",
    "H": "outcome/arc",
    "I": "small operation/straight line",
    "J": "pull back/arc",
}
"""What the library makes of the paper's own S, M, E triples (Tables 2 and 5), as the README's
keyframe section reports them beside the paper's labels: 5 of Table 5's 10 as the paper names
them (A, B, C, F, G); the circle as one triple (|SE| 2.6 mm) is nearest the twist."""


def test_the_papers_own_points_match_as_the_readme_reports() -> None:
    from lfd_bench.suites.keyframe.paper_tables import match_paper_segments

    rows = match_paper_segments(library())
    assert {r.segment.name: r.matched for r in rows} == PAPER_POINTS_MATCHED

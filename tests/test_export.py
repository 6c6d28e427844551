"""lfd-bench export: robomimic-style HDF5 and LeRobot v2.0 datasets, read back with h5py and
pyarrow; demonstrations round-trip losslessly and a learner fits from them; reruns of trials
reproduce their records; bad input is one line and exit 2 and leaves --out alone."""

from __future__ import annotations

import json
import shutil
import sys

import numpy as np
import pytest

from lfd_bench.cli import main
from lfd_bench.demo.record import Demonstration, Event, Stream
from lfd_bench.export import (
    EXPORT_FORMAT,
    Episode,
    demo_episode,
    export_run,
    read_demonstrations,
    resample_zoh,
    write_lerobot,
    write_robomimic,
)
from lfd_bench.learners.base import fit, get_learner
from lfd_bench.tasks import get_task

h5py = pytest.importorskip("h5py")
pq = pytest.importorskip("pyarrow.parquet")

PICK = "kinesthetic/pick-place-block-v1"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A 2-trial kinesthetic run folder (dmp, oracle perception: a few seconds)."""
    out = tmp_path_factory.mktemp("exp") / "run"
    argv = ["run", PICK, "--learner", "dmp", "--trials", "2", "--perception", "oracle"]
    assert main([*argv, "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def trials_h5(run_dir, tmp_path_factory):
    path = tmp_path_factory.mktemp("rm") / "trials.hdf5"
    argv = ["export", str(run_dir), "--format", "robomimic", "--what", "trials"]
    assert main([*argv, "--out", str(path)]) == 0
    return path


def _records(run_dir):
    lines = (run_dir / "trials.jsonl").read_text().splitlines()
    return {json.loads(line)["trial"]: json.loads(line) for line in lines if line.strip()}


def test_zero_order_hold_never_interpolates():
    t = np.array([0.0, 10.0])
    x = np.array([[0.0], [1.0]])
    ticks = np.array([0.0, 0.04, 9.96, 10.0, 10.04])
    assert resample_zoh(t, x, ticks)[:, 0].tolist() == [0.0, 0.0, 0.0, 1.0, 1.0]


def test_robomimic_demo_round_trip_and_fit(run_dir, tmp_path):
    from lfd_bench.demo.record import load_demonstration

    original = load_demonstration(run_dir / "demos" / "kinesthetic__pick-place-block-v1.0.npz")
    path = tmp_path / "demos.hdf5"
    assert export_run(run_dir, path, "robomimic", "demos", quiet=True) == [path]
    with h5py.File(path, "r") as f:
        data = f["data"]
        assert json.loads(data.attrs["env_args"])["env_name"] == "lfd_bench/" + PICK.replace(
            "/", "-"
        )
        stamp = json.loads(data.attrs["lfd_bench"])
        assert stamp["export_format"] == EXPORT_FORMAT
        assert stamp["tasks"] == {PICK: 1} and "mujoco" in stamp["versions"]
        demo = data["demo_0"]
        n = int(demo.attrs["num_samples"])
        assert data.attrs["total"] == n
        assert demo["actions"].shape == (n, 7)  # 6 joints + the gripper command, the env's
        assert set(demo["obs"]) == {
            "robot.qpos", "robot.gripper", "robot.tcp_pose", "object.block.pose",
            "object.box.pose",
        }  # fmt: skip
        # Poses seen twice (start and end) are held, not interpolated between.
        block = demo["obs/object.block.pose"][()]
        raw = original.streams["object/block/pose"].x
        assert all(any(np.array_equal(row, r) for r in raw) for row in block)
        assert np.diff(demo["timestamps"][()]) == pytest.approx(0.04)
        # The action is the next tick's joints; the gripper closes once and opens once.
        q = demo["obs/robot.qpos"][()]
        np.testing.assert_array_equal(demo["actions"][:-1, :6], q[1:])
        grip = demo["actions"][:, 6]
        assert set(np.unique(grip)) == {0.0, 1.0} and np.count_nonzero(np.diff(grip)) == 2
        assert demo["rewards"][-1] == 1.0 and demo["dones"][-1] == 1
        assert "truth" not in json.dumps(list(demo["obs"]))
        assert "lfd_bench" in demo  # the raw record, truth streams included
    (back,) = read_demonstrations(path)
    assert (back.task, back.demonstrator, back.demonstrator_version, back.seed) == (
        original.task, original.demonstrator, original.demonstrator_version, original.seed,
    )  # fmt: skip
    assert back.events == original.events and back.meta == original.meta
    assert sorted(back.streams) == sorted(original.streams)
    for name, s in original.streams.items():
        np.testing.assert_array_equal(back.streams[name].t, s.t)
        np.testing.assert_array_equal(back.streams[name].x, s.x)
    task = get_task(PICK)
    mine, theirs = (fit(get_learner("dmp"), [d], task).to_dict() for d in (back, original))
    assert json.dumps(mine, sort_keys=True) == json.dumps(theirs, sort_keys=True)


def test_robomimic_trials(run_dir, trials_h5):
    from lfd_bench.envs.task_env import LfdTaskEnv

    records = _records(run_dir)
    space = LfdTaskEnv(PICK).action_space
    with h5py.File(trials_h5, "r") as f:
        groups = [f["data"][k] for k in sorted(f["data"])]
        assert len(groups) == 2
        for g in groups:
            n = int(g.attrs["num_samples"])
            actions = g["actions"][()]
            assert n > 100 and actions.shape == (n, 7) == (n, *space.shape)
            assert np.all(actions >= space.low) and np.all(actions <= space.high)
            assert set(g["obs"]) == {"qpos", "gripper", "object.block", "object.box"}
            info = json.loads(g.attrs["info"])
            record = records[info["trial"]]
            assert g["rewards"][-1] == float(record["success"]) and g["dones"][-1] == 1
            assert g["rewards"][:-1].sum() == 0 and info["seed"] == record["seed"]
            assert g["states"].shape[0] == n
        assert sorted(f["mask/trials"][()].astype(str)) == sorted(f["data"])


def test_lerobot_both(run_dir, tmp_path):
    import pyarrow.parquet as pq

    out = tmp_path / "lr"
    roots = export_run(run_dir, out, "lerobot", "both", quiet=True)
    assert [r.relative_to(out).as_posix() for r in roots] == [
        "demonstrations/kinesthetic.pick-place-block-v1",
        "trials/kinesthetic.pick-place-block-v1",
    ]
    columns = {"observation.state", "action", "timestamp", "frame_index", "episode_index",
               "index", "task_index", "next.reward", "next.done"}  # fmt: skip
    for root in roots:
        info = json.loads((root / "meta/info.json").read_text())
        assert info["codebase_version"] == "v2.0" and info["fps"] == 25
        assert info["lfd_bench"]["export_format"] == EXPORT_FORMAT
        assert info["lfd_bench"]["versions"]["lfd-bench"]
        episodes = [json.loads(x) for x in (root / "meta/episodes.jsonl").read_text().splitlines()]
        assert len(episodes) == info["total_episodes"]
        tasks = [json.loads(x) for x in (root / "meta/tasks.jsonl").read_text().splitlines()]
        assert tasks == [{"task_index": 0, "task": PICK}]
        stats = json.loads((root / "meta/stats.json").read_text())
        width = info["features"]["observation.state"]["shape"][0]
        assert len(stats["observation.state"]["mean"]) == width
        index = 0
        for ep in episodes:
            k = ep["episode_index"]
            table = pq.read_table(root / info["data_path"].format(episode_chunk=0, episode_index=k))
            assert set(table.column_names) == columns and table.num_rows == ep["length"]
            col = table.to_pydict()
            assert col["frame_index"] == list(range(ep["length"]))
            assert set(col["episode_index"]) == {k} and set(col["task_index"]) == {0}
            assert col["index"] == list(range(index, index + ep["length"]))
            assert col["next.done"][-1] and not any(col["next.done"][:-1])
            assert len(col["observation.state"][0]) == width
            assert len(col["action"][0]) == info["features"]["action"]["shape"][0] == 7
            index += ep["length"]
        assert info["total_frames"] == index
    assert json.loads((roots[1] / "meta/info.json").read_text())["total_episodes"] == 2


def test_observed_human_has_no_actions(tmp_path):
    t = np.arange(10) * 0.1
    demo = Demonstration(
        task=PICK, demonstrator="observed", demonstrator_version=1, seed=3,
        streams={
            "human/hand": Stream(t, np.ones((10, 3))),
            "object/block/pose": Stream(np.array([0.0, 0.9]), np.ones((2, 7))),
            "truth/object/block/pose": Stream(t, np.zeros((10, 7))),
        },
        events=(Event(0.5, "grasp", {"hand": "right"}),), meta={"task_success": True},
    )  # fmt: skip
    ep = demo_episode(demo, "observed#0")
    assert ep.actions.shape == (ep.length, 0) and ep.info["actions"] == "none"
    assert set(ep.obs) == {"human/hand", "object/block/pose"}
    h5 = write_robomimic([ep], tmp_path / "o.hdf5", {"export_format": EXPORT_FORMAT}, {})
    with h5py.File(h5, "r") as f:
        assert f["data/demo_0/actions"].shape == (ep.length, 0)
    (back,) = read_demonstrations(h5)
    assert back.events == demo.events and sorted(back.streams) == sorted(demo.streams)
    (root,) = write_lerobot([ep], tmp_path / "lr", {"export_format": EXPORT_FORMAT})
    info = json.loads((root / "meta/info.json").read_text())
    assert info["features"]["action"]["shape"] == [0] and info["total_frames"] == ep.length


def test_an_empty_trial_is_kept_in_hdf5_and_listed_in_lerobot(tmp_path):
    empty = Episode("trial:x#0", PICK, "trial", np.zeros(0), {"qpos": np.zeros((0, 6))},
                    np.zeros((0, 7)), False, {"failure": "plan failed: x"})  # fmt: skip
    h5 = write_robomimic([empty], tmp_path / "e.hdf5", {}, {})
    with h5py.File(h5, "r") as f:
        assert f["data/demo_0"].attrs["num_samples"] == 0 and f["data"].attrs["total"] == 0
    (root,) = write_lerobot([empty], tmp_path / "lr", {})
    info = json.loads((root / "meta/info.json").read_text())
    assert info["total_episodes"] == 0 and info["lfd_bench"]["empty_episodes"] == ["trial:x#0"]


def _one_line_exit_2(capsys, argv, *needles):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    assert code == 2
    # The progress bar of the reruns aside, stderr is one line.
    lines = [
        x
        for x in capsys.readouterr().err.splitlines()
        if x.strip() and not x.startswith("rerunning")
    ]
    err = "\n".join(lines).strip()
    assert len(lines) == 1 and err.startswith("lfd-bench"), err
    for needle in needles:
        assert needle in err, err


def test_bad_inputs(run_dir, tmp_path, capsys):
    out = tmp_path / "taken"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    fmt = ["--format", "robomimic"]
    _one_line_exit_2(capsys, ["export", str(tmp_path), *fmt, "--out", str(tmp_path / "a")],
                     "not a run folder")  # fmt: skip
    _one_line_exit_2(capsys, ["export", str(run_dir), *fmt, "--out", str(out)], "not empty")
    assert [p.name for p in out.iterdir()] == ["keep.txt"] and (out / "keep.txt").read_text()
    _one_line_exit_2(capsys, ["export", str(run_dir), "--format", "csv", "--out", "x"], "csv")
    (tmp_path / "empty").mkdir()
    _one_line_exit_2(capsys, ["export", str(run_dir), *fmt, "--out", str(tmp_path / "empty")],
                     "is a folder")  # fmt: skip
    damaged = tmp_path / "damaged"
    damaged.mkdir()
    shutil.copy(run_dir / "run.json", damaged)
    (damaged / "trials.jsonl").write_text('{"task": "x"}\n')
    _one_line_exit_2(capsys, ["export", str(damaged), *fmt, "--out", str(tmp_path / "b")],
                     "damaged")  # fmt: skip
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()
    assert not list(tmp_path.glob(".*tmp"))


def test_a_trial_that_does_not_reproduce_stops_the_export(run_dir, tmp_path, capsys):
    changed = tmp_path / "changed"
    shutil.copytree(run_dir, changed)
    lines = (changed / "trials.jsonl").read_text().splitlines()
    first = json.loads(lines[0])
    first.update(success=False, failure="block never grasped")
    (changed / "trials.jsonl").write_text(json.dumps(first) + "\n")
    out = tmp_path / "out.hdf5"
    _one_line_exit_2(capsys, ["export", str(changed), "--format", "robomimic", "--what",
                              "trials", "--out", str(out)],
                     f"trial {first['trial']} of dmp", "does not reproduce")  # fmt: skip
    assert not out.exists() and not list(tmp_path.glob(".*tmp"))


def test_missing_library_is_one_line(run_dir, tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "h5py", None)
    argv = ["export", str(run_dir), "--format", "robomimic", "--out", str(tmp_path / "x.hdf5")]
    _one_line_exit_2(capsys, argv, "pip install lfd-bench[export]")


def test_a_policy_run_exports_its_trials(tmp_path):
    """A policy's run folder has no demonstrations or skills: its trials rerun through the env."""
    from lfd_bench.envs.task_env import LfdTaskEnv

    run = tmp_path / "policy"
    argv = ["run", PICK, "--policy", "lfd_bench.envs.policies:hold_still", "--trials", "1"]
    assert main([*argv, "--perception", "oracle", "--out", str(run)]) == 0
    path = tmp_path / "policy.hdf5"
    assert export_run(run, path, "robomimic", "both", quiet=True) == [path]  # "both": its trials
    with h5py.File(path, "r") as f:
        (name,) = list(f["data"])
        g = f["data"][name]
        info = json.loads(g.attrs["info"])
        assert info["learner"] == "policy:lfd_bench.envs.policies:hold_still"
        np.testing.assert_allclose(g["actions"][()], LfdTaskEnv(PICK).home_action[None].repeat(
            g.attrs["num_samples"], 0))  # fmt: skip
        assert g["rewards"][-1] == 0.0 and not g.attrs["success"]

"""The ``keyframe`` suite: task-level LfD by keyframe-segmented action primitives.

Cui, Kou, Chen, Bao, Qian, Xie and Tang (2024), "Research on LFD System of Humanoid Dual-Arm
Robot": a person's demonstration, recorded by motion capture and cut at hand-placed keyframes
into start / mid / end triples, is matched against a library of action primitives (Table 1,
GMM/GMR) and replayed by a symmetric humanoid dual-arm robot as Cartesian arcs and lines: a
circle drawn in space (§5.1, Tables 2-4), two blocks picked from a desk by the right gripper
onto the left hand's container (§5.2, Tables 5-9), four blocks sorted to two desk corners by both
grippers, the last two at once (§4.4), and the joint-space motion test (§5, get ready and back to
origin).

Modules: :mod:`.robot` (the robot, the paper's frames and poses), :mod:`.person`, :mod:`.mocap`,
:mod:`.script` and :mod:`.demonstrator` (the motion-captured person), :mod:`.predicates` (the
paper's success judgements and its error measures, eq. 11-12) and :mod:`.learner` (the
``gmm-primitives`` learner: preprocessing, keyframes, GMM/GMR, matching, planning; and the
``segment-replay`` baseline, :mod:`.learner.replay`). :mod:`.sorting` judges the desktop-sorting
example of §4.4.
"""

from lfd_bench.suites import MetricColumn, Suite

SUITE = Suite(
    name="keyframe",
    title="Keyframe action primitives on a humanoid dual-arm robot (Cui et al. 2024)",
    learners=("gmm-primitives", "segment-replay"),
    paper_seed=20240301,
    columns=(
        MetricColumn("grasps", "Grasps", "grasps", ".0f"),
        MetricColumn("placements", "Placed", "placements", ".0f"),
        MetricColumn("position_error_mm", "ΔP", "position_error_mm", ".3f", "mm"),
        MetricColumn("pose_error_deg", "ΔO", "pose_error_deg", ".3f", "deg"),
        # The blocks' localisation error (worst of the two, mean over trials), as the other
        # suites report it; the paper says only that the Kinect2 is "millimetre-level" (§3).
        MetricColumn("pose_error_mm", "Loc err", None, ".2f", "mm"),
        MetricColumn("execution_time_s", "Execution", None, ".1f", "s"),
    ),
    modules=(
        "lfd_bench.suites.keyframe.robot",
        "lfd_bench.suites.keyframe.predicates",
        "lfd_bench.suites.keyframe.sorting",
        "lfd_bench.suites.keyframe.demonstrator",
        "lfd_bench.suites.keyframe.learner.learner",
        "lfd_bench.suites.keyframe.learner.replay",
    ),
    summed_metrics=("grasps", "placements"),
)

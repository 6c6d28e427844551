"""The ``household`` suite: service tasks programmed by a human demonstration with a data glove.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002), "Programming service tasks in household
environments by human demonstration": a person lays a table wearing a data glove, a magnetic
tracker and fingertip force sensors, watched by a camera head (§3); the demonstration is
segmented into grasps and moves, each grasp classified in Cutkosky's taxonomy, and abstracted
into macro operators (§3-4), corrected interactively by the user (§5), mapped to the robot
ALBERT (a 7-DoF arm with a Barrett hand on a mobile platform) and executed (§6).

Modules: :mod:`.streams` (the demonstration's stream contract), :mod:`.robot` (ALBERT),
:mod:`.room` (the room as data), :mod:`.predicates` (our success criteria: the paper states
none), :mod:`.demonstrator` (the glove-wearing person), :mod:`.learner` (the ``macro-ops``
learner and the ``hand-replay`` baseline).
"""

from lfd_bench.suites import MetricColumn, Suite

SUITE = Suite(
    name="household",
    title="Household macro operators from a data glove (Ehrenmann et al. 2002)",
    learners=("macro-ops", "hand-replay"),
    paper_seed=20020925,
    # The paper reports none of these (§6 is one run "proving the feasibility"): ours only.
    columns=(
        # table_laid: mean distance of plate, saucer and glass from their places.
        MetricColumn("placement_error_mm", "Place err", None, ".1f", "mm"),
        # table_laid: the hardest contact on an item, in its weights.
        MetricColumn("peak_impact_g", "Impact", None, ".1f", "g"),
        # macro-ops plan: metres the platform drove (plan info ``drive_m``).
        MetricColumn("plan/drive_m", "Drive", None, ".1f", "m"),
        MetricColumn("execution_time_s", "Execution", None, ".1f", "s"),
        # The fit's analysis of the demonstration (learner/fit_report.py; hand-replay has none):
        # true grasps whose grasp and release were both found within 0.15 s (over true plus
        # spurious segments), grasp types recognised of the matched grasps (the confusion
        # matrix goes to fit/<task>.macro-ops.grasp_types.txt), the supervisor's corrections.
        MetricColumn("fit/segmentation", "Segments", None, ".0%"),
        MetricColumn("fit/grasp_accuracy", "Grasp types", None, ".0%"),
        MetricColumn("fit/corrections", "Corrections", None, ".0f"),
    ),
    fit_report="lfd_bench.suites.household.learner.fit_report:report",
    modules=(
        "lfd_bench.suites.household.robot",
        "lfd_bench.suites.household.predicates",
        "lfd_bench.suites.household.demonstrator",
        "lfd_bench.suites.household.learner.learner",
        "lfd_bench.suites.household.learner.replay",
    ),
)

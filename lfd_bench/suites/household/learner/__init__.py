"""The household suite's learners: the analysis of a glove demonstration (Ehrenmann, Zöllner,
Rogalla and Dillmann 2002, §3-§5) and its execution on ALBERT.

Analysis, pure numpy/scipy, no simulator: :mod:`.preprocess` (validation, glove smoothing,
tracker and camera fusion by confidence factors, one clock), :mod:`.segmentation` (grasp and
release by a force threshold with hysteresis fused with finger-velocity minima, and its scoring
against truth), :mod:`.grasp_phases` (static grasp, external forces, dynamic grasp),
:mod:`.grasp_types` (Cutkosky's 16 by nearest prototype, confusion matrix), :mod:`.analysis`
(the stages in order, which object moved and what it stood on), :mod:`.grasp_mapping` (plane E,
centre G, finger forces, force coupling Dc (eq. 1), virtual fingers, Barrett posture and hand
pose), :mod:`.macro_ops` (the STRIPS-like macro-operator tree, Fig. 3) and :mod:`.supervisor`
(the human's comments: accepted, rejected and corrected hypotheses, §5).

Execution: :mod:`.mobile`, :mod:`.localization`, :mod:`.force_rules`, :mod:`.room_map`,
:mod:`.program`, :mod:`.arm_model`, :mod:`.trial_planner`, :mod:`.pick_place`, :mod:`.fitting`,
:mod:`.learner` (the registration) and
:mod:`.replay`.
"""

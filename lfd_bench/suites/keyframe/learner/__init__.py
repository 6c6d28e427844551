"""The math core of the ``gmm-primitives`` learner (Cui et al. 2024, §4.3–§4.5, §5).

Pure numpy/scipy/scikit-learn, no simulator: :mod:`.preprocess` (outliers, gaps, low-pass),
:mod:`.gmm` (one GMM per primitive over time and position), :mod:`.gmr` (Gaussian mixture
regression), :mod:`.features` (S, M, E points, |SE|, arc radius, pose change, classification),
:mod:`.matching` (action feature matching against a primitive library), :mod:`.library`
(Table 1's 14-primitive library from the action layer's takes, its file and its held-out
confusion matrix), :mod:`.keyframes`
(keyframe gestures, segmentation, jaw events) and :mod:`.errors` (comprehensive position and
pose errors).
"""

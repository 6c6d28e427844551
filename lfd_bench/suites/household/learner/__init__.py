"""The macro-ops learner's analysis of a glove demonstration (Ehrenmann et al. 2002, §3-§5)."""

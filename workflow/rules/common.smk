# Shared helpers: the case grid (from vleo.study) and wildcard constraints.
from vleo.study import study_cases, fmt_surface, fmt_aoa

RESULTS = "results"
CASES = study_cases(config["grid"])


wildcard_constraints:
    body=r"reference|ring[123]|opt-[abc]-t(0|25|50|75)-s[01]\.\d\d",
    shape=r"[abc]",
    tail=r"0|25|50|75",
    design=r"[01]\.\d\d",
    alpha=r"[01]\.\d\d",
    g=r"[01]\.\d\d",
    aoa=r"\d+(\.\d+)?",

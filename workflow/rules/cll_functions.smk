# Functions and constants of cll.smk (kept apart from its rules: snakemake --lint).
CLL = config["cll"]


def _cll_bodies(surface):
    s = fmt_surface(surface)
    return ["reference"] + [f"opt-{sh}-t{t}-s{s}" for sh in CLL["shapes"] for t in CLL["tails"]]


def _cll_cases():
    return [(fmt_surface(s), body) for s in CLL["surfaces"] for body in _cll_bodies(s)]


def _cll_particles(wildcards):
    """The fixed budget of the body's group at zero attitude (config dsmc.particles)."""
    if config["dsmc"]["target_cd_rel_stderr"] > 0:
        return 0
    p = config["dsmc"]["particles"]
    return p["reference"] if wildcards.body == "reference" else p["optimised"]


def _cll_ranking_inputs(wildcards):
    return dict(
        maxwell=[f"{RESULTS}/dsmc/{b}/at{s}_g{s}_aoa0.json" for s, b in _cll_cases()],
        cll=[f"{RESULTS}/dsmc_cll/{b}/s{s}_aoa0.json" for s, b in _cll_cases()],
        walls=[f"{RESULTS}/cll/equivalent_s{fmt_surface(s)}.json" for s in CLL["surfaces"]],
    )


def cll_targets():
    """The CLL section's table, or nothing with cll.enabled false."""
    return rules.cll_ranking.output if CLL["enabled"] else []

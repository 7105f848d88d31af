# Functions and constants of aero.smk (kept apart from its rules: snakemake --lint).
from vleo.commands.aero import parse_angles

# fail at parse time, before any job, on a malformed range (the schema checks only the characters)
parse_angles(config["aero"]["aoa_deg"], "aero.aoa_deg")
parse_angles(config["aero"]["sideslip_deg"], "aero.sideslip_deg")


# (body, alpha_T, g) of every database: one per body and surface of the aligned cases. All of them are made
# by one job, aero_databases; a database is ~0.7 s of work and a process of its own ~2.6 s of imports
# (docs/speed.md). Nothing downstream reads them, so rebuilding them together reruns nothing else.
AERO_DBS = sorted({(c.body, fmt_surface(c.alpha_t), fmt_surface(c.g)) for c in CASES if float(c.aoa_deg) == 0.0})


def aero_db_stems():
    return [f"{RESULTS}/aero/{b}_at{a}_g{g}" for b, a, g in AERO_DBS]


def aero_db_pngs():
    """The PNGs as report items, labelled per file (the batch job has no wildcards to label them by)."""
    flag = report  # (a line may not start with `report`: Snakemake would read its directive)
    return [
        flag(
            f"{stem}.png",
            caption="../report/aero_database.rst",
            category="Panel model",
            subcategory="attitude databases",
            labels={"body": b, "alpha_T": a, "g": g},
        )
        for stem, (b, a, g) in zip(aero_db_stems(), AERO_DBS)
    ]


def aero_targets():
    """The databases (one per body and surface of the aligned cases) and the panel-vs-DSMC table."""
    out = [f"{stem}.csv" for stem in aero_db_stems()]
    return out + [f"{RESULTS}/tables/aero_vs_dsmc.csv", f"{RESULTS}/tables/aero_vs_dsmc.md"]

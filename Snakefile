# vleo: the Hild et al. study as a Snakemake workflow.
#   snakemake -j2                       full study (optimise -> mesh -> DSMC -> lifetime -> tables, figures)
#   snakemake -j2 --configfile config/test.yaml   the reduced grid used by the tests
#   snakemake --report report.html      HTML report with captions
import os

from snakemake.utils import min_version, validate

from vleo.runtime import warm_process
from vleo.runtime.config_check import check_config_files

# the config files themselves first (size, YAML alias bombs, keys given twice), before Snakemake merges
# the default config into the --configfile ones below (vleo.runtime.config_check, docs/workflow.md)
check_config_files(["config/config.yaml", *map(str, workflow.overwrite_configfiles or ())])

# Jobs inherit this: the optimiser's small dense linear algebra only loses from BLAS threading, and the
# DSMC's numba threads are set per rule from `threads:`.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
# figures are written to files: the adapters never choose a matplotlib backend themselves
os.environ.setdefault("MPLBACKEND", "Agg")

min_version("8.0")


configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")
from vleo.runtime.config_check import check_before_run

check_before_run(config, workflow)  # cross-checks, stale locks


include: "workflow/rules/common.smk"
include: "workflow/rules/atmosphere.smk"
include: "workflow/rules/mesh.smk"
include: "workflow/rules/dsmc.smk"
include: "workflow/rules/lifetime.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/custom_functions.smk"
include: "workflow/rules/custom.smk"
include: "workflow/rules/cll_functions.smk"
include: "workflow/rules/cll.smk"
include: "workflow/rules/aero_functions.smk"
include: "workflow/rules/aero.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/appendages_functions.smk"
include: "workflow/rules/appendages.smk"
include: "workflow/rules/decay.smk"
include: "workflow/rules/uncertainty.smk"
include: "workflow/rules/freeform_functions.smk"
include: "workflow/rules/freeform.smk"


report: "workflow/report/workflow.rst"


# Local runs fork every job from one warm process that has imported numpy, scipy, trimesh, matplotlib,
# pandas, numba and vleo already (vleo.runtime.warm_process, docs/speed.md); VLEO_WARM_PROCESS=0 turns it off.
# Never for a cluster executor: its jobs run inside their own allocations.
onstart:
    warm_process.start(workflow, ".snakemake/vleo-warm.sock")


onsuccess:
    warm_process.stop()


onerror:
    warm_process.stop()


# light steps run on the submitting host under a cluster executor (see profiles/slurm)
localrules:
    all,
    atmosphere_tables,
    lifetime,
    aggregate_tables,
    paper_comparison,
    better_designs,
    figure_profiles,
    figure_shapes,
    figure_fd_over_x,
    figure_study,
    cll_equivalent,
    cll_ranking,
    app_tables,
    app_figures,
    freeform_table,
    freeform_views,
    freeform_resolution,


rule all:
    default_target: True
    input:
        rules.atmosphere_tables.output,
        rules.atmosphere_tables_html.output,
        rules.aggregate_tables.output,
        rules.paper_comparison.output,
        rules.better_designs.output,
        rules.runtime_table.output,
        figure_targets(),
        field_targets(),
        custom_targets(),
        cll_targets(),
        aero_targets(),
        rules.stability_table.output,
        app_targets(),
        DECAY_TARGETS,
        UNCERTAINTY_TARGETS,
        freeform_targets(),

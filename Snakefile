# vleo: the Hild et al. study as a Snakemake workflow.
#   snakemake -j2                       full study (optimise -> mesh -> DSMC -> lifetime -> tables, figures)
#   snakemake -j2 --configfile config/test.yaml   the reduced grid used by the tests
#   snakemake --report report.html      HTML report with captions
from snakemake.utils import min_version, validate

min_version("8.0")


configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/atmosphere.smk"


rule all:
    input:
        rules.atmosphere_tables.output,
    default_target: True

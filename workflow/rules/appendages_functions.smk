# Functions and constants of appendages.smk (kept apart from its rules: snakemake --lint).
from vleo.study.appendage_study import app_body, fmt_cant

APP = config["appendages"]  # checked before any rule by vleo.runtime.config_check


def app_cases():
    """(name, cant, surface, aoa) of every appendage case, in table order."""
    return [
        (n, c, s, a)
        for n in APP["fly"]
        for c in APP["configs"][n]["cant_deg"]
        for s in APP["surfaces"]
        for a in APP["aoa_deg"]
    ]


def app_case_path(n, c, s, a):
    return f"{RESULTS}/appendages/{n}/c{fmt_cant(c)}_at{fmt_surface(s)}_g{fmt_surface(s)}_aoa{fmt_aoa(a)}.json"


def app_mesh_keys():
    """(name, cant) of every appendage mesh the workflow flies, in the order of app_meshes / app_stls."""
    return [(n, c) for n in APP["fly"] for c in APP["configs"][n]["cant_deg"]]


def app_meshes(wildcards=None):
    return [f"{RESULTS}/meshes/{app_body(n, c)}.json" for n, c in app_mesh_keys()]


def app_stls(wildcards=None):
    return [f"{RESULTS}/meshes/{app_body(n, c)}.stl" for n, c in app_mesh_keys()]


def app_base_inputs(wildcards):
    base = APP["configs"][wildcards.app]["base"]
    return {"stl": f"{RESULTS}/meshes/{base}.stl", "json": f"{RESULTS}/meshes/{base}.json"}


def app_base_stl(wildcards):
    return app_base_inputs(wildcards)["stl"]


def app_base_json(wildcards):
    return app_base_inputs(wildcards)["json"]


def app_base_dsmc(wildcards):
    """The bare base body's study DSMC case (results/dsmc) at this case's surface and attitude: one run per
    (base, surface, attitude), shared by every configuration and cant on that base."""
    base = APP["configs"][wildcards.app]["base"]
    return f"{RESULTS}/dsmc/{base}/at{wildcards.alpha}_g{wildcards.g}_aoa{wildcards.aoa}.json"


def app_config(wildcards):
    return APP["configs"][wildcards.app]


def app_field_targets():
    out = []
    for item in APP["field"]:
        n, c, s = item.split(":")
        out.append(f"{RESULTS}/fields/{app_body(n, c)}/at{fmt_surface(s)}_g{fmt_surface(s)}_aoa0_density.png")
    return out


def app_species_mesh(wildcards=None):
    sp = APP["species"]
    return f"{RESULTS}/meshes/{app_body(sp['config'], sp['cant_deg'])}.stl"


def app_species_meta(wildcards=None):
    return app_species_mesh()[: -len(".stl")] + ".json"


def app_targets():
    if not APP["fly"]:
        return []
    out = [f"{RESULTS}/tables/appendages.csv", f"{RESULTS}/tables/appendages_species.csv"]
    out += [f"{RESULTS}/figures/appendages_drag_vs_cant.png", f"{RESULTS}/figures/appendages_parts.png"]
    out += [f"{RESULTS}/figures/appendages_shapes_{n}.png" for n in APP["fly"]]
    return out + app_field_targets()

"""Adapter: every aligned body and surface -> attitude database of the exact panel model, exactly as `vleo aero`
writes it (CSV + JSON sidecar + PNG), with the study's atmosphere, wall temperature and the mesh's A_ref.
One process for all of them: the imports (~2.6 s) are paid once, not once per database."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.cli import main
from vleo.io import read_json
from vleo.runtime.adapter import setup

log = setup(snakemake)
p, inp, out = snakemake.params, snakemake.input, snakemake.output
for (body, alpha, g), mesh, meta, csv in zip(p.databases, inp.meshes, inp.metas, out.csv):
    argv = ["aero", str(mesh), "--alpha-t", alpha, "--g", g, "--aoa", str(p.aoa), "--sideslip", str(p.sideslip),
            "--atmosphere", str(inp.atmosphere), "--wall-temperature", str(p.wall_temperature_K),
            "--a-ref", repr(float(read_json(meta)["a_ref_m2"])), "--png", "--out", str(csv)]
    log.info("vleo %s", " ".join(argv))
    rc = main(argv)
    if rc != 0:
        raise SystemExit(f"vleo aero exited with {rc} on {body} at alpha_T = {alpha}, g = {g}")

"""`vleo mesh check MESH [--json OUT] [--repair OUT]`: what a mesh file holds and what every command does with it
(vleo.geometry.intake); `--repair` writes the cleaned mesh, refusing a repair that would change the body."""

from __future__ import annotations

import json
import sys

from vleo import preflight as pf
from vleo.errors import VleoInputError

COMMAND = "mesh-check"  # `vleo mesh check` is this command (vleo.cli maps the two words onto it)
REPAIR_SUFFIXES = (".stl", ".obj", ".ply")
REPAIR_REL_TOL = 1e-6  # largest relative change of volume or wetted area a --repair may make


def add_parser(sub):
    p = sub.add_parser(COMMAND, prog="vleo mesh check",
                       help="what a mesh file holds (shells, sheets, units, volume, A_ref) and what each command "
                            "does with it (also `vleo mesh check`)")
    pf.add_input(p, "mesh", help="triangle mesh (STL, OBJ, PLY or another format trimesh reads)")
    pf.add_units(p)
    pf.add_output(p, "--json", suffixes=(".json",), default=None, help="also write the report as JSON")
    pf.add_output(p, "--repair", suffixes=REPAIR_SUFFIXES, default=None,
                  help=f"write the cleaned mesh (STL, OBJ or PLY); refused (exit 2) if its volume or wetted area "
                       f"differs from the file's by more than {REPAIR_REL_TOL:g} (relative)")
    p.set_defaults(func=run)


def _read_raw(path):
    from vleo.geometry.mesh_io import read_mesh_file  # trimesh: only in a run, not at `vleo --help`

    return read_mesh_file(path)


def likely_units(extent: float) -> str:
    """The unit a file of this largest extent is most likely in (vleo.geometry.mesh_checks.PLAUSIBLE_EXTENT_M)."""
    from vleo.geometry.mesh_checks import PLAUSIBLE_EXTENT_M

    lo, hi = PLAUSIBLE_EXTENT_M
    for unit, scale in (("m", 1.0), ("mm", 1e-3), ("cm", 1e-2)):
        if lo <= extent * scale <= hi:
            return unit
    return "unknown (no unit of m, cm, mm makes it 0.01-50 m across)"


def _raw_facts(raw) -> dict:
    """What the file's triangles describe before any cleaning: their area (a triangle given twice counted once)
    and, when they form closed consistently wound shells, the volume they enclose."""
    import numpy as np  # numpy (and the intake) only in a run, not at `vleo --help`

    faces = np.asarray(raw.faces)
    corners = np.asarray(raw.vertices, float)[faces].reshape((-1, 3))
    _, ids = np.unique(corners, axis=0, return_inverse=True)  # corners at the same point: one vertex
    _, first = np.unique(np.sort(ids.reshape((-1, 3)), axis=1), axis=0, return_index=True)
    area = float(np.asarray(raw.area_faces)[np.sort(first)].sum())
    import trimesh

    merged = trimesh.Trimesh(raw.vertices, raw.faces, process=True)
    volume = abs(float(merged.volume)) if merged.is_watertight and merged.is_winding_consistent else None
    return {"area_m2": area, "volume_m3": volume}


def report_of(path, units: str = "m") -> tuple[dict, object]:
    """(report, cleaned mesh) of the mesh file `path` read in `units` (auto|m|cm|mm); lengths in metres."""
    import numpy as np  # numpy (and the intake) only in a run, not at `vleo --help`

    from vleo.geometry.flow_facts import projected_area
    from vleo.geometry.intake import intake
    from vleo.geometry.mesh_checks import in_metres, resolve_units

    raw = _read_raw(path)
    name = f"MESH {str(path)!r}"
    file_extent = float(np.ptp(np.asarray(raw.vertices, float), axis=0).max())
    unit = resolve_units(raw.vertices, units, f"mesh {str(path)!r}")
    if unit != "m":
        raw.vertices = in_metres(raw.vertices, unit)
    clean = intake(raw, name)
    from vleo.geometry.intake import intake_report

    rep = dict(intake_report(clean))
    lo, hi = clean.bounds
    rep["file"] = str(path)
    rep["extent_m"] = [float(e) for e in hi - lo]
    rep["bounds_m"] = [[float(x) for x in lo], [float(x) for x in hi]]
    rep["units"] = unit
    rep["likely_units"] = likely_units(file_extent)
    rep["a_ref_m2"] = projected_area(clean, [1.0, 0.0, 0.0])
    rep["a_ref_note"] = "projected area along +x (the zero-attitude free stream) of every shell and sheet"
    rep["raw"] = _raw_facts(raw)
    n_c, n_o = rep["closed_shells"], rep["open_shells"] + rep["flat_shells"]
    solid = f"{n_c} closed shell(s) as solids (outside found whatever the winding)" if n_c else "no solid"
    sheets = f"{n_o} open sheet(s) as two-sided walls" if n_o else "no sheet"
    scale = "" if rep["likely_units"] == unit else (f"; read as {unit}, it looks like {rep['likely_units']}: "
                                                    f"give --units {rep['likely_units'].split()[0]} (or auto)")
    rep["commands"] = {
        "dsmc": f"traces {solid} and {sheets} (a molecule reflects on the side of a sheet it comes from); moment "
                f"point: the centre of mass of the closed shells{scale}",
        "aero/stability": f"panels: the closed shells' triangles, and each sheet triangle twice, once per side; "
                          f"C_D on the frontal area (A_ref = {rep['a_ref_m2']:.6g} m^2){scale}",
        "decay": f"its drag from the panel model on this body; volume {rep['volume_m3']:.6g} m^3 "
                 f"({rep['volume_method']})",
    }
    return rep, clean


def _print(rep) -> None:
    from vleo.geometry.intake import MERGE_REL

    lines = [
        f"{rep['file']}: {rep['triangles_read']} triangles read, {rep['triangles']} kept "
        f"({rep['duplicates_removed']} duplicates, {rep['degenerate_removed']} degenerate removed; vertices merged "
        f"within {rep['merge_tolerance_m']:.3g} m, {MERGE_REL:g} of the body's diagonal)",
        f"shells: {rep['shells']} ({rep['closed_shells']} closed, {rep['open_shells']} open sheets); "
        f"open edges {rep['open_edges']}, non-manifold edges {rep['non_manifold_edges']}; "
        f"{rep['flat_shells']} flat closed shells (sheets with both sides given); "
        f"{rep['triangles_flipped']} triangles flipped, {rep['shells_turned_outward']} shells turned outward",
        f"extent {' x '.join(f'{e:.6g}' for e in rep['extent_m'])} m (read as {rep['units']}), likely units of the "
        f"file: {rep['likely_units']}",
        f"volume {rep['volume_m3']:.6g} m^3 ({rep['volume_method']}), wetted area {rep['wetted_area_m2']:.6g} m^2 "
        f"(sheets counted on both sides), A_ref {rep['a_ref_m2']:.6g} m^2 ({rep['a_ref_note']})",
    ]
    lines += [f"vleo {cmd}: {what}" for cmd, what in rep["commands"].items()]
    print("\n".join(lines))


def _check_repair(rep, written) -> None:
    """Refuse the repair when the written mesh, read back, or the cleaning itself changed the body."""
    from vleo.geometry.intake import intake, intake_report

    back = intake_report(intake(_read_raw(written), "the repaired mesh"))
    checks = [("volume", rep["volume_m3"], back["volume_m3"]),
              ("wetted area", rep["wetted_area_m2"], back["wetted_area_m2"]),
              ("surface area", rep["raw"]["area_m2"], rep["closed_area_m2"] + rep["sheet_area_m2"])]
    if rep["raw"]["volume_m3"] is not None and rep["shells"] == rep["closed_shells"] == 1:
        checks.append(("volume", rep["raw"]["volume_m3"], rep["volume_m3"]))
    for what, before, after in checks:
        if abs(after - before) > REPAIR_REL_TOL * max(abs(before), 1e-300):
            raise VleoInputError(f"--repair refused: the {what} would change from {before:.9g} to {after:.9g} "
                                 f"(more than {REPAIR_REL_TOL:g} relative); the file is left as it is")


def run(args) -> int:
    outputs = pf.OutputSet(COMMAND, {"MESH": args.mesh}, {"--json": args.json, "--repair": args.repair})
    with outputs:
        rep, clean = report_of(args.mesh, args.units)
        if args.repair:
            target = outputs.path("--repair")
            clean.export(target)
            _check_repair(rep, target)
            rep["repaired_to"] = str(args.repair)
        if args.json:
            outputs.path("--json").write_text(json.dumps(rep, indent=1) + "\n")
    _print(rep)
    sys.stdout.flush()
    return 0

"""Provenance checks of `vleo dsmc` results (docs/design.md, file contract 2): a result records the free stream it
flew (`atmosphere`: species, number densities, T, V) and its units (`units`), and whatever combines it with another
model or atmosphere (the DSMC-scaled panel model of `vleo decay --panel-mesh` and the study's decay lifetimes, the
study's panel-versus-DSMC table) first checks that they agree, so that, e.g., an O-only DSMC result is never scaled
against the seven-species panel model.

Results written before these keys existed are read as before: their `species` list (always written) is still
compared, and a note says that the rest of the free stream could not be checked."""

from __future__ import annotations

import math

from vleo.errors import VleoInputError

REL_TOL = 1e-9  # a free stream read back from JSON (repr round trip) agrees to the last bits; this is margin
LEGACY_NOTE = ("{where} records no free stream (written before vleo recorded it): only its species could be "
               "checked against {what}")


def _close(a, b) -> bool:
    return math.isclose(float(a), float(b), rel_tol=REL_TOL, abs_tol=0.0)


def check_units(result: dict, where: str) -> None:
    """Refuse a result whose units are not vleo's SI units (metres for the mesh)."""
    units = result.get("units")
    if units is None:
        return
    if not isinstance(units, dict) or units.get("mesh", "m") != "m" or units.get("force", "N") != "N":
        raise VleoInputError(f"{where}: units {units!r} are not the SI units vleo combines (mesh in m, force in N)")


def check_atmosphere(result: dict, atm, where: str, what: str) -> list[str]:
    """Check that the DSMC result `result` (a `vleo dsmc` JSON, read from `where`) flew the free stream `atm` (an
    Atmosphere, described as `what` in the messages): the same species, number densities, temperature and speed.
    Raises VleoInputError naming both and the first difference; returns notes (a result without the record)."""
    check_units(result, where)
    want = list(atm.species)
    recorded = result.get("atmosphere")
    species = list(recorded["number_density_m3"]) if isinstance(recorded, dict) else result.get("species")
    if species is not None and sorted(species) != sorted(want):
        raise VleoInputError(f"{where} is a DSMC result for the species {','.join(species)}, but {what} has "
                             f"{','.join(want)}: the two cannot be combined (run the DSMC with that atmosphere, or "
                             "give the atmosphere the DSMC flew)")
    if not isinstance(recorded, dict):
        return [LEGACY_NOTE.format(where=where, what=what)]
    diffs = []
    for key, have, want_v in (("temperature_K", recorded.get("temperature_K"), atm.temperature_K),
                              ("velocity_m_s", recorded.get("velocity_m_s"), atm.velocity_m_s)):
        if have is None or not _close(have, want_v):
            diffs.append(f"{key} {have!r} against {float(want_v)!r}")
    dens = recorded.get("number_density_m3", {})
    for s in want:
        if not _close(dens.get(s, math.nan), atm.number_density_m3[s]):
            diffs.append(f"n({s}) {dens.get(s)!r} against {float(atm.number_density_m3[s])!r} m^-3")
    if diffs:
        raise VleoInputError(f"{where} is a DSMC result at another free stream than {what}: "
                             f"{'; '.join(diffs[:3])}{' ...' if len(diffs) > 3 else ''} (run the DSMC with that "
                             "atmosphere, or give the atmosphere the DSMC flew)")
    return []

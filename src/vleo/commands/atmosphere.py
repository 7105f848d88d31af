"""`vleo atmosphere`: the free stream (paper table or NRLMSISE-00) and its refill angles."""

from __future__ import annotations

import math

from vleo import preflight as pf
from vleo.errors import VleoInputError
from vleo.io import write_json
from vleo.physics.constants import MODERATE_ACTIVITY

MSIS_DEFAULTS = {"altitude_km": 350.0, "date": "2020-06-21T12:00", "lat": 0.0, "lon": 0.0,
                 "f107": MODERATE_ACTIVITY["f107"], "f107a": MODERATE_ACTIVITY["f107a"], "ap": MODERATE_ACTIVITY["ap"]}
# impossible values are rejected, implausible ones warned about (range, reason)
F107_LIMIT = 1000.0  # sfu; the largest daily F10.7 ever observed is below 500
F107_PLAUSIBLE = (60.0, 300.0)
AP_LIMIT = 400.0  # the ap index is defined on 0..400


def add_parser(sub):
    p = sub.add_parser("atmosphere", help="print the free stream and refill angles (paper table or MSIS)")
    p.add_argument("--msis", action="store_true", help="use NRLMSISE-00 (pymsis, version 0) instead of Table 3")
    pf.add_number(p, "--altitude-km", lo=0.0, hi=1000.0, lo_open=True, unit="km", default=None,
                  help="MSIS altitude (default 350)")
    pf.add_checked(p, "--date", spec=pf.DATE, default=None, help="MSIS date, ISO 8601 (default 2020-06-21T12:00)")
    pf.add_number(p, "--lat", lo=-90.0, hi=90.0, unit="deg", default=None, help="MSIS latitude (default 0)")
    pf.add_number(p, "--lon", lo=-360.0, hi=360.0, unit="deg", default=None, help="MSIS longitude (default 0)")
    pf.add_number(p, "--f107", lo=0.0, hi=F107_LIMIT, lo_open=True, unit="sfu", default=None,
                  help=f"MSIS daily F10.7, sfu (default {MSIS_DEFAULTS['f107']:g})")
    pf.add_number(p, "--f107a", lo=0.0, hi=F107_LIMIT, lo_open=True, unit="sfu", default=None,
                  help=f"MSIS 81-day mean F10.7, sfu (default {MSIS_DEFAULTS['f107a']:g})")
    pf.add_number(p, "--ap", lo=0.0, hi=AP_LIMIT, default=None, help=f"MSIS ap index (default {MSIS_DEFAULTS['ap']:g})")
    pf.add_output(p, "--out", suffixes=(".json",), default=None,
                  help="write the atmosphere as JSON (usable as the config's atmosphere block)")
    p.set_defaults(func=run)


def _option(name: str) -> str:
    return "--" + name.replace("_", "-")


def msis_inputs(args, warnings: list) -> dict:
    """The MSIS inputs, checked (impossible: error naming the option; implausible: warning)."""
    given = {k: getattr(args, k) for k in MSIS_DEFAULTS if getattr(args, k) is not None}
    if not args.msis:
        if given:
            names = ", ".join(_option(k) for k in given)
            raise VleoInputError(f"{names} needs --msis: without it the paper's 350 km table (Table 3) is used "
                                 "and these values would be ignored")
        return {}
    v = {**MSIS_DEFAULTS, **given}
    pf.number("--altitude-km", v["altitude_km"], 0.0, 1000.0, lo_open=True, unit="km")
    pf.number("--lat", v["lat"], -90.0, 90.0, unit="deg")
    pf.number("--lon", v["lon"], -360.0, 360.0, unit="deg")
    for k in ("f107", "f107a"):
        pf.number(_option(k), v[k], 0.0, F107_LIMIT, lo_open=True, unit="sfu")
    pf.number("--ap", v["ap"], 0.0, AP_LIMIT)
    pf.date("--date", v["date"])
    pf.check_plausible(warnings, "--altitude-km", v["altitude_km"], 100.0, 1000.0, "km",
                       "below 100 km the flow is not free molecular")
    for k in ("f107", "f107a"):
        pf.check_plausible(warnings, _option(k), v[k], *F107_PLAUSIBLE, "sfu",
                           "NRLMSISE-00 is fitted to solar fluxes in this range")
    return v


def run(args) -> int:
    from vleo.physics.atmosphere import Atmosphere
    from vleo.study.tables import atmosphere_table, refill_table, to_markdown  # pandas: only in a run

    warnings: list[str] = []
    v = msis_inputs(args, warnings)
    outputs = pf.OutputSet("atmosphere", {}, {"--out": args.out})
    with outputs:
        if args.msis:
            atm = Atmosphere.from_msis(v["altitude_km"], v["date"], v["lat"], v["lon"], v["f107"], v["f107a"], v["ap"])
            if not all(math.isfinite(x) for x in (atm.temperature_K, *atm.number_density_m3.values())):
                raise VleoInputError("MSIS returned non-finite values for these inputs")
        else:
            atm = Atmosphere.paper_350km()
        print(to_markdown(atmosphere_table(atm)))
        print(to_markdown(refill_table(atm)))
        if args.out:
            table = atm.as_table()
            if warnings:
                table["warnings"] = warnings
            write_json(outputs.path("--out"), table)
    return 0

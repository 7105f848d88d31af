"""Cross-checks of the study config that the JSON schema cannot express, run by the Snakefile right after
`validate(...)`, so that `snakemake -n` stops with a message naming the key (instead of a job failing
far from the cause): non-finite numbers, surfaces the file names cannot represent, empty grid lists,
particle budgets that contradict each other, an MSIS date that does not parse.

`check_before_run(config, workflow)` also reclaims a Snakemake lock whose owner process is gone (see
`vleo.runtime.locks`).

`check_config_files(paths)` reads the config files themselves, before Snakemake merges them (the Snakefile's
first call): a file that is too large, a YAML alias bomb (anchors whose aliases expand to more than
MAX_CONFIG_VALUES values) and a key given twice in one mapping (YAML and JSON loaders keep the last one
silently) stop the run with a message naming the file, the key and the line."""

from __future__ import annotations

import math

import numpy as np

from vleo.errors import VleoInputError
from vleo.physics.atmosphere import SPECIES_MASS_KG


class ConfigError(ValueError):
    """A config value that passes the schema but cannot run; the message names the key."""


MAX_CONFIG_BYTES = 4 * 2**20  # the study's own configs are a few kB
MAX_CONFIG_VALUES = 200_000  # scalars, lists and mappings of a config once every alias is expanded
MAX_CONFIG_DEPTH = 64  # nesting of lists and mappings


def config_file_errors(path) -> list[str]:
    """Why the config file `path` must not be loaded (empty if it may): larger than MAX_CONFIG_BYTES, not
    readable, YAML aliases expanding to more than MAX_CONFIG_VALUES values, nesting deeper than
    MAX_CONFIG_DEPTH, or a key given twice in one mapping. The file is composed (YAML nodes, aliases shared)
    and never constructed, so an alias bomb costs no memory here."""
    import os

    import yaml

    path = os.fspath(path)
    try:
        size = os.path.getsize(path)
        if size > MAX_CONFIG_BYTES:
            return [f"config file {path!r} is {size} bytes, more than the {MAX_CONFIG_BYTES} a config may have"]
        with open(path, "rb") as f:
            text = f.read().decode("utf-8")
    except UnicodeDecodeError:
        return [f"config file {path!r} is not UTF-8 text"]
    except OSError as exc:
        return [f"config file {path!r} cannot be read ({exc.strerror})"]
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)  # JSON is YAML too (as Snakemake reads it)
    except yaml.YAMLError as exc:
        return [f"config file {path!r} is not valid YAML or JSON: {exc}".replace("\n", " ")]
    except RecursionError:
        return [f"config file {path!r} nests lists or mappings too deeply"]
    if root is None:
        return []
    errors: list[str] = []
    sizes: dict[int, int] = {}
    on_path: set[int] = set()

    def expanded(node, where: str, depth: int) -> int:
        """Values under `node` with every alias expanded (memoised per node: an alias is the same node)."""
        key = id(node)
        if key in sizes:
            return sizes[key]
        if depth > MAX_CONFIG_DEPTH:
            raise _TooBig(f"config file {path!r}: {where or 'the top level'} nests lists or mappings more than "
                          f"{MAX_CONFIG_DEPTH} deep")
        if key in on_path:
            raise _TooBig(f"config file {path!r}: {where} refers to itself through an alias")
        on_path.add(key)
        n = 1
        if isinstance(node, yaml.MappingNode):
            seen: dict = {}
            for k, v in node.value:
                name = k.value if isinstance(k, yaml.ScalarNode) else None
                if name == "<<":  # a merge key: its mappings' keys count as given here
                    n += expanded(v, where, depth + 1)
                    continue
                sub = f"{where}.{name}" if where else str(name)
                if name is not None:
                    if name in seen:
                        errors.append(f"config file {path!r}: key {sub!r} is given twice (lines {seen[name]} "
                                      f"and {k.start_mark.line + 1}); keep one")
                    else:
                        seen[name] = k.start_mark.line + 1
                n += expanded(v, sub, depth + 1)
        elif isinstance(node, yaml.SequenceNode):
            for i, v in enumerate(node.value):
                n += expanded(v, f"{where}[{i}]", depth + 1)
        if n > MAX_CONFIG_VALUES:
            raise _TooBig(f"config file {path!r}: {where or 'the file'} expands to more than {MAX_CONFIG_VALUES} "
                          "values through YAML aliases (*name); an alias bomb? Write the values out, or use fewer "
                          "aliases")
        on_path.discard(key)
        sizes[key] = n
        return n

    try:
        expanded(root, "", 0)
    except _TooBig as exc:
        return [str(exc)]
    return errors


class _TooBig(Exception):
    pass


def check_config_files(paths) -> None:
    """The Snakefile's first call: every config file that exists in `paths` (the default config and
    Snakemake's --configfile files) passes `config_file_errors`, or Snakemake stops with exit code 2 and the
    messages, before it merges, validates or expands anything."""
    import os
    import sys

    errors = [e for p in paths if os.path.exists(p) for e in config_file_errors(p)]
    if errors:
        print("vleo: invalid config file:\n  " + "\n  ".join(errors), file=sys.stderr)
        raise SystemExit(2)


def _walk(node, path=""):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _walk(v, f"{path}.{k}" if path else str(k))
    elif isinstance(node, (list, tuple)):
        for i, v in enumerate(node):
            yield from _walk(v, f"{path}[{i}]")
    else:
        yield path, node


def _fmt(v) -> str:
    return f"{float(v):g}" if isinstance(v, (float, np.floating)) else repr(v)


def _surface_ok(v) -> bool:
    """Surfaces appear in file names with two decimals (fmt_surface): they must be exactly that."""
    return abs(float(v) * 100 - round(float(v) * 100)) < 1e-9


def check_config(config: dict) -> list[str]:
    """Every problem found (messages name the key); empty if the config can run."""
    errors = []
    for path, v in _walk(config):
        if isinstance(v, (float, np.floating)) and not math.isfinite(v):
            errors.append(f"{path} must be a finite number, got {_fmt(v)}")
    if errors:
        return errors  # the checks below compare numbers

    grid = config.get("grid", {})
    # rings / ring_surfaces may be empty (a study of one's own satellite without the ring bodies: the ring
    # tables stay empty); the rest of the grid feeds every table and figure
    for key in ("surfaces", "shapes", "tails", "aoa_deg", "aoa_bodies"):
        if key in grid and len(grid[key]) == 0:
            errors.append(f"grid.{key} is empty: list at least one value (the study's tables and figures need one)")
    for key in ("surfaces", "ring_surfaces"):
        for i, v in enumerate(grid.get(key, [])):
            if not _surface_ok(v):
                errors.append(f"grid.{key}[{i}] = {_fmt(v)} has more than two decimals: result files are named by "
                              f"alpha_T = g with two decimals ({float(v):.2f}), so use a multiple of 0.01")
    if "aoa_surface" in grid and not _surface_ok(grid["aoa_surface"]):
        errors.append(f"grid.aoa_surface = {_fmt(grid['aoa_surface'])} has more than two decimals: "
                      "use a multiple of 0.01 (file names carry two decimals)")
    for i, v in enumerate(grid.get("aoa_deg", [])):
        if float(f"{float(v):g}") != float(v):  # fmt_aoa writes 6 significant digits
            errors.append(f"grid.aoa_deg[{i}] = {v!r} cannot be represented in the file names (use at most 6 digits)")
    for key in ("surfaces", "ring_surfaces", "aoa_deg"):
        vals = [f"{float(v):.2f}" if key != "aoa_deg" else f"{float(v):g}" for v in grid.get(key, [])]
        if len(set(vals)) != len(vals):
            errors.append(f"grid.{key} lists a value twice: {grid[key]}")

    bd = config.get("better_designs", {})
    # better_designs.objectives may be empty (no beyond-the-paper designs); its other lists may not
    for key in ("shapes", "tails", "surfaces"):
        if key in bd and len(bd[key]) == 0 and bd.get("objectives"):
            errors.append(f"better_designs.{key} is empty: list at least one value")
    st = config.get("stability", {})
    if st.get("dsmc_bodies") and "dsmc_aoa_deg" in st and len(st["dsmc_aoa_deg"]) == 0:
        errors.append("stability.dsmc_aoa_deg is empty while stability.dsmc_bodies lists bodies: list the angles "
                      "of the DSMC moment checks (or empty dsmc_bodies)")
    errors += _appendage_errors(config.get("appendages"), config.get("dsmc", {}).get("batches", 32),
                                 config.get("body", {}).get("length_m", 0.5))
    errors += _freeform_errors(config.get("freeform"), config.get("body", {}))
    unc = config.get("lifetime", {}).get("uncertainty", {})
    if (unc.get("enabled", True) and config.get("lifetime", {}).get("model", "decay") == "decay"
            and config.get("lifetime", {}).get("decay", {}).get("panel", "aero") != "aero"):
        errors.append("lifetime.uncertainty needs lifetime.decay.panel: aero (the accommodation samples use the "
                      "exact panel model's wall tables), got "
                      f"{config['lifetime']['decay']['panel']!r}: set it, or lifetime.uncertainty.enabled: false")
    if unc.get("enabled", True) and "inputs" in unc:  # what the schema cannot say (f107.low <= high, ...)
        from vleo.errors import VleoInputError as InputError  # a later local import makes the name local
        from vleo.uncertainty.inputs import from_config as uncertainty_inputs

        try:
            uncertainty_inputs(unc["inputs"])
        except InputError as exc:
            errors.append(f"lifetime.{exc}")
    cll = config.get("cll", {})
    for key in ("surfaces", "shapes", "tails"):
        if key in cll and len(cll[key]) == 0 and cll.get("enabled", True):
            errors.append(f"cll.{key} is empty: list at least one value (or set cll.enabled: false)")
    for i, v in enumerate(cll.get("surfaces", [])):
        if not _surface_ok(v):
            errors.append(f"cll.surfaces[{i}] = {_fmt(v)} has more than two decimals: use a multiple of 0.01 "
                          "(file names carry two decimals)")
    if len({f"{float(v):.2f}" for v in cll.get("surfaces", [])}) != len(cll.get("surfaces", [])):
        errors.append(f"cll.surfaces lists a value twice: {cll['surfaces']}")
    listed = set(config.get("optimise", {}).get("objectives", []))
    for obj in bd.get("objectives", []):
        if listed and obj not in listed:
            errors.append(f"better_designs.objectives lists {obj!r}, which optimise.objectives does not "
                          f"({sorted(listed)}): add it there")

    d = config.get("dsmc", {})
    if {"min_particles", "max_particles"} <= set(d) and d["min_particles"] > d["max_particles"]:
        errors.append(f"dsmc.min_particles ({d['min_particles']}) is larger than dsmc.max_particles "
                      f"({d['max_particles']})")
    if {"pilot_particles", "max_particles"} <= set(d) and d["pilot_particles"] > d["max_particles"]:
        errors.append(f"dsmc.pilot_particles ({d['pilot_particles']}) is larger than dsmc.max_particles "
                      f"({d['max_particles']})")
    atm = config.get("atmosphere", {})
    n_species = len(SPECIES_MASS_KG)
    if atm.get("source", "table") == "table":
        n_species = sum(1 for v in atm.get("table", {}).get("number_density_m3", {}).values() if v > 0) or 1
    if "batches" in d:
        need = 6 * n_species * int(d["batches"])  # every (species, injection face) group of every batch
        counts = [(k, d[k]) for k in ("pilot_particles", "min_particles", "field_particles") if k in d]
        counts += [(f"particles.{k}", v) for k, v in d.get("particles", {}).items()]
        for key, n in counts:
            if n < need:
                errors.append(f"dsmc.{key} = {n} is below the {need} particles that dsmc.batches = {d['batches']} "
                              f"needs ({n_species} species x 6 injection faces x batches)")

    m = atm.get("msis", {})
    if "date" in m:
        try:
            if np.isnat(np.datetime64(str(m["date"]))):
                raise ValueError("NaT")
        except ValueError:
            errors.append(f"atmosphere.msis.date must be an ISO 8601 date such as 2009-06-21T12:00, got {m['date']!r}")
    if "f107" in m or "f107a" in m:
        for key in ("f107", "f107a"):
            if key in m and m[key] > 1000:
                errors.append(f"atmosphere.msis.{key} = {_fmt(m[key])} sfu is beyond any solar flux (limit 1000)")
    if "ap" in m and m["ap"] > 400:
        errors.append(f"atmosphere.msis.ap = {_fmt(m['ap'])} is outside the ap index range [0, 400]")
    if not errors and atm:
        from vleo.errors import VleoInputError
        from vleo.study.grid import atmosphere_from_config

        try:
            atmosphere_from_config(atm)
        except (VleoInputError, ValueError, KeyError) as exc:
            errors.append(f"atmosphere ({atm.get('source', 'table')}): {exc}")
    return errors


def raise_for_config(config: dict) -> None:
    errors = check_config(config)
    if errors:
        raise ConfigError("invalid config:\n  " + "\n  ".join(errors))


def check_before_run(config: dict, workflow=None) -> None:
    """The Snakefile's one call after validate(): config cross-checks, then stale-lock recovery. A config that
    cannot run stops Snakemake with exit code 2 (the project's code for bad input) and the messages, before any
    job (`snakemake -n` included)."""
    errors = check_config(config)
    if errors:
        import sys

        print("vleo: invalid config:\n  " + "\n  ".join(errors), file=sys.stderr)
        raise SystemExit(2)
    if workflow is not None:
        from vleo.runtime.locks import reclaim_stale_lock

        reclaim_stale_lock(workflow)


def _appendage_errors(app: dict | None, batches: int, length_m: float) -> list[str]:
    """The `appendages` block: flown configurations exist and build (sizes, angles: the spec dataclasses'
    own checks), the field and species items name them, and the per-seed runs can start."""
    if not app:
        return []
    from vleo.study.appendage_study import specs_for

    errors = []
    configs = app.get("configs", {})
    for name in app.get("fly", []):
        if name not in configs:
            errors.append(f"appendages.fly names {name!r}, not in appendages.configs {sorted(configs)}")
    for name, cfg in configs.items():
        for part in ("wings", "fins"):
            hinge = (cfg.get(part) or {}).get("hinge_x_m")
            if hinge is not None and not (isinstance(hinge, (int, float)) and 0.0 <= hinge <= length_m):
                errors.append(f"appendages.configs.{name}.{part}.hinge_x_m = {hinge!r} is not on the body "
                              f"(0 to body.length_m = {length_m:g} m)")
        for cant in cfg.get("cant_deg", []):
            try:
                specs_for(cfg, cant)
            except (VleoInputError, TypeError, ValueError) as exc:
                errors.append(f"appendages.configs.{name} at cant {cant}: {exc}")
                break
    if app.get("fly") and not app.get("surfaces"):
        errors.append("appendages.surfaces is empty while appendages.fly lists configurations")
    for item in app.get("field", []):
        n, c, _s = (item.split(":") + ["", "", ""])[:3]
        if n not in configs or not c.lstrip("-").isdigit() or int(c) not in configs[n].get("cant_deg", []):
            errors.append(f"appendages.field {item!r}: no configuration {n!r} with cant {c} in appendages.configs")
    sp = app.get("species", {})
    if sp and sp.get("config") not in configs:
        errors.append(f"appendages.species.config {sp.get('config')!r} is not in appendages.configs")
    n_min = 7 * 6 * int(batches)  # species x injection faces x batches
    seeds = int(app.get("seeds", 0))
    if seeds == 1:
        errors.append("appendages.seeds = 1: use 0 (per-part error bars from the full run's batches) or >= 2 "
                      "(that many extra independent runs); one run gives no error bar")
    if app.get("fly") and app.get("particles", n_min) // max(seeds, 1) < n_min:
        key = "appendages.particles" if seeds < 2 else "appendages.particles / appendages.seeds"
        errors.append(f"{key} = {app['particles'] // max(seeds, 1)} is below {n_min} (7 species x 6 injection "
                      f"faces x dsmc.batches): the runs cannot start")
    return errors


def payload_fit_errors(payload: dict | None, length_m: float, volume_m3: float, key: str = "freeform.payload") -> list[str]:
    """Why a payload envelope cannot fit in any convex body of length L and volume V (empty if it may).

    A convex body of x-extent L holding a box (or cylinder) of length l and cross-section area A contains the
    envelope and, beyond it, a point at each end of its extent: its volume is at least A l + A (L − l) / 3 (the
    envelope plus the pyramid or cone from its end face to that point), so A (l + (L − l) / 3) ≤ V is necessary."""
    if not payload:
        return []
    kind, dims = next(iter(payload.items()))
    dims = [float(d) for d in dims]
    if any(not math.isfinite(d) or d <= 0 for d in dims):
        return [f"{key}.{kind} = {dims} must be positive sizes in metres"]
    length, area = (dims[0], dims[1] * dims[2]) if kind == "box" else (dims[0], math.pi * dims[1] ** 2)
    if length > length_m:
        return [f"{key}.{kind} = {dims}: length {length:g} m is longer than body.length_m = {length_m:g} m"]
    need = area * (length + (length_m - length) / 3.0)
    if need > volume_m3:
        return [f"{key}.{kind} = {dims} does not fit: a convex body of length {length_m:g} m around it holds at "
                f"least {need:.4g} m^3, more than body.volume_m3 = {volume_m3:g} m^3"]
    return []


def _freeform_errors(ff: dict | None, body: dict) -> list[str]:
    """The `freeform` block: surfaces the file names can carry, lists not empty, a payload that can fit, and
    the library's own checks of each design's spec (vleo.design.freeform.FreeformSpec.from_config)."""
    if not ff or not ff.get("enabled", True):
        return []
    errors = []
    for key in ("surfaces", "tails", "resolutions"):
        if key in ff and len(ff[key]) == 0:
            errors.append(f"freeform.{key} is empty: list at least one value (or set freeform.enabled: false)")
    for key in ("surfaces", "resolution_surfaces"):
        vals = ff.get(key, [])
        for i, v in enumerate(vals):
            if not _surface_ok(v):
                errors.append(f"freeform.{key}[{i}] = {_fmt(v)} has more than two decimals: use a multiple of "
                              "0.01 (file names carry two decimals)")
        if len({f"{float(v):.2f}" for v in vals}) != len(vals):
            errors.append(f"freeform.{key} lists a value twice: {vals}")
    length_m, volume_m3 = float(body.get("length_m", 0.5)), float(body.get("volume_m3", 4e-3))
    errors += payload_fit_errors(ff.get("payload"), length_m, volume_m3)
    if errors or not ff.get("surfaces"):
        return errors
    try:
        from vleo.design.freeform import FreeformSpec
    except ImportError:  # the library is not installed: the schema and the checks above are all there is
        return errors
    from vleo.study.freeform_study import spec_config

    levels = [(None, None)]
    if ff.get("resolution_surfaces"):
        levels += [(tuple(r), sym) for sym in ff.get("resolution_symmetries", []) for r in ff.get("resolutions", [])]
    for tail in ff.get("tails", []):
        for res, sym in levels:
            where = f"tail {tail}" + (f", resolutions {list(res)}, symmetry {sym}" if res else "")
            try:
                FreeformSpec.from_config(spec_config(ff, body, tail, res, sym))
            except (VleoInputError, TypeError, ValueError, KeyError) as exc:
                errors.append(f"freeform ({where}): {exc}")
                break
    return errors


def main(argv=None) -> int:
    """`python -m vleo.runtime.config_check FILE...`: the file checks of `check_config_files`, for a config one
    did not write, before giving it to `snakemake --configfile` (Snakemake merges such files itself before the
    Snakefile runs: an alias bomb of mappings would take its memory there)."""
    import sys

    paths = sys.argv[1:] if argv is None else argv
    errors = [e for p in paths for e in config_file_errors(p)]
    for e in errors:
        print(f"vleo: {e}", file=sys.stderr)
    return 2 if errors else 0


if __name__ == "__main__":
    raise SystemExit(main())

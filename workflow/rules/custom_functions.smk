# Functions and constants of custom.smk (kept apart from its rules: snakemake --lint).
import sys

from vleo.errors import VleoInputError
from vleo.geometry.examples import EXAMPLES
from vleo.geometry.user_mesh import check_user_bodies, parse_custom_bodies

# meshes the workflow generates itself (config/examples): checked by their mesh_user job, not at parse time
EXAMPLE_MESHES = [f"{RESULTS}/examples/{name}.stl" for name in EXAMPLES]


def _user_bodies():
    """Pre-flight of every user body at DAG construction (`snakemake -n` included): exit 2 naming the body,
    the file and the problem before any job runs; notes (repairs, unit guesses, fine meshes) to stderr."""
    try:
        specs = parse_custom_bodies(config["custom_bodies"], config["body"]["mass_kg"])
        notes = check_user_bodies(specs, skip_missing=EXAMPLE_MESHES)
    except VleoInputError as exc:
        print(f"vleo: bad user body: {exc}", file=sys.stderr)
        sys.exit(2)
    for note in notes:
        print(f"vleo: note: {note}", file=sys.stderr)
    return {s.body_id: s for s in specs}


USER_BODIES = _user_bodies()


def _user_spec(wildcards):
    body = f"user-{wildcards.name}"
    if body not in USER_BODIES:
        raise WorkflowError(f"{body} is not a user body: add `{wildcards.name}` to config custom_bodies")
    return USER_BODIES[body]


def _user_mesh_file(wildcards):
    return _user_spec(wildcards).mesh


def _user_geometry(wildcards):
    return _user_spec(wildcards).geometry_params()


def _user_label(wildcards):
    return _user_spec(wildcards).label


def custom_targets():
    """The user-body table and figure (nothing without user bodies)."""
    if not USER_BODIES:
        return []
    return [
        f"{RESULTS}/tables/user_bodies.csv",
        f"{RESULTS}/tables/user_bodies.md",
        f"{RESULTS}/figures/user_bodies.png",
    ]

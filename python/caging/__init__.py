"""caging: every cage of a rigid polygon or polyhedron with point fingers.

    import caging
    result = caging.cages("scenes/objects/maze.json")       # every solution set
    for s in result.solution_sets:
        print(s.id, s.mode, s.critical_value, s.representative)
    answers = result.query(placements)                       # (N, fingers, dim) array
    caging.crosscheck(result)                                # the OMPL escape search on every cage
    caging.validate(result, trials=20)                       # MuJoCo and Bullet
    caging.robust("maze.json", [[0.8, 1.8], [4.2, 1.8]], p="inf")  # a grasp's tolerance (chapter VIII)

Objects: paths (polygon JSON, OFF/OBJ/STL, scene JSON), caging.polygon(array),
caging.mesh(vertices, faces), caging.bounds(inner, outer). Options are the
command line's long options with '-' as '_'. Results' to_json() equals the
CLI's --json output byte for byte. Bad input raises caging.InputError with the
CLI's message; Ctrl-C raises KeyboardInterrupt within a second.

Batch runs on a Dask cluster: python3 -m caging.batch MANIFEST --out DIR.
"""

from ._caging import *  # noqa: F401,F403
from ._caging import (  # noqa: F401
    Bounds,
    CageResult,
    Cancelled,
    InputError,
    Object,
    QueryAnswers,
    Report,
    SolutionSet,
    __version__,
    bounds,
    cages,
    combined,
    default_object_name,
    load,
    mesh,
    polygon,
    query,
    robust,
)
from . import _caging as _ext

# The checks exist when the build had their modules (planners, validation, reports).
for _name in ("check", "crosscheck", "validate", "simulate", "mjcf", "report"):
    if hasattr(_ext, _name):
        globals()[_name] = getattr(_ext, _name)
del _name

__all__ = [n for n in dir(_ext) if not n.startswith("_")] + ["__version__"]

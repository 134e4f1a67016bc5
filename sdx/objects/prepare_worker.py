"""A worker process of `ObjectSet.prepare_all`: prepares every n-th member of a set.

Run by `prepare_all` as `python -m sdx.objects.prepare_worker SET --index i --workers n ...`;
prints one JSON record per member it prepared, as the member finishes.
"""

from __future__ import annotations

import argparse
import json
import sys

from sdx.objects.catalog import _prepare_record, load_object_set
from sdx.objects.grasp_object import PrepareConfig
from sdx.objects.sdf_grid import SDFGridConfig


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("set")
    parser.add_argument("--index", type=int, required=True)
    parser.add_argument("--workers", type=int, required=True)
    parser.add_argument("--scale", type=float, default=None)
    parser.add_argument("--density", type=float, default=None)
    parser.add_argument("--config", default="{}", help="PrepareConfig as JSON")
    args = parser.parse_args(argv)
    settings = json.loads(args.config)
    sdf = settings.pop("sdf", {})
    if "refine_factors" in sdf:
        sdf["refine_factors"] = tuple(sdf["refine_factors"])
    config = PrepareConfig(**settings, sdf=SDFGridConfig(**sdf))
    objects = load_object_set(args.set, scale=args.scale, density=args.density)
    for index, entry in enumerate(objects.entries):
        if index % args.workers == args.index:
            record = _prepare_record(entry, config)
            record["index"] = index
            print(json.dumps(record), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Counts ALFRED's training tasks by their parameters, for Hearth's task sampler and coverage report.

Usage: python3 tools/alfred_task_counts.py ../shared/alfred/train.jsonl.gz > assets/alfred_train_tasks.json

Reads ALFRED 2.1's compacted trajectories (one JSON object per line, gzip) and writes one row per
distinct (room_type, task_type, object_target, parent_target, mrecep_target, toggle_target,
object_sliced) with how many training tasks have it. The room type comes from the floor plan's
number, as in AI2-THOR: 1-30 kitchens, 201-230 living rooms, 301-330 bedrooms, 401-430 bathrooms.
Rows are sorted, so the output is reproducible.
"""
import collections
import gzip
import json
import sys


def room_type(scene_num):
    if scene_num < 100:
        return "Kitchen"
    if scene_num < 300:
        return "LivingRoom"
    if scene_num < 400:
        return "Bedroom"
    return "Bathroom"


def main(path):
    counts = collections.Counter()
    for line in gzip.open(path, "rt"):
        d = json.loads(line)
        p = d["pddl_params"]
        key = (room_type(d["scene"]["scene_num"]), d["task_type"], p["object_target"], p["parent_target"], p["mrecep_target"],
               p["toggle_target"], bool(p["object_sliced"]))
        counts[key] += 1
    rows = [list(k) + [n] for k, n in sorted(counts.items())]
    out = {
        "source": "ALFRED 2.1 json_2.1.0 train (askforalfred/alfred, MIT licence)",
        "tasks": sum(counts.values()),
        "columns": ["room_type", "task_type", "object_target", "parent_target", "mrecep_target",
                    "toggle_target", "object_sliced", "count"],
        "rows": rows,
    }
    sys.stdout.write("{\n")
    for k in ("source", "tasks", "columns"):
        sys.stdout.write(f'  "{k}": {json.dumps(out[k])},\n')
    sys.stdout.write('  "rows": [\n')
    sys.stdout.write(",\n".join("    " + json.dumps(r) for r in rows))
    sys.stdout.write("\n  ]\n}\n")


if __name__ == "__main__":
    main(sys.argv[1])

# Tiny test wheel: the straight-web wheel of config/wheels/straight_web.yaml with one segment per
# fillet, meshed coarsely by tests/data/tiny/config.yaml (mesh.max_size), so that every stage
# of the workflow runs in seconds. Not a physical result; for workflow tests only.
kind: straight_web
name: straight_web
description: coarse straight-web test wheel (workflow tests only)
dimensions:
  arc_segments: 1

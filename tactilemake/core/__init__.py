"""The bottom layer: units, limits and tolerances, errors, pixel states, depth relations,
digests, atomic files and the artifact types that stages pass on. Imports nothing above it."""

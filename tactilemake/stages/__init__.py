"""Pure stage functions: arrays in, arrays out; no paths, no specs, no doit."""

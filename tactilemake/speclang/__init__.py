"""Specs: one YAML file per exhibit, validated once where it is read."""

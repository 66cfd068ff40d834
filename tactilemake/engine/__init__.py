"""From validated specs to doit tasks, and running them: load, plan, run, record."""

"""From validated specs to doit tasks, and running them."""

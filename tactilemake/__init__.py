"""tactilemake: build tactile graphics for blind visitors from declarative YAML specs."""

__version__ = "0.1.0"

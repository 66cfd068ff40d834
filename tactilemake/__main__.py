import sys

# `python -m tactilemake` puts the working directory first on sys.path: a project's own
# yaml.py or numpy.py would then be imported in place of the library. Take it off again.
if sys.path and sys.path[0] in ("", "."):
    del sys.path[0]
else:
    import os

    if sys.path and os.path.abspath(sys.path[0]) == os.getcwd():
        del sys.path[0]

from tactilemake.cli import main

sys.exit(main())

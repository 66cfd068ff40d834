import sys

from tactilemake.cli import main

sys.exit(main())

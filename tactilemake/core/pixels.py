"""Pixel states of an edge drawing (Reichinger et al. 2011, section 4.4) and pixel neighbourhoods.

FLAT         white  flat interior
BORDER       black  border: separates areas, ends bends
BEND         cyan   bend interior
BEND_BORDER  red    bend border: separates areas inside a bend, keeps the sheet whole
"""

from __future__ import annotations

import numpy as np

FLAT, BORDER, BEND, BEND_BORDER = 0, 1, 2, 3

#: 4-connectivity structuring element, (row, col).
FOUR = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=bool)

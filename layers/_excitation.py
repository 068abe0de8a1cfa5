"""The excitation a looming cue gives a cell: its excess over a floor (shared by the
membrane that pools it and the centre that locates it, so both count the same cells)."""

from numba import njit


@njit(cache=True, nogil=True, inline="always")
def excess(cue: float, floor: float) -> float:
    """``[cue − floor]+``: the cell's excitation, 0 at or under the floor."""
    d = cue - floor
    return d if d > 0.0 else 0.0

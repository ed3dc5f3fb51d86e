"""The wear laws' names and their codes in the compiled kernel's parameter vector.

Apart from :mod:`.wear` (whose laws are compiled with numba) so that settings, fleet files and atlases
can name a law without loading numba.
"""

from __future__ import annotations

__all__ = ["WEAR_LAWS", "DEFAULT_WEAR_LAW", "WEAR_LAW_PAPER", "WEAR_LAW_ENERGY", "wear_law_code"]

#: Codes of the laws in the compiled kernel's parameter vector.
WEAR_LAW_PAPER = 0
WEAR_LAW_ENERGY = 1
#: The laws by name, in the order a report lists them (the default first).
WEAR_LAWS = ("paper", "energy")
DEFAULT_WEAR_LAW = "paper"


def wear_law_code(law: str) -> int:
    """The kernel code of a wear law name (``"paper"`` or ``"energy"``); ValueError otherwise."""
    codes = {"paper": WEAR_LAW_PAPER, "energy": WEAR_LAW_ENERGY}
    if law not in codes:
        raise ValueError(f"wear law must be one of {', '.join(WEAR_LAWS)}, got {law!r}")
    return codes[law]

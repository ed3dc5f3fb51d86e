"""Text that wheelmaint reads into ids and writes into reports and messages: what it refuses and how it echoes.

An id (wheelset id, trainset, car, bogie) becomes a work order: it must read the same on a screen, on
paper and in a spreadsheet as in the file it came from. So it may hold no control character (ESC, SOH,
tab, CR, LF ...), no invisible character (zero-width space, soft hyphen, byte-order mark ...), no
bidirectional override or isolate (U+202A-U+202E, U+2066-U+2069, which reorder what is shown) and no
space other than the plain one (a no-break space looks like a space). Other text cells (a depot's own
columns, carried through to the reports) may hold tab, CR and LF, but no other control character
(a spreadsheet refuses them).

Every message that echoes text from an input goes through :func:`escape_for_terminal`, so that what a
file holds can never move the cursor, recolour or retitle the operator's terminal.
"""

from __future__ import annotations

import unicodedata

__all__ = ["id_problem", "cell_problem", "escape_for_terminal"]

#: Characters a free text cell may hold although they are control characters.
_CELL_CONTROLS_ALLOWED = frozenset("\t\r\n")
#: Unicode categories refused in ids: control, format (invisible, bidi), surrogate, private use,
#: line and paragraph separators. Spaces other than U+0020 (category Zs) are refused separately.
_ID_CATEGORIES = frozenset({"Cc", "Cf", "Cs", "Co", "Zl", "Zp"})


def _name(char: str) -> str:
    return f"U+{ord(char):04X} {unicodedata.name(char, 'unnamed character')}"


def id_problem(text: str) -> str | None:
    """Why ``text`` cannot be an id (its first unsafe character, named), or None when it can."""
    if text.isprintable():  # the common case, in C: no control, format, separator (but " ") or private char
        return None
    for char in text:
        category = unicodedata.category(char)
        if category == "Cc":
            return f"holds the control character {_name(char)}"
        if category in _ID_CATEGORIES:
            return f"holds the invisible or direction-changing character {_name(char)} (ids must look as they are)"
        if category == "Zs" and char != " ":
            return f"holds the space-like character {_name(char)} (only the plain space is allowed in ids)"
    return None


def cell_problem(text: str) -> str | None:
    """Why ``text`` cannot be written into a report cell (its first control character), or None."""
    if text.isprintable():
        return None
    for char in text:
        if unicodedata.category(char) == "Cc" and char not in _CELL_CONTROLS_ALLOWED:
            return f"holds the control character {_name(char)}"
    return None


def escape_for_terminal(text: str) -> str:
    """``text`` with every control, invisible and direction-changing character written as ``\\xNN`` or
    ``\\uNNNN`` (printable text, ordinary spaces included, is left as it is)."""
    if text.isprintable():
        return text
    out = []
    for char in text:
        if char == " " or char.isprintable():
            out.append(char)
        elif ord(char) < 0x100:
            out.append(f"\\x{ord(char):02x}")
        elif ord(char) < 0x10000:
            out.append(f"\\u{ord(char):04x}")
        else:
            out.append(f"\\U{ord(char):08x}")
    return "".join(out)

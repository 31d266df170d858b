"""How the lab writes numbers for people, the page's way (``static/js/format.js``).

Values and Q-values get two decimals, rewards and returns are whole numbers when they are
whole, and every minus is a true minus sign (−), never a hyphen. Sentences a notebook, a
picture or the page shows are built with these; the terminal keeps Python's ``+g``.
"""

from __future__ import annotations

MINUS = "−"


def minus(text: str) -> str:
    """A number as the page prints it: a true minus sign, not a hyphen."""
    return text.replace("-", MINUS)


def number(value: float) -> str:
    """A value as the page writes it (``format.js``): two decimals, a true minus, and no
    sign on what shows as zero: ``−0.43``, ``8.00``, ``0.00``."""
    text = f"{abs(value):.2f}"
    return f"{MINUS}{text}" if value < 0 and float(text) != 0 else text


def reward(value: float) -> str:
    """A reward or a return as the page writes it: signed, whole when whole (``+10``,
    ``−1``, ``0``), else two decimals (``+0.50``)."""
    whole = round(value * 100) / 100 == round(value)
    text = f"{abs(round(value))}" if whole else f"{abs(value):.2f}"
    if float(text) == 0:
        return "0" if whole else "0.00"
    return f"{MINUS if value < 0 else '+'}{text}"


def percent(share: float) -> str:
    """A share as a whole percentage: ``0.357`` → ``36%``; never ``0%`` for something that
    happened nor ``100%`` for something that did not always (``under 1%``, ``over 99%``)."""
    if 0 < share < 0.005:
        return "under 1%"
    if 0.995 < share < 1:
        return "over 99%"
    return f"{round(100 * share)}%"


def minus_in_numbers(text: str) -> str:
    """Turn a hyphen before a digit into a true minus sign ("reward -5" → "reward −5")."""
    out = []
    for i, char in enumerate(text):
        following = text[i + 1] if i + 1 < len(text) else ""
        before = text[i - 1] if i else " "
        out.append(MINUS if char == "-" and following.isdigit() and not before.isalnum() else char)
    return "".join(out)

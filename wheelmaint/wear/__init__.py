"""Wear evolution of the wheel's circumferential profile (Sections 3 and 5 of the paper).

- :mod:`.evolution`: the revolution-by-revolution wear run with profile feedback (eq. 15)
- :mod:`.growth`: growth of a polygon order against detuning from the integer (window physics)
"""

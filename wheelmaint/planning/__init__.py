"""Decisions: integer-division windows over the wheel life, risk maps, fleet plans."""

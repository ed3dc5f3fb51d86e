"""The fleet as the depot describes it: the fleet file, its defaults, structure and speed profiles.

Owns :mod:`.schema` (every key of the fleet file with its kind, default, unit, range and reason, the one
validator that walks them, and their JSON Schema), :mod:`.loader` (reading the fleet file and the checks
across keys), :mod:`.wheelsets` (the wheelset list and the structure), :mod:`.defaults` (the planning
defaults a fleet file may override, each with its reason) and
:mod:`.speed` (speed profiles about a level, and the speed histogram CSV),
:mod:`.costs` (the prices of a plan's decisions) and :mod:`.economics` (the fleet file's ``costs:``,
``policy:`` and route demand).

May import: ``model``, ``laws``, ``analysis``, ``wear``, ``atlas``, ``io`` and the top-level modules.
Nothing above it (calibration, planning, report, cli) is imported here.
"""

"""The coupled wheel-rail rotor-dynamics model (eq. 1 plus the LuGre bristle state).

- :mod:`.state`: state layout and the packed parameter vector the compiled code reads
- :mod:`.equations`: the right-hand side, one definition for the kernel and for solve_ivp
- :mod:`.kernel`: the fixed-step RK4 integration kernel (numba)
- :mod:`.profile`: the wheel's circumferential profile r(theta) and its interpolation
"""

"""The 6-DOF simulator: the LCM shell (``python -m sim_node``) around the pure batched
Fossen model ``auvstack.dynamics`` (numba). Importing the package loads neither, so
``--help`` is cheap."""

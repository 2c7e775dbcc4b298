"""The 6-DOF simulator: a pure batched core (``sim_node.core``, numba) and its LCM shell
(``python -m sim_node``). Importing the package loads neither, so ``--help`` is cheap."""

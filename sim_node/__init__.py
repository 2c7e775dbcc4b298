from sim_node.core import SimState, initial_state, make_params, step  # noqa: F401

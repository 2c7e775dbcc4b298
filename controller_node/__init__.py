"""controller_node: navigation, cascaded PID with thrust allocation, TQC policies."""

"""The checks of a component type, each a module over the resolved program: names and
declarations (check_names), statements, goals and `simulate` (check_statements), and the types
of expressions: Real, Integer, Boolean (check_types)."""

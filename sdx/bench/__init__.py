"""`sdx bench`: the comparison tables, from table specs (sdx/bench/table_specs) and run results."""

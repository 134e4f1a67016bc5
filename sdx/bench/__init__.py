"""`sdx bench`: the comparison tables, from table specs (benchmarks/tables) and run results."""

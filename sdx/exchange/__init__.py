"""Grasps to and from other tools' file layouts (`dexgraspbench`: BODex's, Dexonomy's and DexGraspBench's)."""

"""Robot spec files (TOML), one per robot; see ``lancar_bench.envs.robot_spec``."""

"""RL backbones (plugins): ARS, SAC, TD3 and PPO adapters with their hyper-parameters as data."""

"""Learning the FK: input features, LoLiMoT, the compiled query kernel, the multi-output FK model,
the baselines."""

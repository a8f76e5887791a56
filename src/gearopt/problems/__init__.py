"""pymoo problems: the design space, the involute and cosine problems, the registry by family."""

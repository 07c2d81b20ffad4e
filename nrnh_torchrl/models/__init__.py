"""Neural network builders (plain torch + torchrl modules)."""

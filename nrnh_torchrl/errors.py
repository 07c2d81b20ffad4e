"""Error types that reach the user as one clear line instead of a traceback."""


class ConfigError(ValueError):
    """A configuration value is wrong; the message names the value and what is allowed."""


class CheckpointError(RuntimeError):
    """A checkpoint is missing, truncated, corrupt or incompatible with the current config."""

# No reward terms: the env's own reward (for third-party gymnasium envs).
name: none
terms: null

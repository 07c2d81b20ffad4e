"""Post-hoc research tools that read finished runs: re-tests on fresh episodes, paired re-tests, hard episodes
and their scene geometry, policy averaging, and the critics' action landscape where an agent froze."""

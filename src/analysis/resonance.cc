// analysis/resonance (in progress)

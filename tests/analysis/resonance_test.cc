// tests of analysis/resonance (in progress)

# tests/lib/directional

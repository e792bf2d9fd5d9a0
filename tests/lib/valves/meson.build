# tests/lib/valves

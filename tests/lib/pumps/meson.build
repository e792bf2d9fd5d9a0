# tests/lib/pumps

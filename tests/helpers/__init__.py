"""Helpers shared by several test modules (forward models, fixtures' data, paths)."""

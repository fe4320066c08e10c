"""Schemas (JSON Schema files) and the field validators behind the problem loader."""
